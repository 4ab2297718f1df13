aca_test_suite(drives LIBS firmware_drives)
