# libFuzzer targets (clang). Built by the `fuzz` preset; `make fuzz` runs them for a bounded time.
add_executable(fuzz_fis_reader fis_reader_fuzz.cpp)
target_link_libraries(fuzz_fis_reader PRIVATE ridelab::fuzzy)
target_compile_options(fuzz_fis_reader PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_fis_reader PRIVATE -fsanitize=fuzzer,address,undefined)
# the library itself is instrumented too, so coverage guides the fuzzer into the parser
target_compile_options(ridelab_fuzzy PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
target_link_options(ridelab_fuzzy INTERFACE -fsanitize=address,undefined)
set_target_properties(fuzz_fis_reader PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
