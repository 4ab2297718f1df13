aca_test_suite(core LIBS core Threads::Threads)
