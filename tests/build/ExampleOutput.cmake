# Shared by the scripts that run an example and check what it prints
# (ClosedLoopExample.cmake, LinkageFoldExample.cmake, ComposeExample.cmake),
# after their execute_process(... RESULT_VARIABLE rc OUTPUT_VARIABLE out
# ERROR_VARIABLE err):
#   check_example_ran(<name>)   prints the output, fails on a non-zero exit;
#   expect_number(<regex> <what> <bound> below|above)
#                               the number the regex's first group captures
#                               in `out` is below (above) the bound;
#   ${num}                      a regex group for a number.
set(num "([0-9.e+-]+)")
macro(check_example_ran name)
  message(STATUS "${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${name} failed: ${rc}")
  endif()
endmacro()
function(expect_number regex what bound relation)
  if(NOT out MATCHES "${regex}")
    message(FATAL_ERROR "no line for ${what} (${regex})")
  endif()
  set(x ${CMAKE_MATCH_1})
  if(relation STREQUAL "below" AND NOT x LESS ${bound})
    message(FATAL_ERROR "${what} = ${x}, expected below ${bound}")
  elseif(relation STREQUAL "above" AND NOT x GREATER ${bound})
    message(FATAL_ERROR "${what} = ${x}, expected above ${bound}")
  endif()
  message(STATUS "${what} = ${x} (${relation} ${bound})")
endfunction()
