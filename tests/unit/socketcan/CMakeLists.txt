aca_test_suite(socketcan LIBS aca_hal firmware_drives)
