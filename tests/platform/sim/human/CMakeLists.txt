aca_test_suite(sim_cell LIBS aca_platform LABELS slow)
