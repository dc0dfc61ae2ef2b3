find_package(GTest REQUIRED)
include(GoogleTest)

# Under ThreadSanitizer (the tsan preset) only the library tests with worker threads are built:
# sweep and tune (`make tsan` runs Sweep.*, Tune.* and Optimise.*; the command-line ones,
# SweepCli.* and TuneCli.*, take minutes under TSan and start no thread these do not, so they are
# not even compiled there); the rest gains nothing from it.
set(RIDELAB_THREADED_TESTS sim/sweep_test.cpp tune/tune_test.cpp)
if(RIDELAB_TSAN)
  add_executable(ridelab_tests ${RIDELAB_THREADED_TESTS})
else()
add_executable(ridelab_tests
  base/hash_test.cpp
  fuzzy/term_test.cpp
  fuzzy/operators_test.cpp
  fuzzy/fis_io_test.cpp
  fuzzy/engine_test.cpp
  fuzzy/exact_test.cpp
  fuzzy/golden_test.cpp
  fuzzy/bad_input_test.cpp
  fuzzy/scale_test.cpp
  cli/cli_test.cpp
  sim/sim_test.cpp
  sim/sample_test.cpp
  sim/scenario_test.cpp
  sim/hybrid_test.cpp
  sim/exact_zoh_test.cpp
  metrics/metrics_test.cpp
  control/fuzzy_inputs_test.cpp
  control/lqr_fis_test.cpp
  control/qp_test.cpp
  control/mpc_test.cpp
  metrics/comfort_between_samples_test.cpp
  evaluation/catalog_test.cpp
  metrics/chatter_test.cpp
  metrics/srs_test.cpp
  metrics/nongaussian_test.cpp
  metrics/fatigue_test.cpp
  metrics/psd_profile_test.cpp
  metrics/cargo_protection_test.cpp
  cli/reproduce_test.cpp
  cli/road_cli_test.cpp
  cli/resolution_cli_test.cpp
  cli/safety_cli_test.cpp
  report/output_folder_test.cpp
  model/mechanical_test.cpp
  model/plant_oracles_test.cpp
  sim/vehicle_sim_test.cpp
  model/frequency_response_test.cpp
  sim/sine_dwell_test.cpp
  sim/resolution_test.cpp
  cli/analysis_cli_test.cpp
  report/transmissibility_test.cpp
  report/envelope_test.cpp
  report/terminal_test.cpp
  report/html_svg_test.cpp
  cli/scenario_cli_test.cpp
  cli/scenario_keys_cli_test.cpp
  road/table_csv_test.cpp
  scenario/csv_columns_test.cpp
  scenario/road_covers_test.cpp
  scenario/kinds_test.cpp
  scenario/toml_text_test.cpp
  fuzz/reader_regressions_test.cpp
  control/semi_active_laws_test.cpp
  control/actuator_test.cpp
  control/piezo_test.cpp
  control/mr_damper_test.cpp
  sim/semi_active_sim_test.cpp
  scenario/semi_active_kinds_test.cpp
  scenario/actuator_kinds_test.cpp
  scenario/keys_test.cpp
  analysis/frontier_test.cpp
  analysis/sampled_covariance_test.cpp
  analysis/placement_test.cpp
  cli/frontier_cli_test.cpp
  cli/cargo_cli_test.cpp
  linalg/riccati_test.cpp
  control/h2_test.cpp
  control/lqr_test.cpp
  control/fuzzy_c_test.cpp
  codegen/codegen_test.cpp
  cli/fis_rules_test.cpp
  tune/tune_frontier_test.cpp
  tune/peers_test.cpp
  tune/tune_fis_test.cpp
  fit/fit_test.cpp
  cli/sweep_cli_test.cpp
  cli/tune_cli_test.cpp
  cli/fit_cli_test.cpp
  cli/out_commands_test.cpp
  cli/interrupt_cli_test.cpp
  cli/bad_input_cli_test.cpp
  ${RIDELAB_THREADED_TESTS})
endif()
target_link_libraries(ridelab_tests PRIVATE ridelab::core GTest::gtest GTest::gtest_main
                      ridelab_warnings)
target_include_directories(ridelab_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
ridelab_precompile(ridelab_tests <gtest/gtest.h>)
# The MPC's QP solver against Ipopt (Debian's coinor-libipopt-dev, scripts/install-deps): an
# independent interior-point solver as the reference of the same QPs.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(RIDELAB_IPOPT IMPORTED_TARGET ipopt)
endif()
if(RIDELAB_IPOPT_FOUND AND NOT RIDELAB_TSAN)
  target_sources(ridelab_tests PRIVATE control/qp_ipopt_test.cpp)
  target_link_libraries(ridelab_tests PRIVATE PkgConfig::RIDELAB_IPOPT)
  # its headers are not ours to hold to -Werror
  get_target_property(ipopt_includes PkgConfig::RIDELAB_IPOPT INTERFACE_INCLUDE_DIRECTORIES)
  target_include_directories(ridelab_tests SYSTEM PRIVATE ${ipopt_includes})
elseif(DEFINED ENV{CI} AND NOT RIDELAB_TSAN)
  message(FATAL_ERROR "Ipopt (coinor-libipopt-dev) is needed for the QP reference test "
                      "(scripts/install-deps)")
endif()
# The test files themselves are compiled with RIDELAB_TEST_CXX_FLAGS (the ci preset: -O1): what
# they exercise is the library and the executable, built at the build type's optimisation, and
# at -O3 the test files were 40% of the ci build. Not -O0: the template code a test file
# instantiates (Eigen's products, for one) is linked from it into the library's own calls too,
# and at -O0 that made the frontier and half-car tests ten times slower; at -O1 ctest takes the
# time it took with -O3.
set(RIDELAB_TEST_CXX_FLAGS "" CACHE STRING "Extra compile flags for the test files (e.g. -O0)")
if(RIDELAB_TEST_CXX_FLAGS)
  separate_arguments(ridelab_test_flags UNIX_COMMAND "${RIDELAB_TEST_CXX_FLAGS}")
  target_compile_options(ridelab_tests PRIVATE ${ridelab_test_flags})
endif()
target_compile_definitions(ridelab_tests PRIVATE
  RIDELAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  RIDELAB_BINARY="$<IF:$<BOOL:${RIDELAB_TSAN}>,${PROJECT_SOURCE_DIR}/build-ci/ridelab,$<TARGET_FILE:ridelab>>")
# Under TSan the few sweep and tune tests that start the command line run the ci build's
# build-ci/ridelab (make tsan builds it first): the threads they check are the library's, which the
# in-process tests run instrumented, and the CLI's eleven files are not compiled twice.
if(NOT RIDELAB_TSAN)
  add_dependencies(ridelab_tests ridelab)
endif()
gtest_discover_tests(ridelab_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)

# The layers are enforced by the build (docs/architecture.md, ridelab_layer in CMakeLists.txt):
# in the include context of the control layer's files a control, linalg, model or base header is
# found and a metrics header (a layer above) is not. The second test fails when the layers'
# include folders are gone (src as an include folder again) or control links metrics.
set(layer_check ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only
    "-I$<JOIN:$<TARGET_PROPERTY:ridelab_control,INCLUDE_DIRECTORIES>,$<SEMICOLON>-I>")
add_test(NAME Layers.ControlSeesItsOwnAndLowerHeaders
         COMMAND ${layer_check} ${CMAKE_CURRENT_SOURCE_DIR}/layers/control_includes.cpp
         COMMAND_EXPAND_LISTS)
add_test(NAME Layers.ControlCannotIncludeMetrics
         COMMAND ${layer_check} -DRIDELAB_INCLUDE_ABOVE
                 ${CMAKE_CURRENT_SOURCE_DIR}/layers/control_includes.cpp
         COMMAND_EXPAND_LISTS)
# clang: 'ridelab/metrics/peaks.hpp' file not found; GCC: ridelab/metrics/peaks.hpp: No such file
set_tests_properties(Layers.ControlCannotIncludeMetrics PROPERTIES PASS_REGULAR_EXPRESSION
                     "ridelab/metrics/peaks\\.hpp'?:? (file not found|No such file)")

# Every command of README.md runs as written (tests/readme/check_readme.py): the tour's commands
# in a temporary folder against this build, its Python block with the interpreter it names; the
# two make commands are what .ci/run runs on a clean clone.
if(NOT RIDELAB_TSAN AND TARGET ridelab_python AND EXISTS /usr/bin/python3)
  add_test(NAME Docs.ReadmeCommandsRun
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme/check_readme.py
                   $<TARGET_FILE:ridelab> ${PROJECT_BINARY_DIR}/python ${PROJECT_SOURCE_DIR})
  set_tests_properties(Docs.ReadmeCommandsRun PROPERTIES TIMEOUT 900 COST 3000)
endif()

# docs/scenario.md is what `ridelab scenario keys --format markdown` prints (scripts/
# scenario-docs.cmake; `cmake --build build --target scenario-docs` regenerates it).
if(NOT RIDELAB_TSAN)
  add_test(NAME Docs.ScenarioKeysCurrent
           COMMAND ${CMAKE_COMMAND} -DRIDELAB=$<TARGET_FILE:ridelab>
                   -DDOC=${PROJECT_SOURCE_DIR}/docs/scenario.md -DMODE=check
                   -P ${PROJECT_SOURCE_DIR}/scripts/scenario-docs.cmake)
  add_test(NAME Docs.MetricsListCurrent
           COMMAND ${CMAKE_COMMAND} -DRIDELAB=$<TARGET_FILE:ridelab>
                   -DDOC=${PROJECT_SOURCE_DIR}/docs/metrics.md -DMODE=check
                   -P ${PROJECT_SOURCE_DIR}/scripts/metrics-docs.cmake)
endif()

# The report as a reader sees it: headless Chromium (Debian chromium), no console errors, the
# figures rendered. Needs python3 (standard library only) and chromium, both from install-deps.
find_program(RIDELAB_CHROMIUM NAMES chromium chromium-browser)
find_program(RIDELAB_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(RIDELAB_CHROMIUM AND RIDELAB_PYTHON3)
  add_test(NAME Browser.ReportRendersInChromium
           COMMAND ${RIDELAB_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/browser/report_in_chromium.py
                   $<TARGET_FILE:ridelab>
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(Browser.ReportRendersInChromium PROPERTIES TIMEOUT 300)
elseif(DEFINED ENV{CI})
  message(FATAL_ERROR "chromium and python3 are needed for the browser test (scripts/install-deps)")
else()
  message(WARNING "chromium or python3 not found: the browser test of the report is not built")
endif()

# `ridelab fis view` in a real browser (tests/viewer/check_fis_view.py): headless Chromium driven
# by Selenium (Debian's chromium-driver, python3-selenium); the page's crisp outputs, for typed
# values and moved sliders, digit for digit those of `ridelab fis eval`.
find_program(RIDELAB_CHROMEDRIVER NAMES chromedriver)
execute_process(COMMAND ${RIDELAB_PYTHON3} -c "import selenium" RESULT_VARIABLE no_selenium
                OUTPUT_QUIET ERROR_QUIET)
# The frontier figure at 16 controllers (tests/browser/frontier_in_chromium.py): no two texts of
# it overlap in Chromium, every controller numbered.
if(RIDELAB_CHROMEDRIVER AND RIDELAB_PYTHON3 AND no_selenium EQUAL 0)
  add_test(NAME Browser.FrontierFigureTextsDoNotOverlap
           COMMAND ${RIDELAB_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/browser/frontier_in_chromium.py
                   --ridelab $<TARGET_FILE:ridelab> --work ${PROJECT_BINARY_DIR}/frontier-figure-check
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(Browser.FrontierFigureTextsDoNotOverlap PROPERTIES TIMEOUT 300 COST 200)
endif()
if(RIDELAB_EMXX AND RIDELAB_CHROMEDRIVER AND RIDELAB_PYTHON3 AND no_selenium EQUAL 0)
  add_test(NAME Browser.FisViewMatchesFisEvalDigitForDigit
           COMMAND ${RIDELAB_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/viewer/check_fis_view.py
                   --ridelab $<TARGET_FILE:ridelab> --work ${PROJECT_BINARY_DIR}/fis-view-check
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(Browser.FisViewMatchesFisEvalDigitForDigit PROPERTIES TIMEOUT 300 COST 300)
elseif(DEFINED ENV{CI})
  message(FATAL_ERROR "emscripten, chromium-driver and python3-selenium are needed for the FIS "
                      "viewer's browser test (scripts/install-deps)")
else()
  message(WARNING "emscripten, chromedriver or selenium not found: the viewer's test is not built")
endif()

# `ridelab fis codegen` as an embedded engineer uses it (tests/codegen/check_codegen.py): the
# written C compiled warning-free by gcc and clang (-std=c99 -Wall -Wextra -Wpedantic -Werror
# -Wconversion -Wdouble-promotion), run on 10^4 random inputs and every knot (fixed point under
# UBSan) and compared with `ridelab fis eval`; the paper's FIS also cross-compiled for a
# Cortex-M4F and a Cortex-M0 (sizes printed) and run on 32-bit ARM under qemu-arm. Every
# committed golden FIS in every variant, split in two tests so that ctest runs them side by side.
find_program(RIDELAB_ARM_LINUX_GCC arm-linux-gnueabihf-gcc)
find_program(RIDELAB_ARM_EABI_GCC arm-none-eabi-gcc)
find_program(RIDELAB_QEMU_ARM qemu-arm)
find_program(RIDELAB_CLANG_C clang)
find_program(RIDELAB_GCC_C gcc)
if(RIDELAB_TSAN)
  # (the tsan build runs the threaded library tests only)
elseif(RIDELAB_PYTHON3 AND RIDELAB_CLANG_C AND RIDELAB_GCC_C)
  set(cg ${RIDELAB_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/codegen/check_codegen.py
      --ridelab $<TARGET_FILE:ridelab> --expect-ok-or-refused)
  set(cg_work ${PROJECT_BINARY_DIR}/codegen-check)
  if(RIDELAB_ARM_LINUX_GCC AND RIDELAB_ARM_EABI_GCC AND RIDELAB_QEMU_ARM)
    set(cg_arm --cross --sizes)
  elseif(DEFINED ENV{CI})
    message(FATAL_ERROR "gcc-arm-none-eabi, gcc-arm-linux-gnueabihf and qemu-user are needed "
                        "for the codegen tests on ARM (scripts/install-deps)")
  else()
    message(WARNING "no ARM cross compilers or qemu-arm: the codegen tests run on the host only")
    set(cg_arm)
  endif()
  add_test(NAME Codegen.PaperEveryVariant
           COMMAND ${cg} --work ${cg_work}/paper ${cg_arm} --jobs 1 data/paper.fis
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME Codegen.PaperLookupTables
           COMMAND ${cg} --work ${cg_work}/tables data/paper.fis ${cg_arm} --jobs 1
                   --table 9,9,5 --centroid sampled
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  file(GLOB cg_golden ${CMAKE_CURRENT_SOURCE_DIR}/golden/fis/*.fis)
  list(SORT cg_golden)
  list(APPEND cg_golden ${PROJECT_SOURCE_DIR}/data/gain-schedule.fis)
  list(LENGTH cg_golden cg_n)
  math(EXPR cg_half "${cg_n} / 2")
  list(SUBLIST cg_golden 0 ${cg_half} cg_golden_a)
  list(SUBLIST cg_golden ${cg_half} -1 cg_golden_b)
  add_test(NAME Codegen.GoldenFirstHalf COMMAND ${cg} --work ${cg_work}/golden-a --jobs 1 ${cg_golden_a}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME Codegen.GoldenSecondHalf COMMAND ${cg} --work ${cg_work}/golden-b --jobs 1 ${cg_golden_b}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  if(cg_arm)
    add_test(NAME Codegen.DocsExampleAsWritten
             COMMAND ${RIDELAB_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/codegen/docs_example.py
                     $<TARGET_FILE:ridelab> ${PROJECT_SOURCE_DIR})
  endif()
  set_tests_properties(Codegen.PaperEveryVariant Codegen.PaperLookupTables
                       Codegen.GoldenFirstHalf Codegen.GoldenSecondHalf PROPERTIES TIMEOUT 600)
  # the longest tests first, so that ctest -j2 runs the rest beside them
  set_tests_properties(Codegen.GoldenFirstHalf Codegen.GoldenSecondHalf PROPERTIES COST 10000)
  set_tests_properties(Codegen.PaperEveryVariant PROPERTIES COST 5000)
elseif(DEFINED ENV{CI})
  message(FATAL_ERROR "python3, gcc and clang are needed for the codegen tests (scripts/install-deps)")
endif()

# The Python module (python/tests, pytest): one ctest test per file, against the executable and
# the source tree's data; then the example notebook and script run as a user runs them.
if(TARGET ridelab_python)
  set(RIDELAB_PYTHON_ENV PYTHONPATH=${PROJECT_BINARY_DIR}/python
      RIDELAB_BINARY=$<TARGET_FILE:ridelab> RIDELAB_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      PYTHONDONTWRITEBYTECODE=1 MPLBACKEND=Agg)
  foreach(pair Fis:fis Scenario:scenario RoadAndAnalyze:road_analyze Readme:readme Dask:dask)
    string(REPLACE ":" ";" pair ${pair})
    list(GET pair 0 name)
    list(GET pair 1 file)
    add_test(NAME Python.${name}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${PROJECT_SOURCE_DIR}/python/tests/test_${file}.py
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(Python.${name} PROPERTIES ENVIRONMENT "${RIDELAB_PYTHON_ENV}"
                         TIMEOUT 300)
  endforeach()
  # One path from a scenario to its numbers (evaluation/): on every shipped scenario, simulate, a
  # one-case sweep and Python's run give the same doubles for every metric they share; on a
  # dozen (the tunable kinds: quarter car, half car, cargo, piezo, MR damper, generated C), a
  # one-generation tune's objectives are what Python and a sweep give at the same gains.
  file(GLOB agreement_scenarios RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/data/*.toml
       ${PROJECT_SOURCE_DIR}/data/baselines/*.toml ${PROJECT_SOURCE_DIR}/data/paper-fitted/*.toml
       ${PROJECT_SOURCE_DIR}/data/vehicles/*.toml)
  list(SORT agreement_scenarios)
  set(agreement ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/evaluation/check_agreement.py
      --ridelab $<TARGET_FILE:ridelab> --python ${PROJECT_BINARY_DIR}/python)
  add_test(NAME Evaluation.EveryCommandGivesTheSameNumbers
           COMMAND ${agreement} --work ${PROJECT_BINARY_DIR}/agreement --tune-limit 0
                   ${agreement_scenarios}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME Evaluation.TuneGivesTheSameNumbers
           COMMAND ${agreement} --work ${PROJECT_BINARY_DIR}/agreement-tune
                   data/paper.toml data/paper-fitted/passive-acceleration.toml
                   data/paper-fitted/pid.toml data/paper-fitted/fuzzy.toml data/paper-piezo.toml
                   data/paper-codegen.toml data/mr-damper-bump.toml data/baselines-semi-active.toml
                   data/baselines/halfcar-bump-semi.toml data/baselines/halfcar-tied-step-ideal.toml
                   data/baselines/van-bump-ideal.toml data/vehicles/cargo-pallet-corrugated.toml
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(Evaluation.EveryCommandGivesTheSameNumbers Evaluation.TuneGivesTheSameNumbers
                       PROPERTIES ENVIRONMENT "${RIDELAB_PYTHON_ENV}" TIMEOUT 900 COST 3000)
  # examples/python as a user runs them, each into a temporary folder that is removed after
  add_test(NAME Python.ExampleScript
           COMMAND sh -c "d=$(mktemp -d) && \"$0\" \"$1\" \"$d/figures\"; r=$?; rm -rf \"$d\"; exit $r"
                   ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/ridelab_tour.py
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  find_program(RIDELAB_NBCONVERT jupyter-nbconvert)
  if(RIDELAB_NBCONVERT)
    add_test(NAME Python.Notebook
             COMMAND sh -c "d=$(mktemp -d) && \"$0\" --to notebook --execute --output-dir \"$d\" \"$1\"; r=$?; rm -rf \"$d\"; exit $r"
                     ${RIDELAB_NBCONVERT} ${PROJECT_SOURCE_DIR}/examples/python/ridelab_tour.ipynb
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(Python.Notebook PROPERTIES ENVIRONMENT "${RIDELAB_PYTHON_ENV}"
                         TIMEOUT 300)
  elseif(DEFINED ENV{CI})
    message(FATAL_ERROR "jupyter-nbconvert is needed to run the example notebook (scripts/install-deps)")
  endif()
  set_tests_properties(Python.ExampleScript PROPERTIES ENVIRONMENT "${RIDELAB_PYTHON_ENV}"
                       TIMEOUT 300)
endif()

# Sweeps on the ranks of an MPI job (tests/cluster/check_mpi_sweep.py): 3 ranks give one
# process's table byte for byte; a rank killed mid-run leaves the finished cases, which --resume
# completes on 2 ranks and in one process alike. Tunes (check_mpi_tune.py): 3 ranks x 1 thread
# give 1 process x 3 threads' files byte for byte, migrating or not; a killed rank leaves the
# checkpoint, which --resume completes on 3 ranks and in one process to the uninterrupted run.
if(RIDELAB_TSAN OR RIDELAB_FUZZ)
  # (not in the sanitizer builds)
elseif(RIDELAB_MPIRUN AND RIDELAB_PYTHON3)
  set(mpi_check ${RIDELAB_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/cluster/check_mpi_sweep.py
      --ridelab $<TARGET_FILE:ridelab> --mpirun ${RIDELAB_MPIRUN}
      --work ${PROJECT_BINARY_DIR}/mpi-check)
  add_test(NAME Mpi.SweepOnThreeRanksIsTheSingleProcessTable COMMAND ${mpi_check} identical
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME Mpi.KilledRankKeepsTheFinishedCasesAndResumeCompletes COMMAND ${mpi_check} kill
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set(mpi_tune_check ${RIDELAB_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/cluster/check_mpi_tune.py
      --ridelab $<TARGET_FILE:ridelab> --mpirun ${RIDELAB_MPIRUN}
      --work ${PROJECT_BINARY_DIR}/mpi-tune-check)
  add_test(NAME Mpi.TuneOnThreeRanksIsTheSingleProcessRun COMMAND ${mpi_tune_check} identical
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME Mpi.TuneWithAKilledRankResumesToTheUninterruptedRun COMMAND ${mpi_tune_check} kill
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(Mpi.SweepOnThreeRanksIsTheSingleProcessTable
                       Mpi.KilledRankKeepsTheFinishedCasesAndResumeCompletes
                       Mpi.TuneOnThreeRanksIsTheSingleProcessRun
                       Mpi.TuneWithAKilledRankResumesToTheUninterruptedRun
                       PROPERTIES TIMEOUT 300 COST 500 RESOURCE_LOCK mpi)
elseif(DEFINED ENV{CI})
  message(FATAL_ERROR "mpirun (openmpi-bin) and python3 are needed for the MPI tests")
endif()
