# The layering check (cmake -P): every quoted include of a project folder (core/, firmware/,
# hal/, platform/) must name the including module's own folder or a folder of a module it
# declares in CMakeLists.txt (aca_module DEPS, followed transitively). A violation fails the build
# with FILE:LINE and the missing dependency, so the dependency graph in CMakeLists.txt stays the
# architecture. Inputs: -DMANIFEST=<build>/layering_manifest.cmake -DSOURCE_DIR=<source root>.
cmake_minimum_required(VERSION 3.25)
include(${MANIFEST})

# The folders a module may include: its own and those of its dependencies, transitively.
function(allowed_folders module out)
  set(seen "")
  set(queue ${module})
  while(queue)
    list(POP_FRONT queue m)
    if(m IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${m})
    list(APPEND queue ${ACA_DEPS_${m}})
  endwhile()
  set(folders "")
  foreach(m IN LISTS seen)
    list(APPEND folders "${ACA_DIR_${m}}")
  endforeach()
  set(${out} "${folders}" PARENT_SCOPE)
endfunction()

# The 1-based line of a file's first line equal to text (only for the report of a violation).
function(line_number file text out)
  file(READ ${file} content)
  string(FIND "${content}" "${text}" position)
  string(SUBSTRING "${content}" 0 ${position} before)
  string(REGEX MATCHALL "\n" newlines "${before}")
  list(LENGTH newlines n)
  math(EXPR n "${n} + 1")
  set(${out} ${n} PARENT_SCOPE)
endfunction()

set(violations 0)
foreach(module IN LISTS ACA_MODULES)
  allowed_folders(${module} allowed)
  file(GLOB files ${SOURCE_DIR}/${ACA_DIR_${module}}/*.cpp ${SOURCE_DIR}/${ACA_DIR_${module}}/*.hpp)
  # Sources a build configuration leaves out (ACA_EXCLUDE_<module>: the Kinect commands without
  # libfreenect) are not part of the module in it.
  if(ACA_EXCLUDE_${module})
    list(FILTER files EXCLUDE REGEX "${ACA_EXCLUDE_${module}}")
  endif()
  foreach(file IN LISTS files)
    file(STRINGS ${file} lines REGEX "^[ \t]*#[ \t]*include[ \t]+\"(core|firmware|hal|platform)/")
    foreach(line IN LISTS lines)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]+\"([^\"]+)\".*" "\\1" header "${line}")
      get_filename_component(folder ${header} DIRECTORY)
      if(NOT folder IN_LIST allowed)
        file(RELATIVE_PATH rel ${SOURCE_DIR} ${file})
        line_number(${file} "${line}" n)
        message(SEND_ERROR "${rel}:${n}: includes ${header}, but ${module} (${ACA_DIR_${module}}) "
                "declares no dependency on ${folder}")
        math(EXPR violations "${violations} + 1")
      endif()
    endforeach()
  endforeach()
endforeach()
if(violations GREATER 0)
  message(FATAL_ERROR "layering: ${violations} include(s) outside the declared dependencies")
endif()
