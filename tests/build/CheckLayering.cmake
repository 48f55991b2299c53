# Checks the layering of docs/architecture.md: every #include "..." in src/
# and include/flexfold/ names a header of the file's own layer or of a layer
# it may use. Run as
#   cmake -DSOURCE_DIR=<repo> -P CheckLayering.cmake            (the tree)
#   cmake -DSOURCE_DIR=<repo> -DSELF_TEST=ON -P CheckLayering.cmake
# The self test feeds the checker an element file that includes a wing header
# and a util file that includes an element one, and fails unless both are
# reported (a checker that cannot fail proves nothing).
cmake_minimum_required(VERSION 3.20)

# Layer -> the layers it may include (itself always).
set(allowed_util "")
set(allowed_element util)
set(allowed_integration util)
set(allowed_io util element)
set(allowed_wing util element integration io)
set(allowed_render util element)
set(allowed_studies util element integration io wing)
set(allowed_references util element integration io wing studies)
set(allowed_scenes util element integration io wing render studies)
set(allowed_cli util element integration io wing render studies references scenes cli)
set(layers util element integration io wing render studies references scenes cli)

# The layer of a repository-relative path, or "" if it is in none.
function(layer_of_file path out)
  set(layer "")
  if(path MATCHES "^include/flexfold/([a-z]+)/")
    set(layer ${CMAKE_MATCH_1})
  elseif(path MATCHES "^src/([a-z]+)/")
    set(layer ${CMAKE_MATCH_1})
  endif()
  set(${out} ${layer} PARENT_SCOPE)
endfunction()

# The layer of an include's quoted name ("flexfold/wing/X.h", "wing/internal/X.h").
function(layer_of_include name out)
  set(layer "")
  if(name MATCHES "^flexfold/([a-z]+)/")
    set(layer ${CMAKE_MATCH_1})
  elseif(name MATCHES "^([a-z]+)/")
    set(layer ${CMAKE_MATCH_1})
  endif()
  set(${out} ${layer} PARENT_SCOPE)
endfunction()

# Appends to ${out} one line per violation in `text` (the contents of `path`).
function(check_text path text out)
  set(found "")
  layer_of_file(${path} own)
  if("${own}" STREQUAL "")
    set(found "${path}: not in a layer folder (${layers})\n")
  elseif(NOT own IN_LIST layers)
    set(found "${path}: '${own}' is not a layer (${layers})\n")
  else()
    string(REGEX MATCHALL "#[ \t]*include[ \t]*\"[^\"]+\"" incs "${text}")
    foreach(inc ${incs})
      string(REGEX REPLACE ".*\"([^\"]+)\"" "\\1" name "${inc}")
      layer_of_include(${name} used)
      if("${used}" STREQUAL "")
        continue()  # a same-folder or system-style name
      endif()
      if(NOT used IN_LIST layers)
        string(APPEND found "${path}: includes \"${name}\": '${used}' is not a layer\n")
      elseif(NOT used STREQUAL own AND NOT used IN_LIST allowed_${own})
        string(APPEND found "${path} (${own}) includes \"${name}\" (${used}); ${own} may use: ${allowed_${own}}\n")
      endif()
    endforeach()
  endif()
  set(${out} "${${out}}${found}" PARENT_SCOPE)
endfunction()

if(SELF_TEST)
  set(report "")
  check_text("src/element/Bad.cpp" "#include \"flexfold/wing/FoldingWing.h\"\n" report)
  check_text("include/flexfold/util/Bad.h" "#include \"element/internal/PlateElements.h\"\n" report)
  check_text("src/integration/Bad.cpp" "#include \"flexfold/element/FlexiblePlate.h\"\n" report)
  check_text("src/element/Good.cpp" "#include \"flexfold/util/AtomicWrite.h\"\n#include <vector>\n" report)
  string(REGEX MATCHALL "\n" lines "${report}")
  list(LENGTH lines n)
  if(NOT n EQUAL 3 OR NOT report MATCHES "src/element/Bad.cpp" OR NOT report MATCHES "util/Bad.h"
     OR NOT report MATCHES "src/integration/Bad.cpp")
    message(FATAL_ERROR "the layering checker missed or invented violations:\n${report}")
  endif()
  message(STATUS "the checker reports the three planted upward includes:\n${report}")
  return()
endif()

file(GLOB_RECURSE files RELATIVE ${SOURCE_DIR}
  ${SOURCE_DIR}/src/*.h ${SOURCE_DIR}/src/*.cpp ${SOURCE_DIR}/include/flexfold/*.h)
list(LENGTH files nfiles)
if(nfiles LESS 50)
  message(FATAL_ERROR "only ${nfiles} files found under ${SOURCE_DIR}/src and include/flexfold")
endif()
set(report "")
foreach(f ${files})
  file(READ ${SOURCE_DIR}/${f} text)
  check_text(${f} "${text}" report)
endforeach()
if(NOT report STREQUAL "")
  message(FATAL_ERROR "layering violations (docs/architecture.md):\n${report}")
endif()
message(STATUS "layering: ${nfiles} files, every include within its layer or below")
