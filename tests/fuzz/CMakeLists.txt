# Fuzzing (docs/fuzzing.md). The entry functions (fuzz_entries.hpp) are a library of every build,
# so that the ordinary test suite replays each stored crash input with g++
# (tests/fuzz/replay); with ACA_FUZZ (clang, `make fuzz`) each entry also becomes a
# libFuzzer target fuzz_<name>.
file(GLOB FUZZ_ENTRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/entries/*.cpp)
add_library(aca_fuzz_entries STATIC ${FUZZ_ENTRY_SOURCES})
target_compile_options(aca_fuzz_entries PRIVATE ${ACA_WARNINGS})
aca_use_pch(aca_fuzz_entries aca_pch_platform)
target_include_directories(aca_fuzz_entries PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(aca_fuzz_entries PUBLIC aca_platform)

# The same names as kEntries in fuzz_entries.hpp and the folders of corpus/, dict/, regressions/.
set(ACA_FUZZ_ENTRIES config_text scenario_text bvh cad60 utkinect fakenect can_master perception ukf)
if(ACA_FUZZ)
  set(fuzzers)
  foreach(name ${ACA_FUZZ_ENTRIES})
    add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/libfuzzer_main.cpp
                   $<TARGET_OBJECTS:aca_alloc_counter>)
    target_compile_options(fuzz_${name} PRIVATE ${ACA_WARNINGS})
    target_compile_definitions(fuzz_${name} PRIVATE ACA_FUZZ_ENTRY=${name})
    target_link_libraries(fuzz_${name} PRIVATE aca_fuzz_entries)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    aca_rt_link(fuzz_${name})
    list(APPEND fuzzers fuzz_${name})
  endforeach()
  add_custom_target(fuzzers DEPENDS ${fuzzers})
endif()
