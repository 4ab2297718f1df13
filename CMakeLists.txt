cmake_minimum_required(VERSION 3.25)
project(aca LANGUAGES CXX)

# ACA: active collision avoidance firmware for the GRB3016 controller box.
# Layers (see docs/ARCHITECTURE.md): firmware/ (platform-free) -> hal/ (interfaces + real drivers)
# -> platform/ (box and sim) -> the aca binary. Each firmware module is its own library so that the
# dependency graph is the architecture, and each test suite is its own executable.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# One set of release flags for every target, the firmware, the textbook oracle and the benchmarks.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

option(ACA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
set(ACA_RT_STATE_BUDGET_BYTES "16777216" CACHE STRING "RAM budget of the .aca_rt_state section")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FREENECT REQUIRED IMPORTED_TARGET libfreenect)

option(ACA_FUZZ "Build the libFuzzer targets (clang; docs/fuzzing.md), with ASan and UBSan" OFF)
if(ACA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ACA_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Every library instrumented for coverage; only the fuzzers link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
  set(ACA_SANITIZE ON)
endif()
if(ACA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(ACA_SANITIZE=1)
endif()

# Eigen: big fixed-size objects (a 90x181 sigma-point matrix is 130 KB) are legal types here
# because the project keeps every one of them static (ACA_RT_STATE); the stack is guarded by the
# measured high-water mark instead of Eigen's compile-time limit.
add_compile_definitions(EIGEN_STACK_ALLOCATION_LIMIT=0 TOML_EXCEPTIONS=0)
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  add_compile_definitions(ACA_DEBUG=1)
endif()

set(ACA_WARNINGS -Wall -Wextra -Werror -Wno-error=deprecated-declarations)
set(ACA_FIRMWARE_FLAGS -fno-exceptions -fno-rtti)

# --- firmware modules --------------------------------------------------------------------------
# aca_firmware_module(NAME [DEPS ...]): firmware/NAME/*.cpp -> library firmware_NAME.
function(aca_firmware_module name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/firmware/${name}/*.cpp)
  if(sources)
    add_library(firmware_${name} STATIC ${sources})
    target_compile_options(firmware_${name} PRIVATE ${ACA_WARNINGS} ${ACA_FIRMWARE_FLAGS})
    # EIGEN_NO_MALLOC only where no dynamic-size Eigen can exist: the firmware itself.
    target_compile_definitions(firmware_${name} PRIVATE $<$<CONFIG:Debug>:EIGEN_NO_MALLOC>)
    target_link_libraries(firmware_${name} PUBLIC Eigen3::Eigen ${ARG_DEPS})
    target_include_directories(firmware_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  else()
    add_library(firmware_${name} INTERFACE)
    target_link_libraries(firmware_${name} INTERFACE Eigen3::Eigen ${ARG_DEPS})
    target_include_directories(firmware_${name} INTERFACE ${PROJECT_SOURCE_DIR})
  endif()
endfunction()

aca_firmware_module(common)
aca_firmware_module(robot DEPS firmware_common)
aca_firmware_module(drives DEPS firmware_common)
aca_firmware_module(tracking DEPS firmware_common)
aca_firmware_module(perception DEPS firmware_common firmware_robot firmware_tracking)
aca_firmware_module(safety DEPS firmware_common firmware_robot firmware_tracking)
aca_firmware_module(planning DEPS firmware_common firmware_robot firmware_safety)
aca_firmware_module(control DEPS firmware_common firmware_robot firmware_tracking firmware_drives
                    firmware_perception firmware_safety firmware_planning)

# --- hal: real drivers (interfaces are header-only) --------------------------------------------
file(GLOB_RECURSE HAL_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/hal/*.cpp)
if(ACA_DEV_EXCLUDE)
  list(FILTER HAL_SOURCES EXCLUDE REGEX "${ACA_DEV_EXCLUDE}")
endif()
add_library(aca_hal STATIC ${HAL_SOURCES})
target_compile_options(aca_hal PRIVATE ${ACA_WARNINGS})
target_link_libraries(aca_hal PUBLIC firmware_common PkgConfig::FREENECT Threads::Threads)

# --- platform: box, sim, config loading, memory guards ----------------------------------------
file(GLOB_RECURSE PLATFORM_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/platform/*.cpp)
list(FILTER PLATFORM_SOURCES EXCLUDE REGEX "/platform/(app|memory)/")
# Developer aid while several people edit the tree at once: leave matching sources out.
set(ACA_DEV_EXCLUDE "" CACHE STRING "regex of platform/hal sources to leave out (development only)")
if(ACA_DEV_EXCLUDE)
  list(FILTER PLATFORM_SOURCES EXCLUDE REGEX "${ACA_DEV_EXCLUDE}")
endif()
add_library(aca_platform STATIC ${PLATFORM_SOURCES})
target_compile_options(aca_platform PRIVATE ${ACA_WARNINGS})
target_link_libraries(aca_platform PUBLIC firmware_control firmware_perception firmware_robot firmware_drives
                      firmware_tracking aca_hal Threads::Threads)

# The allocation counter interposes malloc/new: an OBJECT library so that its definitions are
# linked into every executable, never dropped by the archiver.
add_library(aca_alloc_counter OBJECT ${PROJECT_SOURCE_DIR}/platform/memory/alloc_counter.cpp)
target_compile_options(aca_alloc_counter PRIVATE ${ACA_WARNINGS})
target_include_directories(aca_alloc_counter PUBLIC ${PROJECT_SOURCE_DIR})
file(GLOB MEMORY_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/platform/memory/*.cpp)
list(FILTER MEMORY_SOURCES EXCLUDE REGEX "alloc_counter.cpp$")
target_sources(aca_platform PRIVATE ${MEMORY_SOURCES})

# --- linker script: real-time state section and its RAM budget -------------------------------
set(ACA_RT_LINK_OPTIONS
    -Wl,-T,${PROJECT_SOURCE_DIR}/linker/rt_state.ld
    -Wl,--defsym=__aca_rt_state_budget=${ACA_RT_STATE_BUDGET_BYTES})
function(aca_rt_link target)
  target_link_options(${target} PRIVATE ${ACA_RT_LINK_OPTIONS})
  set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${PROJECT_SOURCE_DIR}/linker/rt_state.ld)
endfunction()

# --- the binary --------------------------------------------------------------------------------
file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/platform/app/*.cpp)
add_executable(aca ${APP_SOURCES} $<TARGET_OBJECTS:aca_alloc_counter>)
target_compile_options(aca PRIVATE ${ACA_WARNINGS})
target_link_libraries(aca PRIVATE aca_platform)
target_compile_definitions(aca PRIVATE ACA_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")
aca_rt_link(aca)
add_custom_command(TARGET aca POST_BUILD
  COMMAND ${PROJECT_SOURCE_DIR}/tools/rt_section_report.sh $<TARGET_FILE:aca> ${ACA_RT_STATE_BUDGET_BYTES}
  VERBATIM)

# --- tests -------------------------------------------------------------------------------------
enable_testing()
file(GLOB SUPPORT_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/support/*.cpp)
add_library(aca_test_support STATIC ${SUPPORT_SOURCES})
target_include_directories(aca_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(aca_test_support PUBLIC firmware_common GTest::gtest)
target_compile_definitions(aca_test_support PUBLIC
  ACA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ACA_BINARY_DIR="${PROJECT_BINARY_DIR}")

# aca_test_suite(NAME LIBS ...): tests/unit/NAME/*.cpp -> executable test_NAME, one ctest entry.
# Each suite's CMakeLists.txt names the libraries it tests, so a suite builds without the rest.
function(aca_test_suite name)
  cmake_parse_arguments(ARG "" "" "LIBS;LABELS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_executable(test_${name} ${sources} $<TARGET_OBJECTS:aca_alloc_counter>)
  target_compile_options(test_${name} PRIVATE ${ACA_WARNINGS})
  target_link_libraries(test_${name} PRIVATE aca_test_support GTest::gtest_main ${ARG_LIBS})
  aca_rt_link(test_${name})
  add_test(NAME ${name} COMMAND test_${name} --gtest_brief=1)
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "ACA_BINARY=$<TARGET_FILE:aca>;ACA_SHARED_DIR=${PROJECT_SOURCE_DIR}/../shared")
  if(ARG_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}")
  endif()
endfunction()

file(GLOB TEST_SUITE_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/unit/*)
foreach(suite_dir ${TEST_SUITE_DIRS})
  if(EXISTS ${suite_dir}/CMakeLists.txt)
    add_subdirectory(${suite_dir})
  endif()
endforeach()

add_subdirectory(tests/fuzz)

# Link-time budget test: linking a program whose real-time state exceeds the budget must fail.
add_executable(rt_budget_exceeded EXCLUDE_FROM_ALL ${PROJECT_SOURCE_DIR}/tests/link/rt_budget_exceeded.cpp)
target_include_directories(rt_budget_exceeded PRIVATE ${PROJECT_SOURCE_DIR})
target_link_options(rt_budget_exceeded PRIVATE -Wl,-T,${PROJECT_SOURCE_DIR}/linker/rt_state.ld
                    -Wl,--defsym=__aca_rt_state_budget=65536)
add_test(NAME link_budget_exceeded
  COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target rt_budget_exceeded)
# The build must fail, and for the right reason: the linker's ASSERT message.
set_tests_properties(link_budget_exceeded PROPERTIES
  PASS_REGULAR_EXPRESSION "exceeds its RAM budget")
add_executable(rt_budget_within EXCLUDE_FROM_ALL ${PROJECT_SOURCE_DIR}/tests/link/rt_budget_within.cpp)
target_include_directories(rt_budget_within PRIVATE ${PROJECT_SOURCE_DIR})
target_link_options(rt_budget_within PRIVATE -Wl,-T,${PROJECT_SOURCE_DIR}/linker/rt_state.ld
                    -Wl,--defsym=__aca_rt_state_budget=65536)
add_test(NAME link_budget_within
  COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target rt_budget_within)

# Instruction-count budgets per cycle type (callgrind): deterministic on a noisy machine. Not in
# sanitizer builds, whose instrumentation changes the counts.
if(NOT ACA_SANITIZE)
  add_test(NAME instruction_budget
    COMMAND ${PROJECT_SOURCE_DIR}/tools/instruction_budget.sh $<TARGET_FILE:aca> ${PROJECT_SOURCE_DIR})
endif()

# --- benchmarks: tests/bench/*.cpp -> one binary, one run --------------------------------------
# tests/reference/ holds the textbook oracles (dynamic-size Eigen, heap allowed) that tests and
# benchmarks compare the firmware against.
file(GLOB REFERENCE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/reference/*.cpp)
if(REFERENCE_SOURCES)
  add_library(aca_reference STATIC ${REFERENCE_SOURCES})
  target_compile_options(aca_reference PRIVATE ${ACA_WARNINGS})
  target_link_libraries(aca_reference PUBLIC firmware_common)
else()
  add_library(aca_reference INTERFACE)
endif()
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/bench/*.cpp)
if(BENCH_SOURCES)
  add_executable(aca_bench ${BENCH_SOURCES} $<TARGET_OBJECTS:aca_alloc_counter>)
  target_compile_options(aca_bench PRIVATE ${ACA_WARNINGS})
  target_link_libraries(aca_bench PRIVATE aca_test_support aca_reference aca_platform benchmark::benchmark
                        benchmark::benchmark_main)
  aca_rt_link(aca_bench)
endif()
