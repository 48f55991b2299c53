# Runs examples/ExampleLinkageFold briefly (docs/composing.md, "Connecting to
# the plate": a crank on the inner panel folds the outer plate through a rod
# that ends on a PlatePointFrame) and checks what it prints: the crank folds
# the free fold hinge, the rod and the plate-point frame hold to the
# integrator's constraint tolerance, and the energy balance closes.
#   cmake -DEXAMPLE=<program> -P LinkageFoldExample.cmake
include(${CMAKE_CURRENT_LIST_DIR}/ExampleOutput.cmake)
execute_process(COMMAND ${EXAMPLE} 0.6 ""
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
check_example_ran(ExampleLinkageFold)
# By t = 0.5 s the crank is at 70 deg and the fold near 42 deg.
expect_number("fold angle from [^ ]+ to ${num} deg" "largest fold angle" 30 above)
expect_number("constraint errors: rod max ${num} m" "rod error" 1e-7 below)
expect_number("plate-point frame max ${num}," "plate-point frame error" 1e-7 below)
expect_number("W_constraint\\| = ${num} J" "energy residual" 1e-5 below)
