aca_test_suite(operator LIBS aca_platform)
