# libFuzzer targets (FLEXFOLD_BUILD_FUZZ=ON, clang only). See docs/robustness.md.
#
# The fuzz targets do not link the layer libraries: they link flexfold_fuzz_core,
# the sources of the layers they need compiled with
# -fsanitize=fuzzer-no-link,address,undefined, and with toml++ compiled header-only (TOML_HEADER_ONLY=1) instead of Debian's
# shared libtomlplusplus, so that the TOML parser itself is instrumented for
# coverage and checked by the sanitizers.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FLEXFOLD_BUILD_FUZZ needs clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++ (found ${CMAKE_CXX_COMPILER_ID})")
endif()
set(FLEXFOLD_FUZZ_SANITIZERS address,undefined)
set(FLEXFOLD_FUZZ_FLAGS -fno-omit-frame-pointer -fno-sanitize-recover=all -g)

# The readers live in the io and wing layers; they need the layers below them
# (docs/architecture.md), and nothing above.
set(FLEXFOLD_FUZZ_LAYERS util element integration io wing)
set(FLEXFOLD_FUZZ_CORE_SOURCES)
foreach(layer ${FLEXFOLD_FUZZ_LAYERS})
  file(GLOB layer_sources CONFIGURE_DEPENDS
    ${PROJECT_SOURCE_DIR}/src/${layer}/*.cpp ${PROJECT_SOURCE_DIR}/src/${layer}/internal/*.cpp)
  if(NOT layer_sources)
    message(FATAL_ERROR "fuzz build: no sources in src/${layer}/ (layer list out of date?)")
  endif()
  list(APPEND FLEXFOLD_FUZZ_CORE_SOURCES ${layer_sources})
endforeach()

# Some core sources write `Eigen::` after `using namespace SimTK;`, which gcc
# accepts but clang rightly calls ambiguous (SimTK has a class Eigen). Until
# they say `::Eigen::`, the fuzz build compiles a copy with that one change
# (regenerated whenever the source changes); the others are used as they are.
set(FLEXFOLD_FUZZ_SOURCES)
foreach(src ${FLEXFOLD_FUZZ_CORE_SOURCES})
  file(READ ${src} text)
  string(REGEX REPLACE "([^:A-Za-z0-9_])Eigen::" "\\1::Eigen::" patched "${text}")
  if(patched STREQUAL text)
    list(APPEND FLEXFOLD_FUZZ_SOURCES ${src})
  else()
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR}/src ${src})
    set(copy ${CMAKE_CURRENT_BINARY_DIR}/clang-src/${rel})
    set(old "")
    if(EXISTS ${copy})
      file(READ ${copy} old)
    endif()
    if(NOT old STREQUAL patched)
      file(WRITE ${copy} "${patched}")
    endif()
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${src})
    list(APPEND FLEXFOLD_FUZZ_SOURCES ${copy})
    message(STATUS "fuzz build: ${rel} compiled with ::Eigen:: (clang)")
  endif()
endforeach()
add_library(flexfold_fuzz_core STATIC ${FLEXFOLD_FUZZ_SOURCES})
target_include_directories(flexfold_fuzz_core PUBLIC ${PROJECT_SOURCE_DIR}/include
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_include_directories(flexfold_fuzz_core SYSTEM PUBLIC ${Simbody_INCLUDE_DIR})
target_link_libraries(flexfold_fuzz_core PUBLIC ${Simbody_LIBRARIES} Eigen3::Eigen
  nlohmann_json::nlohmann_json)
# TOML_HEADER_ONLY=1 and toml++'s assertions: see TomlFuzzConfig.h.
target_compile_options(flexfold_fuzz_core PUBLIC -include ${CMAKE_CURRENT_SOURCE_DIR}/TomlFuzzConfig.h)
target_compile_options(flexfold_fuzz_core PUBLIC
  -fsanitize=fuzzer-no-link,${FLEXFOLD_FUZZ_SANITIZERS} ${FLEXFOLD_FUZZ_FLAGS})

file(GLOB FLEXFOLD_FUZZ_TARGETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Fuzz.cpp)
foreach(src ${FLEXFOLD_FUZZ_TARGETS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE flexfold_fuzz_core)
  target_compile_options(${name} PRIVATE -Wall -Wextra -Wpedantic)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,${FLEXFOLD_FUZZ_SANITIZERS})
  target_compile_definitions(${name} PRIVATE FLEXFOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
