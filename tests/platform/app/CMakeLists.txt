aca_test_suite(bad_input LIBS firmware_common)
