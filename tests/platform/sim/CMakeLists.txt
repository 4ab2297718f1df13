aca_test_suite(sim LIBS aca_platform LABELS slow)
