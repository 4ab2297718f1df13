aca_test_suite(perception LIBS aca_platform firmware_perception LABELS slow)
