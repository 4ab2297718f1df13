aca_test_suite(commission LIBS aca_platform)
