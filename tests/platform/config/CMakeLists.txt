aca_test_suite(config LIBS aca_platform)
