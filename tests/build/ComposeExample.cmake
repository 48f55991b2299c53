# Runs examples/ExampleComposePendulum (docs/composing.md) for a short time
# and checks what it prints: the host's randomisation left the plate's
# coordinates at zero, the energy of the conservative chain is kept to 1e-4
# of its largest kinetic energy, the fin stays valid, and (with the
# renderer) it wrote its images.
#   cmake -DEXAMPLE=<program> -DWORK_DIR=<dir> -DHAVE_RENDER=ON|OFF -P ComposeExample.cmake
file(REMOVE_RECURSE ${WORK_DIR})
include(${CMAKE_CURRENT_LIST_DIR}/ExampleOutput.cmake)
execute_process(COMMAND ${EXAMPLE} 0.5 ${WORK_DIR}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
check_example_ran(ExampleComposePendulum)
if(NOT out MATCHES "plate coordinates after the randomisation: max \\|eta\\| = 0 \\(untouched\\)")
  message(FATAL_ERROR "the randomisation loop changed the plate's coordinates")
endif()
if(NOT out MATCHES "= ([0-9.e+-]+) of the largest kinetic energy")
  message(FATAL_ERROR "no energy line")
endif()
set(drift ${CMAKE_MATCH_1})
if(NOT drift LESS 1e-4)
  message(FATAL_ERROR "energy drift ${drift} of the largest kinetic energy (allowed 1e-4)")
endif()
if(NOT out MATCHES "worst validity valid:")
  message(FATAL_ERROR "the fin left the valid range of its theory")
endif()
if(HAVE_RENDER)
  foreach(i 0 1 2 3 4)
    if(NOT EXISTS ${WORK_DIR}/pendulum_${i}.png)
      message(FATAL_ERROR "image pendulum_${i}.png was not written")
    endif()
  endforeach()
endif()
