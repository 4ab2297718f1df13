aca_test_suite(box LIBS aca_platform LABELS slow)
