# BuildFlags.FuzzBuildConfigures: configures the libFuzzer build of
# scripts/run-fuzz.sh (clang, FLEXFOLD_BUILD_FUZZ=ON) in a scratch directory
# and checks that its instrumented core holds the file readers and the layers
# below them, so that a change to the source layout cannot break the fuzzing
# step of CI unnoticed. Configure only: building it is run-fuzz.sh's job.
find_program(CLANGXX clang++)
if(NOT CLANGXX)
  message(FATAL_ERROR "clang++ not found (scripts/setup.sh installs clang)")
endif()
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}
  -DCMAKE_CXX_COMPILER=${CLANGXX} -DCMAKE_BUILD_TYPE=Debug
  -DCMAKE_EXPORT_COMPILE_COMMANDS=ON
  -DFLEXFOLD_BUILD_FUZZ=ON -DFLEXFOLD_BUILD_TESTS=OFF -DFLEXFOLD_BUILD_BENCH=OFF
  -DFLEXFOLD_BUILD_RENDER=OFF
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the fuzz build failed: ${rc}\n${out}\n${err}")
endif()
file(READ ${WORK_DIR}/compile_commands.json cc)
string(JSON n LENGTH "${cc}")
set(files "")
math(EXPR last "${n} - 1")
foreach(i RANGE ${last})
  string(JSON src GET "${cc}" ${i} file)
  string(JSON cmd GET "${cc}" ${i} command)
  if(src MATCHES "/tests/fuzz/[A-Za-z]+Fuzz\\.cpp$" OR cmd MATCHES "flexfold_fuzz_core\\.dir")
    if(NOT cmd MATCHES "-fsanitize=fuzzer")
      message(FATAL_ERROR "${src} is compiled without fuzzer instrumentation:\n${cmd}")
    endif()
    list(APPEND files "${src}")
  endif()
endforeach()
# Every fuzz target, and the reader of each file type (io: model file; wing:
# wing and scenario files), is compiled.
file(GLOB targets ${SOURCE_DIR}/tests/fuzz/*Fuzz.cpp)
foreach(need ${targets} src/io/ModelFile.cpp src/wing/WingFile.cpp src/wing/ScenarioSpec.cpp
             src/element/PlateModel.cpp src/util/AtomicWrite.cpp)
  set(found OFF)
  foreach(f ${files})
    if(f MATCHES "${need}$")
      set(found ON)
    endif()
  endforeach()
  if(NOT found)
    message(FATAL_ERROR "the fuzz build does not compile ${need}")
  endif()
endforeach()
message(STATUS "fuzz build configures: ${n} compile commands")
