aca_test_suite(calibration LIBS aca_platform)
