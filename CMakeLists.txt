cmake_minimum_required(VERSION 3.25)
project(ridelab VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Design, simulate and compare active vehicle suspension controllers")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RIDELAB_WERROR "Treat warnings as errors" OFF)
option(RIDELAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RIDELAB_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(RIDELAB_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

# Warnings live on an INTERFACE target so that every ridelab target gets the same set.
add_library(ridelab_warnings INTERFACE)
target_compile_options(ridelab_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wconversion -Wno-sign-conversion)
if(RIDELAB_WERROR)
  target_compile_options(ridelab_warnings INTERFACE -Werror)
endif()
if(RIDELAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Boost 1.74 REQUIRED)
find_package(CLI11 REQUIRED)

configure_file(src/ridelab/version.hpp.in ${PROJECT_BINARY_DIR}/generated/ridelab/version.hpp @ONLY)

add_library(ridelab_fuzzy
  src/ridelab/fuzzy/term.cpp
  src/ridelab/fuzzy/operators.cpp
  src/ridelab/fuzzy/fis.cpp
  src/ridelab/fuzzy/fis_io.cpp
  src/ridelab/fuzzy/engine.cpp
  src/ridelab/fuzzy/exact.cpp
  src/ridelab/fuzzy/describe.cpp)
add_library(ridelab::fuzzy ALIAS ridelab_fuzzy)
target_include_directories(ridelab_fuzzy PUBLIC src ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(ridelab_fuzzy PUBLIC Boost::headers PRIVATE ridelab_warnings)

add_executable(ridelab
  src/ridelab/cli/main.cpp
  src/ridelab/cli/fis_commands.cpp)
target_link_libraries(ridelab PRIVATE ridelab::fuzzy CLI11::CLI11 ridelab_warnings)
# The executable lands at build/ridelab whatever the generator's layout.
set_target_properties(ridelab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

if(RIDELAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(RIDELAB_FUZZ)
  add_subdirectory(fuzz)
endif()
