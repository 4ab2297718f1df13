aca_test_suite(perception LIBS aca_platform firmware_perception)
# TODO(integrator): move into the top CMakeLists (aca_platform should link firmware_perception);
# until then `aca perceive` (platform/app/cmd_perceive.cpp) and bench_perception.cpp link it
# from here (aca_bench is defined after the suites, hence the deferred call).
target_link_libraries(aca PRIVATE firmware_perception)
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL target_link_libraries aca_bench PRIVATE
               firmware_perception)
