# libFuzzer targets (clang), one per reader. Built by the `fuzz` preset; `make fuzz` runs each for
# a bounded time (scripts/run-fuzz). The checks each input is held to are in reader_checks.hpp
# (and fis_reader_fuzz.cpp); tests/fuzz/reader_regressions_test.cpp replays what they found.
# A UBSan report stops the run like an ASan one: it is a finding, not a warning in a log.
set(RIDELAB_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)

add_executable(fuzz_fis_reader fis_reader_fuzz.cpp)
target_link_libraries(fuzz_fis_reader PRIVATE ridelab::fuzzy)

foreach(reader scenario_reader road_csv_reader trace_csv_reader)
  add_executable(fuzz_${reader} ${reader}_fuzz.cpp)
  target_link_libraries(fuzz_${reader} PRIVATE ridelab::scenario)
endforeach()
target_compile_definitions(fuzz_scenario_reader PRIVATE RIDELAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

foreach(target fuzz_fis_reader fuzz_scenario_reader fuzz_road_csv_reader fuzz_trace_csv_reader)
  target_compile_options(${target} PRIVATE ${RIDELAB_FUZZ_FLAGS})
  target_link_options(${target} PRIVATE ${RIDELAB_FUZZ_FLAGS})
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endforeach()
# the shaker test profile reader (scenario/profile_file.hpp)
add_executable(fuzz_profile_reader profile_reader_fuzz.cpp)
target_link_libraries(fuzz_profile_reader PRIVATE ridelab::scenario)
target_compile_options(fuzz_profile_reader PRIVATE ${RIDELAB_FUZZ_FLAGS})
target_link_options(fuzz_profile_reader PRIVATE ${RIDELAB_FUZZ_FLAGS})
set_target_properties(fuzz_profile_reader PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# `ridelab fis codegen`'s model (codegen/codegen.hpp): what the generated C computes
add_executable(fuzz_codegen codegen_fuzz.cpp)
target_link_libraries(fuzz_codegen PRIVATE ridelab::codegen)
target_compile_options(fuzz_codegen PRIVATE ${RIDELAB_FUZZ_FLAGS})
target_link_options(fuzz_codegen PRIVATE ${RIDELAB_FUZZ_FLAGS})
set_target_properties(fuzz_codegen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The libraries themselves are instrumented too, so that coverage guides the fuzzers into the
# readers; whatever links them (the ridelab executable of this build too) links the sanitizers.
get_property(layer_libs GLOBAL PROPERTY RIDELAB_LAYER_TARGETS)
set(compiled_libs)
foreach(lib ${layer_libs})
  get_target_property(type ${lib} TYPE)
  if(NOT type STREQUAL "INTERFACE_LIBRARY")
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                           -fno-sanitize-recover=undefined)
    target_link_options(${lib} INTERFACE -fsanitize=address,undefined)
    list(APPEND compiled_libs ${lib})
  endif()
endforeach()
# scenario.cpp captures a structured binding in a lambda (warped_fis: `[name, p]`), which clang
# 14, Debian 12's, rejects (it came in clang 16); its owner is to spell the binding out. Until
# then this build compiles a copy of it with that one loop spelled out, and nothing else changed;
# with the line gone from scenario.cpp the copy is not made and the file is compiled as it is.
set(RIDELAB_SCENARIO_CPP ${PROJECT_SOURCE_DIR}/src/ridelab/scenario/scenario.cpp)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${RIDELAB_SCENARIO_CPP})
file(READ ${RIDELAB_SCENARIO_CPP} scenario_text)
set(binding_loop "for (const auto& [name, p] : c.mf_warp) {")
string(FIND "${scenario_text}" "${binding_loop}" at)
if(NOT at EQUAL -1 AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang" AND CMAKE_CXX_COMPILER_VERSION
   VERSION_LESS 16)
  string(REPLACE "${binding_loop}"
         "for (const auto& entry : c.mf_warp) { const auto& name = entry.first; const auto& p = entry.second;"
         scenario_text "${scenario_text}")
  file(WRITE ${PROJECT_BINARY_DIR}/clang14/scenario.cpp.new "${scenario_text}")
  file(COPY_FILE ${PROJECT_BINARY_DIR}/clang14/scenario.cpp.new
       ${PROJECT_BINARY_DIR}/clang14/scenario.cpp ONLY_IF_DIFFERENT)  # no rebuild when unchanged
  get_target_property(scenario_sources ridelab_scenario SOURCES)
  list(REMOVE_ITEM scenario_sources ${RIDELAB_SCENARIO_CPP})
  list(APPEND scenario_sources ${PROJECT_BINARY_DIR}/clang14/scenario.cpp)
  set_property(TARGET ridelab_scenario PROPERTY SOURCES ${scenario_sources})
  message(STATUS "fuzz: compiling a copy of scenario.cpp with its [name, p] binding spelled out "
                 "(clang ${CMAKE_CXX_COMPILER_VERSION} rejects it in a lambda)")
endif()

# as in the asan preset: under ASan Eigen would switch to its own aligned allocator, which
# Debian's libpagmo (built without ASan) does not know
foreach(lib ${compiled_libs})
  target_compile_definitions(${lib} PUBLIC EIGEN_MALLOC_ALREADY_ALIGNED=1)
endforeach()

# The readers link the scenario layer and what it links (the layers below it): this build does not
# compile the layers above it (evaluation, analysis, report, sweep, tune, fit, cluster), nor the
# ridelab executable that would need them: a quarter less to compile under the sanitizers.
foreach(lib ridelab_evaluation ridelab_analysis ridelab_report ridelab_sweep ridelab_tune
            ridelab_fit ridelab_cluster ridelab)
  get_target_property(type ${lib} TYPE)
  if(NOT type STREQUAL "INTERFACE_LIBRARY")
    set_target_properties(${lib} PROPERTIES EXCLUDE_FROM_ALL ON)
  endif()
endforeach()
