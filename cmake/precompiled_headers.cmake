# Precompiled headers. Eigen and the standard library take about a third of a translation
# unit's compile time here (measured on platform/sim/sim_world.cpp: 6.0 s -> 3.9 s at -O2, and
# 8.9 s -> 5.9 s in the sanitizer build), so each set of compile flags gets its headers compiled
# once, by a host target, and every target with the same flags reuses that one file. GCC only
# uses a PCH built with the same code-generation flags and macros (else it silently reads the
# headers), hence one host per flag set: the firmware's, the platform's, the tests'.
# ACA_PCH=OFF compiles every file on its own includes (to check it includes what it uses).
option(ACA_PCH "Precompiled headers for Eigen, the standard library and GoogleTest" ON)

set(ACA_PCH_HEADERS <Eigen/Core> <Eigen/Geometry> <Eigen/Cholesky> <algorithm> <array> <cmath>
    <cstdint> <string> <vector>)
set(ACA_PCH_ANCHOR ${CMAKE_CURRENT_LIST_DIR}/pch_anchor.cpp)

# aca_pch_host(NAME FLAGS... [DEFINITIONS...] [LINK...] [HEADERS...]): an object library that only
# compiles the precompiled header of one flag set.
function(aca_pch_host name)
  cmake_parse_arguments(ARG "" "" "FLAGS;DEFINITIONS;LINK;HEADERS" ${ARGN})
  if(NOT ACA_PCH)
    return()
  endif()
  add_library(${name} OBJECT ${ACA_PCH_ANCHOR})
  target_compile_options(${name} PRIVATE ${ARG_FLAGS})
  target_compile_definitions(${name} PRIVATE ${ARG_DEFINITIONS})
  target_link_libraries(${name} PRIVATE Eigen3::Eigen ${ARG_LINK})
  target_precompile_headers(${name} PRIVATE ${ACA_PCH_HEADERS} ${ARG_HEADERS})
endfunction()

# The target compiles with the host's flags: it reuses the host's precompiled header.
function(aca_use_pch target host)
  if(ACA_PCH)
    target_precompile_headers(${target} REUSE_FROM ${host})
  endif()
endfunction()
