cmake_minimum_required(VERSION 3.20)
project(flexfold VERSION 0.1.0 LANGUAGES CXX)

# ---------------------------------------------------------------------------
# Debian's Simbody 3.7 was built WITHOUT NDEBUG and its headers change class
# layouts under NDEBUG (StateImpl.h). Compiling our code with -DNDEBUG gives a
# binary that segfaults inside realizeTopology. So every build type here uses
# optimisation flags WITHOUT -DNDEBUG, and NDEBUG is stripped from wherever
# else it could come from (CXXFLAGS, -DCMAKE_CXX_FLAGS..., compile
# definitions): cmake/flexfoldNoNDEBUG.cmake, also run by the installed
# package config for consumers. Guarded by tests/BuildFlagsTest.cpp, the
# BuildFlags.ConfigureStripsNDEBUG test and InstalledPackageConsumer.
# ---------------------------------------------------------------------------
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2" CACHE STRING "" FORCE)
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g" CACHE STRING "" FORCE)
set(CMAKE_CXX_FLAGS_MINSIZEREL "-Os" CACHE STRING "" FORCE)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/flexfoldNoNDEBUG.cmake)
flexfold_strip_ndebug()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(FLEXFOLD_BUILD_RENDER "Build the OSMesa renderer (flexfold::render)" ON)
option(FLEXFOLD_BUILD_TESTS "Build the tests" ON)
option(FLEXFOLD_BUILD_BENCH "Build the benchmarks" ON)
option(FLEXFOLD_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(FLEXFOLD_BUILD_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)

if(FLEXFOLD_SANITIZE)
  # Every UBSan check halts, except the invalid-bool load: Simbody 3.7 copies an
  # uninitialised Value<bool> cache entry of its own (tests/sanitizers/ubsan.supp
  # says which), so that one check recovers and is suppressed for SimTK::Value<bool> only.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -fsanitize-recover=bool)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Simbody 3.7 REQUIRED CONFIG)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

set(FLEXFOLD_WARNINGS -Wall -Wextra -Wpedantic -Wshadow=local -Wnon-virtual-dtor)

# -------------------------------------------------------------- layers ----
# One shared library per layer (docs/architecture.md), bottom to top; each
# links only the layers below it, so a user of the element links neither GL,
# CalculiX nor the study runner. tests/build/CheckLayering.cmake checks that
# no source includes a header of a layer above its own.
#
#   util  <  element  <  io  <  wing  <  studies  <  references
#     \           \________ render (util, element only)
#      \__ integration (util only; used from wing up)
#   scenes: studies and render (the pictures of scenarios and studies)
function(flexfold_add_layer layer)
  cmake_parse_arguments(L "" "" "PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS src/${layer}/*.cpp src/${layer}/internal/*.cpp)
  add_library(flexfold_${layer} SHARED ${sources})
  add_library(flexfold::${layer} ALIAS flexfold_${layer})
  set_target_properties(flexfold_${layer} PROPERTIES OUTPUT_NAME flexfold_${layer} EXPORT_NAME ${layer})
  target_include_directories(flexfold_${layer} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(flexfold_${layer} PUBLIC ${L_PUBLIC_DEPS} PRIVATE ${L_PRIVATE_DEPS})
  target_compile_options(flexfold_${layer} PRIVATE ${FLEXFOLD_WARNINGS})
  # Shared libraries must not leave symbols to be found later: a layer that
  # used one above it would otherwise link and fail only in a program.
  target_link_options(flexfold_${layer} PRIVATE -Wl,--no-undefined)
  set_property(GLOBAL APPEND PROPERTY FLEXFOLD_LAYERS flexfold_${layer})
endfunction()
include(GNUInstallDirs)
# Installed programs and libraries find their libraries relative to
# themselves, from any prefix (set before any target is made: a target takes
# its INSTALL_RPATH when it is created).
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

flexfold_add_layer(util)
target_include_directories(flexfold_util SYSTEM PUBLIC ${Simbody_INCLUDE_DIR})
# Usage requirement, last on every compile line of flexfold and of whatever
# links it (installed consumers too): NDEBUG undefined, wherever a -DNDEBUG
# came from (see flexfoldNoNDEBUG.cmake).
target_compile_options(flexfold_util PUBLIC -UNDEBUG)
target_link_libraries(flexfold_util PUBLIC ${Simbody_LIBRARIES})
flexfold_add_layer(element PUBLIC_DEPS flexfold_util Eigen3::Eigen)
# Time stepping of any Simbody System (SystemStepper, GeneralizedAlphaStepper):
# Simbody only, beside element.
flexfold_add_layer(integration PUBLIC_DEPS flexfold_util PRIVATE_DEPS Eigen3::Eigen)
flexfold_add_layer(io PUBLIC_DEPS flexfold_element
  PRIVATE_DEPS tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
flexfold_add_layer(wing PUBLIC_DEPS flexfold_io flexfold_integration
  PRIVATE_DEPS tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
flexfold_add_layer(studies PUBLIC_DEPS flexfold_wing
  PRIVATE_DEPS tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
flexfold_add_layer(references PUBLIC_DEPS flexfold_studies PRIVATE_DEPS nlohmann_json::nlohmann_json)

# -------------------------------------------------------------- render ----
if(FLEXFOLD_BUILD_RENDER)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  find_package(PNG REQUIRED)
  # Link libOSMesa ALONE (it carries the GL entry points); never OpenGL::GL,
  # which makes every image black.
  flexfold_add_layer(render PUBLIC_DEPS flexfold_element PRIVATE_DEPS PkgConfig::OSMESA PNG::PNG)
  target_compile_definitions(flexfold_render PUBLIC FLEXFOLD_HAVE_RENDER=1)
  # What the wing's scenarios and the studies look like: the one layer that
  # uses both the physics layers and the renderer.
  flexfold_add_layer(scenes PUBLIC_DEPS flexfold_studies flexfold_render)
endif()

# ----------------------------------------------------------------- cli ----
file(GLOB FLEXFOLD_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(flexfold ${FLEXFOLD_CLI_SOURCES})
target_include_directories(flexfold PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(flexfold PRIVATE flexfold_references CLI11::CLI11 nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
if(TARGET flexfold_scenes)
  target_link_libraries(flexfold PRIVATE flexfold_scenes)
endif()
target_compile_options(flexfold PRIVATE ${FLEXFOLD_WARNINGS})

# ------------------------------------------------------------ examples ----
file(GLOB FLEXFOLD_EXAMPLES CONFIGURE_DEPENDS examples/Example*.cpp)
foreach(src ${FLEXFOLD_EXAMPLES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE flexfold_references)
  if(TARGET flexfold_scenes)
    target_link_libraries(${name} PRIVATE flexfold_scenes)
  endif()
  target_compile_options(${name} PRIVATE ${FLEXFOLD_WARNINGS})
endforeach()

# ------------------------------------------------------------- install ----
include(CMakePackageConfigHelpers)
get_property(FLEXFOLD_INSTALL_TARGETS GLOBAL PROPERTY FLEXFOLD_LAYERS)
install(TARGETS ${FLEXFOLD_INSTALL_TARGETS} EXPORT flexfoldTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS flexfold RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Documentation and the examples (sources, models, scenarios, studies, the
# installed-package project): share/doc/flexfold, share/flexfold/examples.
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/flexfold/examples)
install(DIRECTORY include/flexfold DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT flexfoldTargets NAMESPACE flexfold:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flexfold)
configure_package_config_file(cmake/flexfoldConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/flexfoldConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flexfold
  PATH_VARS CMAKE_INSTALL_INCLUDEDIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/flexfoldConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/flexfoldConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/flexfoldConfigVersion.cmake
  cmake/flexfoldNoNDEBUG.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flexfold)

# --------------------------------------------------------------- tests ----
if(FLEXFOLD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FLEXFOLD_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FLEXFOLD_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
