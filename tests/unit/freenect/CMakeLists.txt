aca_test_suite(freenect LIBS aca_hal LABELS slow)
