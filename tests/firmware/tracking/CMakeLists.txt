aca_test_suite(tracking LIBS firmware_tracking aca_reference LABELS slow)
