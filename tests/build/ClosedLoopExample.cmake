# Runs examples/ExampleClosedLoopDeck (docs/composing.md, "Closed loops") and
# checks what it prints: locking the deck in the Assembler is refused; the
# default tolerance leaves the loop open by more than a tight one and the
# deck's deflection is kept either way; a free driver keeps its angle and its
# speed only when locked; the static solve and projectU give consistent
# velocities; the energy balance of the run closes.
#   cmake -DEXAMPLE=<program> -P ClosedLoopExample.cmake
include(${CMAKE_CURRENT_LIST_DIR}/ExampleOutput.cmake)
execute_process(COMMAND ${EXAMPLE} 0.5
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
check_example_ran(ExampleClosedLoopDeck)
if(NOT out MATCHES "assembly, deck locked: refused \\(Ipopt: Not enough degrees of freedom")
  message(FATAL_ERROR "locking the deck in the Assembler was not refused as documented")
endif()
expect_number("default tolerance 0.0001: loop error ${num} m" "loop error, default tolerance" 1e-8 above)
expect_number("default tolerance 0.0001: loop error [^\n]* deck deflection changed by ${num}"
  "deflection change, default tolerance" 1e-12 below)
expect_number("tolerance 1e-10: loop error ${num} m" "loop error, tolerance 1e-10" 1e-10 below)
expect_number("tolerance 1e-10: loop error [^\n]* deck deflection changed by ${num}"
  "deflection change, tolerance 1e-10" 1e-12 below)
expect_number("tolerance 1e-10: [^\n]* \\|rocker - crank\\| ${num} rad \\(the parallelogram\\)"
  "branch, rocker - crank" 1e-10 below)
if(NOT out MATCHES "with lockMobilizer\\(crank\\) 0.2500 rad")
  message(FATAL_ERROR "the locked crank did not keep its angle")
endif()
expect_number("free crank set to 0.25 rad: Assembler gives ${num} rad" "unlocked crank angle" 0.2 below)
expect_number("projectU gives ${num} rad/s" "crank speed after projectU" 1.0 below)
if(NOT out MATCHES "locked at velocity 3.769911 rad/s")
  message(FATAL_ERROR "the crank locked at velocity level did not keep its speed")
endif()
expect_number("equilibrium: [^\n]* max \\|udot\\| ${num}" "equilibrium residual" 2e-9 below)
expect_number("after the static solve, ${num} after projectU" "loop velocity error after projectU" 1e-10 below)
expect_number("largest loop error ${num} m" "loop error during the run" 1e-9 below)
expect_number("= ${num} of the largest \\|W_motion\\|" "energy balance residual" 1e-8 below)
