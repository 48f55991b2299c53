# Every public header compiles on its own after `using namespace SimTK;` (the
# natural edit of a Simbody example): a translation unit per header,
#   #include "SimTKsimbody.h"
#   using namespace SimTK;
#   #include "flexfold/<layer>/<Header>.h"
# compiled with the project's compiler (syntax only). Two controls show that
# the check can fail here: Eigen included plainly after the directive must not
# compile (SimTK's generic operator!= breaks it), and through
# flexfold/element/SimTKSafeEigen.h it must.
#   cmake -DSOURCE_DIR=... -DWORK_DIR=... -DCXX=... -DINCLUDES="a|b" -P PublicHeaders.cmake
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(flags -std=c++17 -fsyntax-only -I${SOURCE_DIR}/include)
string(REPLACE "|" ";" INCLUDES "${INCLUDES}")
foreach(dir ${INCLUDES})
  list(APPEND flags -I${dir})
endforeach()

function(compiles name body result)
  file(WRITE "${WORK_DIR}/${name}.cpp"
    "#include \"SimTKsimbody.h\"\nusing namespace SimTK;\n${body}\nint main() { return 0; }\n")
  execute_process(COMMAND ${CXX} ${flags} "${WORK_DIR}/${name}.cpp"
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0)
    set(${result} ON PARENT_SCOPE)
  else()
    set(${result} OFF PARENT_SCOPE)
    string(SUBSTRING "${err}" 0 1500 head)
    set(${result}_message "${head}" PARENT_SCOPE)
  endif()
endfunction()

compiles(control_plain_eigen "#include <Eigen/Dense>" plain)
if(plain)
  message(FATAL_ERROR "control: <Eigen/Dense> after `using namespace SimTK;` compiled, so this "
                      "check could not see the trap it guards against")
endif()
compiles(control_safe_eigen
  "#include \"flexfold/element/SimTKSafeEigen.h\"\nstatic bool differ(const Eigen::Matrix2d& m) { return m != m; }"
  safe)
if(NOT safe)
  message(FATAL_ERROR "control: SimTKSafeEigen.h after `using namespace SimTK;` failed:\n${safe_message}")
endif()

file(GLOB_RECURSE headers RELATIVE "${SOURCE_DIR}/include" "${SOURCE_DIR}/include/flexfold/*.h")
list(SORT headers)
set(failed "")
set(count 0)
foreach(h ${headers})
  string(MAKE_C_IDENTIFIER "${h}" id)
  compiles(${id} "#include \"${h}\"" ok)
  math(EXPR count "${count} + 1")
  if(NOT ok)
    list(APPEND failed "${h}")
    message(STATUS "FAILS after using namespace SimTK: ${h}\n${ok_message}")
  endif()
endforeach()
list(LENGTH failed nfailed)
message(STATUS "${count} public headers compiled after `using namespace SimTK;`, ${nfailed} failed")
if(nfailed GREATER 0)
  message(FATAL_ERROR "public headers that do not compile after `using namespace SimTK;`: ${failed}")
endif()
file(REMOVE_RECURSE "${WORK_DIR}")
