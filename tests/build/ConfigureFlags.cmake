# BuildFlags.ConfigureStripsNDEBUG: configures the project (Release, and
# -DNDEBUG injected through CMAKE_CXX_FLAGS, as CXXFLAGS or a packager would)
# in a scratch directory and checks every compile command in
# compile_commands.json: optimised (-O2), and NDEBUG never left defined:
# no -DNDEBUG at all, and -UNDEBUG present.
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}
  -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS=-DNDEBUG -DNDEBUG=1"
  -DCMAKE_EXPORT_COMPILE_COMMANDS=ON
  -DFLEXFOLD_BUILD_TESTS=OFF -DFLEXFOLD_BUILD_BENCH=OFF -DFLEXFOLD_BUILD_RENDER=OFF
  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring failed: ${rc}\n${err}")
endif()
file(READ ${WORK_DIR}/compile_commands.json cc)
string(JSON n LENGTH "${cc}")
if(n LESS 5)
  message(FATAL_ERROR "only ${n} compile commands")
endif()
math(EXPR last "${n} - 1")
foreach(i RANGE ${last})
  string(JSON cmd GET "${cc}" ${i} command)
  string(JSON src GET "${cc}" ${i} file)
  if(cmd MATCHES "-DNDEBUG")
    message(FATAL_ERROR "${src} is compiled with NDEBUG defined:\n${cmd}")
  endif()
  if(NOT cmd MATCHES " -UNDEBUG( |$)")
    message(FATAL_ERROR "${src} is compiled without -UNDEBUG:\n${cmd}")
  endif()
  if(NOT cmd MATCHES " -O2( |$)")
    message(FATAL_ERROR "${src} is not compiled with -O2:\n${cmd}")
  endif()
endforeach()
message(STATUS "${n} compile commands: -O2, -UNDEBUG, no -DNDEBUG")
