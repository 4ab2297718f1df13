aca_test_suite(campaign LIBS aca_platform LABELS slow)
