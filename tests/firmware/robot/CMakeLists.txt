aca_test_suite(robot LIBS firmware_robot aca_platform)
