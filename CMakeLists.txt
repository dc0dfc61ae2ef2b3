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

# Layers: one library per folder of src/ridelab/ (the top-level files are the `base` layer),
# each linking only layers below it (docs/architecture.md). A layer's headers are reachable only
# through its include folder in the build tree, ${PROJECT_BINARY_DIR}/layers/<layer>, which holds
# ridelab/<layer> as a symbolic link to src/ridelab/<layer>: a layer sees its own headers and
# those of the layers it links (transitively), and an include of any other layer's header fails
# to compile. `src` itself is no include folder of any library.
#
# ridelab_layer(NAME <layer> [DEPENDS <layer>...] [LIBS <target>...] [PRIVATE_LIBS <target>...]
#               [SOURCES <file>...] [EXCLUDE <file name>...] [PCH <header>...] [NO_PCH]
#               [EXECUTABLE <target>])
# makes the library ridelab_<layer> (alias ridelab::<layer>) of src/ridelab/<layer>/*.cpp (globbed:
# a file added there is picked up at the next build), plus SOURCES (generated ones), minus the
# EXCLUDE'd names; it links the DEPENDS layers (each must be defined before, i.e. below it) and
# LIBS publicly, ridelab_warnings and PRIVATE_LIBS privately, and precompiles RIDELAB_PCH_COMMON
# and PCH unless NO_PCH. Every layer but base links base. A folder without a .cpp file (yet)
# makes an INTERFACE library. EXECUTABLE makes that executable instead (the cli layer).
set(RIDELAB_LAYERS_DIR ${PROJECT_BINARY_DIR}/layers)
function(ridelab_layer)
  cmake_parse_arguments(PARSE_ARGV 0 L "NO_PCH" "NAME;EXECUTABLE"
                        "DEPENDS;LIBS;PRIVATE_LIBS;SOURCES;EXCLUDE;PCH")
  if(L_UNPARSED_ARGUMENTS OR NOT L_NAME)
    message(FATAL_ERROR "ridelab_layer: bad arguments ${L_UNPARSED_ARGUMENTS}")
  endif()
  set(include ${RIDELAB_LAYERS_DIR}/${L_NAME})
  file(MAKE_DIRECTORY ${include}/ridelab)
  if(L_NAME STREQUAL "base")
    # the top-level files of src/ridelab/ (the other entries there are the layers' folders)
    set(folder ${PROJECT_SOURCE_DIR}/src/ridelab)
    file(GLOB headers CONFIGURE_DEPENDS ${folder}/*.hpp)
    foreach(header ${headers})
      get_filename_component(name ${header} NAME)
      file(CREATE_LINK ${header} ${include}/ridelab/${name} SYMBOLIC)
    endforeach()
  else()
    set(folder ${PROJECT_SOURCE_DIR}/src/ridelab/${L_NAME})
    file(CREATE_LINK ${folder} ${include}/ridelab/${L_NAME} SYMBOLIC)
    list(PREPEND L_DEPENDS base)
  endif()
  set(layers)
  foreach(dep ${L_DEPENDS})
    if(NOT TARGET ridelab_${dep})
      message(FATAL_ERROR "layer ${L_NAME} links ${dep}, which is no layer below it (the layers "
                          "are defined bottom to top)")
    endif()
    list(APPEND layers ridelab_${dep})
  endforeach()
  file(GLOB sources CONFIGURE_DEPENDS ${folder}/*.cpp)
  foreach(name ${L_EXCLUDE})
    list(REMOVE_ITEM sources ${folder}/${name})
  endforeach()
  list(APPEND sources ${L_SOURCES})
  if(L_EXECUTABLE)
    set(target ${L_EXECUTABLE})
    add_executable(${target} ${sources})
    set(scope PRIVATE)
  else()
    set(target ridelab_${L_NAME})
    if(sources)
      add_library(${target} ${sources})
      set(scope PUBLIC)
    else()
      add_library(${target} INTERFACE)
      set(scope INTERFACE)
    endif()
    add_library(ridelab::${L_NAME} ALIAS ${target})
    set_property(GLOBAL APPEND PROPERTY RIDELAB_LAYER_TARGETS ${target})
  endif()
  target_include_directories(${target} ${scope} ${include})
  target_link_libraries(${target} ${scope} ${layers} ${L_LIBS})
  if(sources)
    target_link_libraries(${target} PRIVATE ${L_PRIVATE_LIBS} ridelab_warnings)
    if(NOT L_NO_PCH)
      target_link_libraries(${target} PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json)
      ridelab_precompile(${target} ${L_PCH})
    endif()
  endif()
endfunction()

# base: field_error.hpp, text.hpp, limits.hpp, interrupt (SIGINT/SIGTERM's flag, polled by long
# loops from the code generator up), process (child processes), and the generated version.hpp.
configure_file(src/ridelab/version.hpp.in ${RIDELAB_LAYERS_DIR}/base/ridelab/version.hpp @ONLY)
ridelab_layer(NAME base LIBS Threads::Threads NO_PCH)
ridelab_layer(NAME fuzzy LIBS Boost::headers NO_PCH)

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
  file(GLOB viewer_engine_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/ridelab/fuzzy/*.hpp
       ${PROJECT_SOURCE_DIR}/src/ridelab/fuzzy/detail/*.hpp)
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
            -fexceptions -Wall -Werror -I${RIDELAB_LAYERS_DIR}/base -I${RIDELAB_LAYERS_DIR}/fuzzy
            -I${RIDELAB_LAYERS_DIR}/viewer -isystem ${viewer_boost}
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
               ${PROJECT_BINARY_DIR}/generated/codegen/ridelab/codegen/kernel_text.hpp @ONLY)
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
ridelab_layer(NAME codegen DEPENDS fuzzy SOURCES ${RIDELAB_KERNEL_TUS} PRIVATE_LIBS m NO_PCH)
# kernel_text.hpp, the kernel as text, is codegen.cpp's own
target_include_directories(ridelab_codegen PRIVATE ${PROJECT_BINARY_DIR}/generated/codegen)
# page.cpp and the embedded assets; fis_wasm.cpp is compiled by emscripten only (above)
ridelab_layer(NAME viewer DEPENDS fuzzy EXCLUDE fis_wasm.cpp
              SOURCES ${PROJECT_BINARY_DIR}/generated/viewer_assets.cpp NO_PCH)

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

# Data flows one way: scenario -> sim -> signals -> metrics -> report.
ridelab_layer(NAME model LIBS Eigen3::Eigen)
ridelab_layer(NAME road DEPENDS model)
ridelab_layer(NAME linalg LIBS Eigen3::Eigen PRIVATE_LIBS ${SLICOT_LIBRARY} LAPACK::LAPACK)
ridelab_layer(NAME control DEPENDS fuzzy codegen model linalg)
ridelab_layer(NAME sim DEPENDS model road control LIBS Boost::headers)
ridelab_layer(NAME metrics DEPENDS model sim)
ridelab_layer(NAME scenario DEPENDS fuzzy codegen model road linalg control sim metrics
              LIBS tomlplusplus::tomlplusplus
              SOURCES ${PROJECT_BINARY_DIR}/generated/builtin_profiles.cpp)
ridelab_layer(NAME evaluation DEPENDS control sim metrics scenario)
ridelab_layer(NAME analysis DEPENDS model road linalg control sim metrics scenario evaluation)
ridelab_layer(NAME report DEPENDS fuzzy viewer model road control sim metrics scenario evaluation
              analysis LIBS nlohmann_json::nlohmann_json)
ridelab_layer(NAME sweep DEPENDS fuzzy sim metrics scenario evaluation report
              LIBS tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json Boost::headers)
ridelab_layer(NAME tune DEPENDS fuzzy model sim metrics scenario evaluation analysis report
              LIBS tomlplusplus::tomlplusplus PRIVATE_LIBS Pagmo::pagmo)
ridelab_layer(NAME fit DEPENDS fuzzy sim metrics scenario evaluation report tune)

# Every layer but cluster and cli, for what uses the library as a whole (tests, benchmarks, fuzz
# targets, the Python module): they see every layer's headers.
add_library(ridelab_core INTERFACE)
add_library(ridelab::core ALIAS ridelab_core)
get_property(RIDELAB_LAYER_TARGETS GLOBAL PROPERTY RIDELAB_LAYER_TARGETS)
target_link_libraries(ridelab_core INTERFACE ${RIDELAB_LAYER_TARGETS})

# Past one machine (cluster/): MPI (Debian's libopenmpi-dev) when present; without it the same
# binary runs the single-process path and says so in `ridelab --version`.
find_package(MPI COMPONENTS C QUIET)
ridelab_layer(NAME cluster DEPENDS sweep tune NO_PCH)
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

# cli/: the ridelab executable
ridelab_layer(NAME cli EXECUTABLE ridelab
              DEPENDS fuzzy codegen viewer model road control sim metrics scenario evaluation
                      analysis report sweep tune fit cluster
              LIBS CLI11::CLI11 nlohmann_json::nlohmann_json PCH <CLI/CLI.hpp>)
target_compile_definitions(ridelab PRIVATE RIDELAB_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
# The executable lands at build/ridelab whatever the generator's layout.
set_target_properties(ridelab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# docs/scenario.md is `ridelab scenario keys --format markdown`: this target rewrites it (the
# test Docs.ScenarioKeysCurrent fails when the committed file differs).
add_custom_target(scenario-docs
  COMMAND ${CMAKE_COMMAND} -DRIDELAB=$<TARGET_FILE:ridelab> -DDOC=${PROJECT_SOURCE_DIR}/docs/scenario.md
          -DMODE=write -P ${PROJECT_SOURCE_DIR}/scripts/scenario-docs.cmake
  DEPENDS ridelab VERBATIM)

# docs/metrics.md's table of every metric, from the catalog (Docs.MetricsListCurrent fails when it
# differs).
add_custom_target(metrics-docs
  COMMAND ${CMAKE_COMMAND} -DRIDELAB=$<TARGET_FILE:ridelab> -DDOC=${PROJECT_SOURCE_DIR}/docs/metrics.md
          -DMODE=write -P ${PROJECT_SOURCE_DIR}/scripts/metrics-docs.cmake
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
    foreach(target ${RIDELAB_LAYER_TARGETS})
      get_target_property(type ${target} TYPE)
      if(NOT type STREQUAL "INTERFACE_LIBRARY")
        set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
      endif()
    endforeach()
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
