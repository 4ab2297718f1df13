aca_test_suite(canlog LIBS aca_platform firmware_drives)
