# Debian's Simbody 3.7 was built WITHOUT NDEBUG and its headers change class
# layouts under NDEBUG (StateImpl.h): code compiled with -DNDEBUG against it
# segfaults inside realizeTopology. flexfold_strip_ndebug() removes NDEBUG
# from every place CMake takes compile flags from in the calling directory:
# CMAKE_CXX_FLAGS (and so CXXFLAGS), CMAKE_CXX_FLAGS_<CONFIG> for every
# standard, multi-config and chosen build type, and the directory's compile
# definitions. Used by flexfold's own CMakeLists.txt and by the installed
# package config (consumers compile flexfold's headers too). When it removes
# anything it says so (a configure STATUS message naming where NDEBUG was).
macro(flexfold_strip_ndebug)
  set(_ff_removed "")
  set(_ff_cfgs RELEASE RELWITHDEBINFO MINSIZEREL DEBUG)
  foreach(_ff_c IN LISTS CMAKE_CONFIGURATION_TYPES CMAKE_BUILD_TYPE)
    string(TOUPPER "${_ff_c}" _ff_c)
    list(APPEND _ff_cfgs ${_ff_c})
  endforeach()
  list(REMOVE_DUPLICATES _ff_cfgs)
  foreach(_ff_var CMAKE_CXX_FLAGS ${_ff_cfgs})
    if(NOT _ff_var STREQUAL "CMAKE_CXX_FLAGS")
      set(_ff_var CMAKE_CXX_FLAGS_${_ff_var})
    endif()
    # -DNDEBUG, -DNDEBUG=1, /DNDEBUG, -D NDEBUG
    set(_ff_before "${${_ff_var}}")
    string(REGEX REPLACE "(^| )[-/]D *NDEBUG(=[^ ]*)?( |$)" " " ${_ff_var} "${${_ff_var}}")
    string(REGEX REPLACE "(^| )[-/]D *NDEBUG(=[^ ]*)?( |$)" " " ${_ff_var} "${${_ff_var}}")
    if(NOT "${_ff_before}" STREQUAL "${${_ff_var}}")
      list(APPEND _ff_removed ${_ff_var})
    endif()
  endforeach()
  get_directory_property(_ff_defs COMPILE_DEFINITIONS)
  set(_ff_before "${_ff_defs}")
  list(FILTER _ff_defs EXCLUDE REGEX "^NDEBUG(=.*)?$")
  if(NOT "${_ff_before}" STREQUAL "${_ff_defs}")
    list(APPEND _ff_removed "COMPILE_DEFINITIONS of ${CMAKE_CURRENT_SOURCE_DIR}")
  endif()
  set_directory_properties(PROPERTIES COMPILE_DEFINITIONS "${_ff_defs}")
  if(_ff_removed)
    list(REMOVE_DUPLICATES _ff_removed)
    string(REPLACE ";" ", " _ff_removed "${_ff_removed}")
    message(STATUS "flexfold: removed NDEBUG from ${_ff_removed} (Debian's Simbody 3.7 "
      "must not be used with NDEBUG defined: its headers change class layouts and the "
      "program crashes; every target of this directory is compiled without NDEBUG)")
  endif()
  unset(_ff_removed)
  unset(_ff_before)
  unset(_ff_cfgs)
  unset(_ff_c)
  unset(_ff_var)
  unset(_ff_defs)
endmacro()
