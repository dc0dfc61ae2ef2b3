cmake_minimum_required(VERSION 3.25)
project(ridelab VERSION 0.1.0 LANGUAGES CXX C
        DESCRIPTION "Design, simulate and compare active vehicle suspension controllers")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RIDELAB_WERROR "Treat warnings as errors" OFF)
option(RIDELAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RIDELAB_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(RIDELAB_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(RIDELAB_BUILD_BENCH "Build the benchmarks (build/ridelab-bench)" ${PROJECT_IS_TOP_LEVEL})

# Warnings live on an INTERFACE target so that every ridelab target gets the same set.
add_library(ridelab_warnings INTERFACE)
target_compile_options(ridelab_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wconversion -Wno-sign-conversion)
# GCC 12 reports false -Wrestrict, -Wstringop-overflow and -Warray-bounds positives inside
# std::string's operator+ at -O3 (GCC bug 105329: a memcpy "bound between 2^63 and 2^64", or a
# "pointer overflow", in char_traits.h); the warnings say nothing about our code there.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(ridelab_warnings INTERFACE -Wno-restrict -Wno-stringop-overflow
                         -Wno-array-bounds)
endif()
if(RIDELAB_WERROR)
  target_compile_options(ridelab_warnings INTERFACE -Werror)
endif()
if(RIDELAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  # Under ASan Eigen stops trusting glibc's 16-byte aligned malloc and switches to its own
  # aligned allocator; Debian's libpagmo (built without ASan) frees Eigen memory our code
  # allocated (cmaes), so both sides must agree: keep glibc's, as the library does.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
# ThreadSanitizer (the tsan preset: sweep and tune tests). Debian's libpagmo and TBB are not
# instrumented; tests/tsan.supp says which of their reports are suppressed, and why.
option(RIDELAB_TSAN "Build with ThreadSanitizer" OFF)
if(RIDELAB_TSAN)
  if(RIDELAB_SANITIZE)
    message(FATAL_ERROR "RIDELAB_TSAN and RIDELAB_SANITIZE (ASan) cannot be combined")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

find_package(Boost 1.74 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(pagmo REQUIRED)
find_package(Threads REQUIRED)
# SLICOT (Debian libslicot-dev): the Riccati and Lyapunov solvers of linalg/riccati.cpp. A
# Fortran 77 library; LAPACK and BLAS beneath it (libgfortran comes with them).
find_library(SLICOT_LIBRARY slicot REQUIRED)
find_package(LAPACK REQUIRED)

# Precompiled headers: the heavy third-party headers every file of a target includes (Eigen,
# nlohmann-json, CLI11, GoogleTest), parsed and their common templates instantiated once per
# target instead of once per file. It is a build-time measure only (nothing here defines a macro
# before an include); RIDELAB_PCH=OFF builds without.
option(RIDELAB_PCH "Precompile the third-party headers of each target" ON)
set(RIDELAB_PCH_COMMON <algorithm> <cmath> <functional> <map> <memory> <optional> <stdexcept>
    <string> <vector> <Eigen/Dense> <nlohmann/json.hpp>)
function(ridelab_precompile target)
  if(RIDELAB_PCH)
    target_precompile_headers(${target} PRIVATE ${RIDELAB_PCH_COMMON} ${ARGN})
  endif()
endfunction()

configure_file(src/ridelab/version.hpp.in ${PROJECT_BINARY_DIR}/generated/ridelab/version.hpp @ONLY)

add_library(ridelab_fuzzy
  src/ridelab/fuzzy/term.cpp
  src/ridelab/fuzzy/term_cells.cpp
  src/ridelab/fuzzy/operators.cpp
  src/ridelab/fuzzy/fis.cpp
  src/ridelab/fuzzy/fis_io.cpp
  src/ridelab/fuzzy/engine.cpp
  src/ridelab/fuzzy/exact.cpp
  src/ridelab/fuzzy/describe.cpp
  src/ridelab/fuzzy/scale.cpp)
add_library(ridelab::fuzzy ALIAS ridelab_fuzzy)
target_include_directories(ridelab_fuzzy PUBLIC src ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(ridelab_fuzzy PUBLIC Boost::headers PRIVATE ridelab_warnings)

# viewer/: the FIS viewer's engine, ridelab's fuzzy/ compiled to WebAssembly by Debian's
# emscripten (em++) into one JavaScript file with the module inside (SINGLE_FILE), embedded with
# view.js and view.css into the library (cmake/embed_viewer.cmake) and from there into every page
# that shows a viewer. Without emscripten the viewer says it is not built in; CI requires it.
# Debian's emscripten runs its JavaScript optimiser with Debian's node modules (NODE_PATH), and
# its libc++ lacks floating-point from_chars/to_chars (text.hpp and fis_io.cpp stand in there).
# The sanitizer and fuzz builds embed no engine (their tests do not open the viewer).
find_program(RIDELAB_EMXX NAMES em++)
set(RIDELAB_VIEWER_ENGINE "")
if(RIDELAB_FUZZ OR RIDELAB_TSAN OR RIDELAB_SANITIZE)
  # no viewer engine
elseif(RIDELAB_EMXX)
  file(GLOB viewer_engine_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/ridelab/fuzzy/*.cpp)
  file(GLOB viewer_engine_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/ridelab/fuzzy/*.hpp)
  set(RIDELAB_VIEWER_ENGINE ${PROJECT_BINARY_DIR}/generated/viewer/engine.js)
  # -O2, not -Oz: -Oz made the module 17 % smaller but changed the last digit of a Sugeno output
  # against the native engine (the page must print fis eval's digits).
  # Boost.Math (header-only, for the exact centroid's quadrature) without the host's libc headers
  set(viewer_boost ${PROJECT_BINARY_DIR}/generated/viewer/include)
  file(MAKE_DIRECTORY ${viewer_boost})
  file(CREATE_LINK ${Boost_INCLUDE_DIRS}/boost ${viewer_boost}/boost SYMBOLIC)
  add_custom_command(
    OUTPUT ${RIDELAB_VIEWER_ENGINE}
    COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=/usr/share/nodejs ${RIDELAB_EMXX} -std=c++20 -O2
            -fexceptions -Wall -Werror -I${PROJECT_SOURCE_DIR}/src -isystem ${viewer_boost}
            ${PROJECT_SOURCE_DIR}/src/ridelab/viewer/fis_wasm.cpp ${viewer_engine_sources}
            -o ${RIDELAB_VIEWER_ENGINE} -sSINGLE_FILE=1 -sMODULARIZE=1
            -sEXPORT_NAME=RidelabEngine -sENVIRONMENT=web,node -sALLOW_MEMORY_GROWTH=1
            -sEXPORTED_FUNCTIONS=_rl_load,_rl_error,_rl_describe,_rl_eval,_rl_surface,_malloc,_free
            -sEXPORTED_RUNTIME_METHODS=UTF8ToString,stringToUTF8,lengthBytesUTF8
    DEPENDS ${PROJECT_SOURCE_DIR}/src/ridelab/viewer/fis_wasm.cpp ${viewer_engine_sources}
            ${viewer_engine_headers} ${PROJECT_SOURCE_DIR}/src/ridelab/text.hpp
            ${PROJECT_SOURCE_DIR}/src/ridelab/field_error.hpp
    COMMENT "emscripten: the FIS viewer's engine (fuzzy/ to WebAssembly)"
    VERBATIM)
elseif(DEFINED ENV{CI})
  message(FATAL_ERROR "emscripten is needed for the FIS viewer (scripts/install-deps)")
else()
  message(STATUS "emscripten not found: `ridelab fis view` and the reports' viewers say so")
endif()
add_custom_command(
  OUTPUT ${PROJECT_BINARY_DIR}/generated/viewer_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DENGINE=${RIDELAB_VIEWER_ENGINE} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUT=${PROJECT_BINARY_DIR}/generated/viewer_assets.cpp
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_viewer.cmake
  DEPENDS ${RIDELAB_VIEWER_ENGINE} ${PROJECT_SOURCE_DIR}/cmake/embed_viewer.cmake
          ${PROJECT_SOURCE_DIR}/src/ridelab/viewer/view.js
          ${PROJECT_SOURCE_DIR}/src/ridelab/viewer/view.css
  COMMENT "the FIS viewer's assets"
  VERBATIM)

# codegen/: `ridelab fis codegen`, dependency-free C99 for a FIS. Its kernel (kernel_types.h and
# kernel.h) is written once: embedded as text into what codegen writes, and compiled here for each
# scalar type (with and without a lookup table) so that codegen can measure its own output.
file(READ ${PROJECT_SOURCE_DIR}/src/ridelab/codegen/kernel_types.h RIDELAB_KERNEL_TYPES)
file(READ ${PROJECT_SOURCE_DIR}/src/ridelab/codegen/kernel.h RIDELAB_KERNEL_CODE)
foreach(text RIDELAB_KERNEL_TYPES RIDELAB_KERNEL_CODE)
  string(FIND "${${text}}" ")ridelab_kernel\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "the codegen kernel holds the raw-string delimiter )ridelab_kernel\"")
  endif()
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/src/ridelab/codegen/kernel_types.h
             ${PROJECT_SOURCE_DIR}/src/ridelab/codegen/kernel.h)
configure_file(src/ridelab/codegen/kernel_text.hpp.in
               ${PROJECT_BINARY_DIR}/generated/ridelab/codegen/kernel_text.hpp @ONLY)
set(RIDELAB_KERNEL_TUS)
foreach(kind double float q15 q31)
  string(TOUPPER ${kind} RIDELAB_KIND_UPPER)
  set(RIDELAB_KIND RL_${RIDELAB_KIND_UPPER})
  set(RIDELAB_KIND_NAME ${kind})
  if(kind STREQUAL "double" OR kind STREQUAL "float")
    set(RIDELAB_EXACT 1)
  else()
    set(RIDELAB_EXACT 0)
  endif()
  foreach(RIDELAB_TABLE 0 1)
    if(RIDELAB_TABLE)
      set(RIDELAB_TABLE_SUFFIX _table)
    else()
      set(RIDELAB_TABLE_SUFFIX "")
    endif()
    set(tu ${PROJECT_BINARY_DIR}/generated/codegen_kernel_${kind}${RIDELAB_TABLE_SUFFIX}.c)
    configure_file(src/ridelab/codegen/kernel_tu.c.in ${tu} @ONLY)
    list(APPEND RIDELAB_KERNEL_TUS ${tu})
  endforeach()
endforeach()
# interrupt.hpp's flag (cross-cutting: set by the CLI's handler, polled by long loops from the
# code generator up), a library of its own below everything that polls it.
add_library(ridelab_interrupt src/ridelab/interrupt.cpp)
target_include_directories(ridelab_interrupt PUBLIC src)
target_link_libraries(ridelab_interrupt PRIVATE ridelab_warnings)

add_library(ridelab_codegen src/ridelab/codegen/codegen.cpp ${RIDELAB_KERNEL_TUS})
add_library(ridelab::codegen ALIAS ridelab_codegen)
target_include_directories(ridelab_codegen PUBLIC src ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(ridelab_codegen PUBLIC ridelab::fuzzy ridelab_interrupt
                      PRIVATE ridelab_warnings m)

# Everything above the fuzzy layer: plants, roads, controllers, the simulator, metrics,
# scenario files and reports. Data flows one way: scenario -> sim -> signals -> metrics -> report.
add_library(ridelab_core
  src/ridelab/model/quarter_car.cpp
  src/ridelab/model/mechanical.cpp
  src/ridelab/model/quarter_car_cargo.cpp
  src/ridelab/model/half_car.cpp
  src/ridelab/model/mechanical_plant.cpp
  src/ridelab/model/vehicle.cpp
  src/ridelab/model/frequency_response.cpp
  src/ridelab/model/iso2631_wk.cpp
  src/ridelab/road/profile.cpp
  src/ridelab/road/iso8608.cpp
  src/ridelab/road/content.cpp
  src/ridelab/control/controller.cpp
  src/ridelab/control/hybrid.cpp
  src/ridelab/control/actuator.cpp
  src/ridelab/control/mr_damper.cpp
  src/ridelab/control/piezo.cpp
  src/ridelab/control/skyhook.cpp
  src/ridelab/control/add.cpp
  src/ridelab/control/h2.cpp
  src/ridelab/control/lqr.cpp
  src/ridelab/control/fuzzy_c.cpp
  src/ridelab/analysis/frontier.cpp
  src/ridelab/sim/simulate.cpp
  src/ridelab/sim/linear_rk4.cpp
  src/ridelab/sim/exact_zoh.cpp
  src/ridelab/sim/trace.cpp
  src/ridelab/sim/sine_dwell.cpp
  src/ridelab/sim/resolution.cpp
  src/ridelab/sweep/sweep.cpp
  src/ridelab/sweep/sample.cpp
  src/ridelab/tune/optimise.cpp
  src/ridelab/tune/tune.cpp
  src/ridelab/metrics/peaks.cpp
  src/ridelab/metrics/iso2631.cpp
  src/ridelab/metrics/spectrum.cpp
  src/ridelab/metrics/chatter.cpp
  src/ridelab/metrics/cargo_protection.cpp
  src/ridelab/metrics/ride.cpp
  src/ridelab/metrics/srs.cpp
  src/ridelab/metrics/nongaussian.cpp
  src/ridelab/metrics/fatigue.cpp
  src/ridelab/metrics/psd_profile.cpp
  src/ridelab/scenario/scenario.cpp
  src/ridelab/scenario/run.cpp
  src/ridelab/scenario/controller_kinds.cpp
  src/ridelab/scenario/road_kinds.cpp
  src/ridelab/scenario/vehicle_kinds.cpp
  src/ridelab/scenario/actuator_kinds.cpp
  src/ridelab/scenario/physical_fis.cpp
  src/ridelab/fit/fit.cpp
  src/ridelab/metrics/table2_reading.cpp
  src/ridelab/scenario/keys.cpp
  src/ridelab/report/study.cpp
  src/ridelab/report/cargo.cpp
  src/ridelab/scenario/csv_columns.cpp
  src/ridelab/scenario/profile_file.cpp
  src/ridelab/scenario/toml_file.cpp
  src/ridelab/report/paper.cpp
  src/ridelab/report/files.cpp
  src/ridelab/report/figures.cpp
  src/ridelab/report/envelope.cpp
  src/ridelab/report/terminal.cpp
  src/ridelab/report/html.cpp
  src/ridelab/report/output_folder.cpp
  src/ridelab/report/transmissibility.cpp
  src/ridelab/report/frontier.cpp
  src/ridelab/report/cargo_protection.cpp
  src/ridelab/linalg/riccati.cpp
  src/ridelab/process.cpp
  src/ridelab/viewer/page.cpp
  ${PROJECT_BINARY_DIR}/generated/viewer_assets.cpp)
# The shipped test profiles (data/profiles/*.toml) built into the library as text, parsed on first
# use (scenario/profile_file.cpp): a profile added there is picked up at the next configure.
file(GLOB RIDELAB_PROFILE_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/data/profiles/*.toml)
list(SORT RIDELAB_PROFILE_FILES)
string(CONCAT profiles_cpp "// Generated by CMakeLists.txt from data/profiles/*.toml: do not edit.\n"
       "#include <string>\n#include <utility>\n#include <vector>\n"
       "namespace ridelab::scenario::detail {\n"
       "const std::vector<std::pair<std::string, std::string>>& embedded_profiles() {\n"
       "  static const std::vector<std::pair<std::string, std::string>> files = {\n")
foreach(file ${RIDELAB_PROFILE_FILES})
  get_filename_component(stem ${file} NAME_WE)
  file(READ ${file} text)
  string(FIND "${text}" ")ridelab_profile\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${file} holds the raw-string delimiter )ridelab_profile\"")
  endif()
  string(APPEND profiles_cpp "      {\"${stem}\", R\"ridelab_profile(${text})ridelab_profile\"},\n")
endforeach()
string(APPEND profiles_cpp "  };\n  return files;\n}\n}  // namespace ridelab::scenario::detail\n")
file(WRITE ${PROJECT_BINARY_DIR}/generated/builtin_profiles.cpp.new "${profiles_cpp}")
file(COPY_FILE ${PROJECT_BINARY_DIR}/generated/builtin_profiles.cpp.new
     ${PROJECT_BINARY_DIR}/generated/builtin_profiles.cpp ONLY_IF_DIFFERENT)
target_sources(ridelab_core PRIVATE ${PROJECT_BINARY_DIR}/generated/builtin_profiles.cpp)

add_library(ridelab::core ALIAS ridelab_core)
target_link_libraries(ridelab_core PUBLIC ridelab::fuzzy ridelab::codegen Eigen3::Eigen tomlplusplus::tomlplusplus
                      nlohmann_json::nlohmann_json Threads::Threads
                      PRIVATE Pagmo::pagmo ${SLICOT_LIBRARY} LAPACK::LAPACK ridelab_warnings)
ridelab_precompile(ridelab_core)

# Past one machine (cluster/): MPI (Debian's libopenmpi-dev) when present; without it the same
# binary runs the single-process path and says so in `ridelab --version`.
find_package(MPI COMPONENTS C QUIET)
add_library(ridelab_cluster src/ridelab/cluster/world.cpp src/ridelab/cluster/sweep_ranks.cpp
                            src/ridelab/cluster/tune_ranks.cpp)
target_link_libraries(ridelab_cluster PUBLIC ridelab::core PRIVATE ridelab_warnings)
if(MPI_C_FOUND)
  target_link_libraries(ridelab_cluster PRIVATE MPI::MPI_C)
  # cluster/ calls MPI's C API from C++: without these, Open MPI's mpi.h also declares its
  # deprecated C++ bindings, whose inline code GCC emits and then cannot link without
  # libmpi_cxx (clang happened not to emit it, so only the GCC release build failed; issue 30).
  target_compile_definitions(ridelab_cluster PRIVATE RIDELAB_HAVE_MPI=1 OMPI_SKIP_MPICXX=1
                             MPICH_SKIP_MPICXX=1)
  find_program(RIDELAB_MPIRUN NAMES mpirun mpiexec)
elseif(DEFINED ENV{CI})
  message(FATAL_ERROR "MPI is needed for the cluster runs and their tests (libopenmpi-dev, "
                      "openmpi-bin: scripts/install-deps)")
else()
  message(STATUS "MPI not found: ridelab runs on one machine only (libopenmpi-dev for mpirun)")
endif()

add_executable(ridelab
  src/ridelab/cli/main.cpp
  src/ridelab/cli/fis_commands.cpp
  src/ridelab/cli/fis_view_command.cpp
  src/ridelab/cli/fit_command.cpp
  src/ridelab/cli/fitted.cpp
  src/ridelab/cli/sim_commands.cpp
  src/ridelab/cli/sweep_commands.cpp
  src/ridelab/cli/road_commands.cpp
  src/ridelab/cli/analyze_command.cpp
  src/ridelab/cli/tune_commands.cpp
  src/ridelab/cli/analysis_commands.cpp
  src/ridelab/cli/frontier_commands.cpp
  src/ridelab/cli/scenario_commands.cpp
  src/ridelab/cli/options.cpp)
target_link_libraries(ridelab PRIVATE ridelab::core ridelab_cluster CLI11::CLI11 ridelab_warnings)
ridelab_precompile(ridelab <CLI/CLI.hpp>)
target_compile_definitions(ridelab PRIVATE RIDELAB_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
# The executable lands at build/ridelab whatever the generator's layout.
set_target_properties(ridelab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# docs/scenario.md is `ridelab scenario keys --format markdown`: this target rewrites it (the
# test Docs.ScenarioKeysCurrent fails when the committed file differs).
add_custom_target(scenario-docs
  COMMAND ${CMAKE_COMMAND} -DRIDELAB=$<TARGET_FILE:ridelab> -DDOC=${PROJECT_SOURCE_DIR}/docs/scenario.md
          -DMODE=write -P ${PROJECT_SOURCE_DIR}/scripts/scenario-docs.cmake
  DEPENDS ridelab VERBATIM)

# The Python module (python/): `import ridelab` with PYTHONPATH=build/python. Its extension
# links the libraries, so they are compiled position-independent when it is built.
option(RIDELAB_BUILD_PYTHON "Build the Python module (build/python/ridelab)" ${PROJECT_IS_TOP_LEVEL})
if(RIDELAB_BUILD_PYTHON AND NOT RIDELAB_FUZZ AND NOT RIDELAB_TSAN)
  # Debian's interpreter, the one whose numpy the tests use (not one of a PATH's own, pyenv's...)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.10 CONFIG QUIET)
  if(pybind11_FOUND)
    set_target_properties(ridelab_fuzzy ridelab_interrupt ridelab_codegen ridelab_core PROPERTIES
                          POSITION_INDEPENDENT_CODE ON)
    add_subdirectory(python)
  elseif(DEFINED ENV{CI})
    message(FATAL_ERROR "pybind11 is needed for the Python module (scripts/install-deps)")
  else()
    message(WARNING "pybind11 not found: the Python module is not built (scripts/install-deps)")
  endif()
endif()

if(RIDELAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(RIDELAB_BUILD_BENCH AND NOT RIDELAB_FUZZ)
  add_subdirectory(bench)
endif()

if(RIDELAB_FUZZ)
  add_subdirectory(fuzz)
endif()
