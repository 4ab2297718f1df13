aca_test_suite(recordings LIBS aca_platform LABELS slow)
