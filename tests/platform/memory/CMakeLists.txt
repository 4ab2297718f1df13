aca_test_suite(memory LIBS aca_platform)
