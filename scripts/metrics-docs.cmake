# docs/metrics.md's table of every metric against `ridelab metrics list --format markdown` (the
# one catalog, evaluation/catalog.hpp): the lines between the markers below are the command's
# output.
#   cmake -DRIDELAB=build/ridelab -DDOC=docs/metrics.md -DMODE=check|write -P scripts/metrics-docs.cmake
# MODE=write rewrites them (the metrics-docs target); MODE=check fails when they differ (the test
# Docs.MetricsListCurrent), saying how to regenerate them.
set(begin "<!-- BEGIN ridelab metrics list --format markdown (generated: do not edit) -->\n")
set(end "<!-- END ridelab metrics list -->\n")
execute_process(COMMAND ${RIDELAB} metrics list --format markdown
                OUTPUT_VARIABLE generated RESULT_VARIABLE code)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "${RIDELAB} metrics list --format markdown failed (exit ${code})")
endif()
file(READ ${DOC} doc)
string(FIND "${doc}" "${begin}" b)
string(FIND "${doc}" "${end}" e)
if(b EQUAL -1 OR e EQUAL -1 OR e LESS b)
  message(FATAL_ERROR "${DOC} lacks the markers of the generated metrics table:\n${begin}${end}")
endif()
string(LENGTH "${begin}" bl)
math(EXPR from "${b} + ${bl}")
math(EXPR count "${e} - ${from}")
string(SUBSTRING "${doc}" ${from} ${count} committed)
if(MODE STREQUAL "write")
  string(SUBSTRING "${doc}" 0 ${from} head)
  string(SUBSTRING "${doc}" ${e} -1 tail)
  file(WRITE ${DOC} "${head}${generated}${tail}")
  message(STATUS "wrote ${DOC}")
  return()
endif()
if(NOT committed STREQUAL generated)
  message(FATAL_ERROR "${DOC}'s metrics table is not what `ridelab metrics list --format "
                      "markdown` prints: a metric changed in the catalog. Regenerate it with\n"
                      "  cmake --build build-ci --target metrics-docs\n"
                      "and commit it.")
endif()
