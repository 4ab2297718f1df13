aca_test_suite(kinect_sim LIBS aca_platform LABELS slow)
