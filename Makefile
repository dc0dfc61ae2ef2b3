# ridelab: the two commands of the README, and a few helpers.
#   make test       install missing Debian packages, build (warnings as errors), run every test
#                   (also the sweep and tune library tests under ThreadSanitizer: make tsan)
#                   The ci and tsan presets compile with clang: on this code's test files (Eigen
#                   and GoogleTest templates) it compiles in about two thirds of GCC 12's time;
#                   `make build` stays on GCC. Every target precompiles its third-party headers
#                   (RIDELAB_PCH) and the ci preset compiles the test files at -O1: together
#                   they took the ci build from 7.0 to about 4.6 minutes on 2 cores.
#   make build      release build (GCC) of what a user runs, in build/: build/ridelab, the Python
#                   module build/python/ridelab, build/ridelab-bench; no unit tests
#   Every preset has its own folder (build, build-ci, build-tsan, build-fuzz, build-dev,
#   build-asan), so `make test` after `make reproduce`, or the other way round, never
#   reconfigures the other's build with its compiler or flags.
#   make python     the Python module alone (docs/python.md)
#   make reproduce  install, build, and reproduce the paper into out/paper
SHELL := /bin/bash
JOBS ?= $(shell nproc)
FUZZ_SECONDS ?= 60
FUZZ_SEED ?= 1

.PHONY: deps build python test unit-test tsan fuzz golden format clean reproduce

deps:
	@scripts/install-deps

build: deps
	cmake --preset release
	cmake --build --preset release -j $(JOBS)

# The Python module alone: build/python/ridelab (PYTHONPATH=build/python python3 -c "import
# ridelab"); `make build` builds it too. docs/python.md.
python: deps
	cmake --preset release
	cmake --build --preset release -j $(JOBS) --target ridelab_python

# The paper first, then the rest of `make build`: the command line alone is most of the build,
# and the report is there to read while the Python module and the benchmarks are built.
reproduce: deps
	cmake --preset release
	cmake --build --preset release -j $(JOBS) --target ridelab
	build/ridelab reproduce --out out/paper
	@echo "make reproduce: the report is out/paper/report.html ($$(date +%T)); now the rest of make build"
	cmake --build --preset release -j $(JOBS)

unit-test: deps
	cmake --preset ci
	cmake --build --preset ci -j $(JOBS)
	ctest --preset ci -j $(JOBS)

# ThreadSanitizer on the library tests with worker threads (sweep, tune; the CLI ones take
# minutes under TSan and add no thread the library tests do not run): only the library and those
# tests are built under TSan; the few of them that start the command line run the ci build's
# build-ci/ridelab, built first (tests/CMakeLists.txt); tests/tsan.supp covers the uninstrumented
# libpagmo/TBB.
# Three interrupt-and-resume tests are left to the unit run: two take minutes under TSan (130 s
# and 60 s here) and start no thread the other sweep and tune tests do not; the optimiser's runs
# optimise twice in one process, and TBB's worker threads, kept from the first run, receive the
# second run's problem through TBB's (uninstrumented) queue, which TSan reports as a race between
# the allocation on the main thread and the first read on the worker.
TSAN_SKIP := ^(Sweep\.AnInterruptKeepsTheFinishedCasesAndAResumeCompletesThem|Tune\.ResumedFromItsCheckpointFilesGivesTheUninterruptedResult|Optimise\.ResumedAfterAnInterruptEndsWhereAnUninterruptedRunEnds)$$
tsan: deps
	cmake --preset ci
	cmake --build --preset ci -j $(JOBS) --target ridelab
	cmake --preset tsan
	cmake --build --preset tsan -j $(JOBS) --target ridelab_tests
	ctest --preset tsan -j $(JOBS) -R '^(Sweep|Tune|Optimise)\.' -E '$(TSAN_SKIP)'

# libFuzzer on the five readers (.fis, scenario TOML, road profile CSV, analyze trace CSV with the
# packaging analyses of what it reads, shaker test profile TOML) under
# ASan/UBSan, FUZZ_SECONDS split evenly between them, each from FUZZ_SEED; saved crashers in
# fuzz/regressions are replayed by the unit tests as well.
FUZZ_TARGETS := fis_reader scenario_reader road_csv_reader trace_csv_reader profile_reader codegen
fuzz: deps
	cmake --preset fuzz
	cmake --build --preset fuzz -j $(JOBS) --target $(addprefix fuzz_,$(FUZZ_TARGETS))
	@each=$$(( $(FUZZ_SECONDS) / $(words $(FUZZ_TARGETS)) )); [ $$each -ge 1 ] || each=1; \
	failed=""; for t in $(FUZZ_TARGETS); do \
	  scripts/run-fuzz $$t $$each $(FUZZ_SEED) || failed="$$failed $$t"; done; \
	if [ -n "$$failed" ]; then echo "fuzz: FAILED:$$failed"; exit 1; fi

test: unit-test tsan fuzz

# Regenerates tests/golden with GNU Octave (not needed to run the tests).
golden:
	@scripts/install-deps --golden
	tests/golden/generate

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf build build-ci build-dev build-asan build-tsan build-fuzz
