if(ACA_WITH_FREENECT)
  aca_test_suite(freenect LIBS hal_freenect hal_posix LABELS slow)
endif()
