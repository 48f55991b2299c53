# Debian's Simbody 3.7 was built WITHOUT NDEBUG and its headers change class
# layouts under NDEBUG (StateImpl.h): code compiled with -DNDEBUG against it
# segfaults inside realizeTopology. flexfold_strip_ndebug() removes NDEBUG
# from every place CMake takes compile flags from in the calling directory:
# CMAKE_CXX_FLAGS (and so CXXFLAGS), CMAKE_CXX_FLAGS_<CONFIG> for every
# standard, multi-config and chosen build type, and the directory's compile
# definitions. Used by flexfold's own CMakeLists.txt and by the installed
# package config (consumers compile flexfold's headers too).
macro(flexfold_strip_ndebug)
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
    string(REGEX REPLACE "(^| )[-/]D *NDEBUG(=[^ ]*)?( |$)" " " ${_ff_var} "${${_ff_var}}")
    string(REGEX REPLACE "(^| )[-/]D *NDEBUG(=[^ ]*)?( |$)" " " ${_ff_var} "${${_ff_var}}")
  endforeach()
  get_directory_property(_ff_defs COMPILE_DEFINITIONS)
  list(FILTER _ff_defs EXCLUDE REGEX "^NDEBUG(=.*)?$")
  set_directory_properties(PROPERTIES COMPILE_DEFINITIONS "${_ff_defs}")
  unset(_ff_cfgs)
  unset(_ff_c)
  unset(_ff_var)
  unset(_ff_defs)
endmacro()
