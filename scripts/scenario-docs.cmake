# docs/scenario.md against `ridelab scenario keys --format markdown`:
#   cmake -DRIDELAB=build/ridelab -DDOC=docs/scenario.md -DMODE=check|write -P scripts/scenario-docs.cmake
# MODE=write rewrites DOC (the scenario-docs target); MODE=check fails when DOC differs from the
# command's output (the test Docs.ScenarioKeysCurrent), saying how to regenerate it.
execute_process(COMMAND ${RIDELAB} scenario keys --format markdown
                OUTPUT_VARIABLE generated RESULT_VARIABLE code)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "${RIDELAB} scenario keys --format markdown failed (exit ${code})")
endif()
if(MODE STREQUAL "write")
  file(WRITE ${DOC} "${generated}")
  message(STATUS "wrote ${DOC}")
  return()
endif()
if(EXISTS ${DOC})
  file(READ ${DOC} committed)
else()
  set(committed "")
endif()
if(NOT committed STREQUAL generated)
  message(FATAL_ERROR "${DOC} is not what `ridelab scenario keys --format markdown` prints: a "
                      "scenario key changed in the reader. Regenerate it with\n"
                      "  cmake --build build --target scenario-docs\n"
                      "(or build/ridelab scenario keys --format markdown > docs/scenario.md) "
                      "and commit it.")
endif()
