aca_test_suite(perception LIBS aca_platform firmware_perception)
# TODO(integrator): move into the top CMakeLists (aca_platform should link firmware_perception);
# until then `aca perceive` (platform/app/cmd_perceive.cpp) links it from here.
target_link_libraries(aca PRIVATE firmware_perception)
