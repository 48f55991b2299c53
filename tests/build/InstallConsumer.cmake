# Installs the built project into a scratch prefix, then configures, builds and
# runs examples/installed (a separate project using find_package(flexfold)),
# Release with -DNDEBUG in its CMAKE_CXX_FLAGS: the consumer fails if NDEBUG
# reaches its compile (Debian's Simbody 3.7 trap), and the configure must
# announce that it removed NDEBUG. Then the installed `flexfold` runs from the
# prefix (libraries found relative to the program: RUNPATH $ORIGIN/../lib),
# and the documentation and examples are installed under share/.
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/installed -B ${WORK_DIR}/build
  -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release
  # as a consumer's CXXFLAGS might: the installed package must still keep NDEBUG out
  -DCMAKE_CXX_FLAGS=-DNDEBUG RESULT_VARIABLE rc OUTPUT_VARIABLE cfg_out ERROR_VARIABLE cfg_err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the consumer failed: ${rc}\n${cfg_out}${cfg_err}")
endif()
if(NOT cfg_out MATCHES "flexfold: removed NDEBUG from CMAKE_CXX_FLAGS")
  message(FATAL_ERROR "find_package(flexfold) did not announce that it removed NDEBUG:\n${cfg_out}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/build RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the consumer failed: ${rc}")
endif()
execute_process(COMMAND ${WORK_DIR}/build/installed_consumer RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the consumer failed: ${rc}")
endif()
if(NOT out MATCHES "first frequency")
  message(FATAL_ERROR "the consumer did not print its result")
endif()

# The installed program runs from the prefix, with no LD_LIBRARY_PATH, and
# finds its libraries through a runtime path relative to itself.
set(prog ${WORK_DIR}/prefix/bin/flexfold)
find_program(READELF readelf)
if(READELF)
  execute_process(COMMAND ${READELF} -d ${prog} OUTPUT_VARIABLE dyn RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0 OR NOT dyn MATCHES "R(UN)?PATH[^\n]*\\$ORIGIN/\\.\\./lib")
    message(FATAL_ERROR "the installed flexfold has no runtime path relative to itself:\n${dyn}")
  endif()
endif()
# Moved to another prefix (as a relocated install or a package would be).
file(RENAME ${WORK_DIR}/prefix ${WORK_DIR}/moved-prefix)
set(prog ${WORK_DIR}/moved-prefix/bin/flexfold)
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=LD_LIBRARY_PATH ${prog} modes
  ${WORK_DIR}/moved-prefix/share/flexfold/examples/models/section3-outer-plate.toml
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the installed flexfold did not run from its prefix: ${rc}\n${out}${err}")
endif()
if(NOT out MATCHES "21\\.0")
  message(FATAL_ERROR "the installed flexfold modes printed no 21.0 Hz first mode:\n${out}${err}")
endif()
foreach(f share/doc/flexfold/README.md share/doc/flexfold/composing.md
    share/doc/flexfold/theory.md share/flexfold/examples/ExampleComposePendulum.cpp
    share/flexfold/examples/installed/CMakeLists.txt)
  if(NOT EXISTS ${WORK_DIR}/moved-prefix/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
message(STATUS "installed flexfold ran from a moved prefix: ${out}")
