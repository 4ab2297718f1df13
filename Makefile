# ACA front door. CMake is the build; these targets are what users and CI type.
#   make            release build -> build/aca
#   make test       every test: release build, then the ASan+UBSan build (build-debug)
#   make run        the paper's experiment in the simulated cell, both strategies, report + plots
#   make debug      ASan + UBSan build in build-debug
#   make bench      Google Benchmark suite -> build/bench.json
#   make cycletime  cycle-time report of the real loop on the simulated platform
#   make soak       10^6 depth-path cycles with people (0 heap, no NaN, stack, ring) and 10^7
#                   UKF steps (docs/reliability.md); not part of make test
#   make fault-campaign  every fault kind x every phase -> $(BUILD)/fault_campaign.md
#   make suite      the safety suites: SUITE_RUNS (1000) runs per strategy through SUITE_CAMERA
#                   (depth), on every core; fails on a robot-caused cycle; not part of make test
#   make fuzz       libFuzzer targets (clang, ASan+UBSan) in build-fuzz, FUZZ_SECONDS (60) each
#   make format     clang-format every source file
#   make config-doc regenerate docs/config.md from the config readers
#   make cross-aarch64  aca for an arm64 box (g++-aarch64-linux-gnu), smoke-run under qemu-aarch64
#   make package    the Debian package build/aca_<version>_<arch>.deb (README: Deploying on the box)
JOBS ?= $(shell nproc)
BUILD ?= build
DEBUG_BUILD ?= build-debug
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_TARGETS ?=
CMAKE_FLAGS ?=

.PHONY: all deps configure test test-release test-debug run debug bench cycletime fuzz format config-doc clean package cross-aarch64 soak fault-campaign suite

all: $(BUILD)/aca

deps:
	@tools/install_deps.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

$(DEBUG_BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(DEBUG_BUILD) -DCMAKE_BUILD_TYPE=Debug -DACA_SANITIZE=ON $(CMAKE_FLAGS)

$(BUILD)/aca: deps $(BUILD)/CMakeCache.txt FORCE
	cmake --build $(BUILD) -j $(JOBS)

FORCE:

test: test-release test-debug

test-release: $(BUILD)/aca
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The sanitizer build runs the suites not labelled slow (the long simulations, the UKF's 10^6
# steps, the fakenect replays at recorded pace: release-only, to keep CI well under 30 minutes).
DEBUG_TESTS = aca test_config test_control test_memory test_drives test_sim_drives \
  test_socketcan test_canlog test_robot test_safety test_calibration test_core test_fuzz_replay \
  test_bad_input test_operator test_report test_commission
test-debug: deps $(DEBUG_BUILD)/CMakeCache.txt
	cmake --build $(DEBUG_BUILD) -j $(JOBS) --target $(DEBUG_TESTS)
	cd $(DEBUG_BUILD) && ctest --output-on-failure -j $(JOBS) -LE slow

debug: deps $(DEBUG_BUILD)/CMakeCache.txt
	cmake --build $(DEBUG_BUILD) -j $(JOBS)

# Fuzzing (docs/fuzzing.md): clang with libFuzzer, ASan and UBSan in its own build; every target
# runs FUZZ_SECONDS (FUZZ_TARGETS: a subset); crash inputs land in $(FUZZ_BUILD)/fuzz/crashes/.
$(FUZZ_BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ \
	  -DCMAKE_CXX_FLAGS=-gline-tables-only -DACA_FUZZ=ON $(CMAKE_FLAGS)

fuzz: deps $(FUZZ_BUILD)/CMakeCache.txt
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target fuzzers
	tools/fuzz.sh $(FUZZ_BUILD) $(FUZZ_SECONDS) $(FUZZ_TARGETS)

# The main job runs the full depth path (Kinect renderer -> perception -> UKF); Table 2 is printed
# for it and for the simulated skeleton sensor (the paper's input: a Kinect SDK skeleton).
run: $(BUILD)/aca
	$(BUILD)/aca sim --scenario scenarios/paper.toml --camera depth --report $(BUILD)/paper-report.json \
	  --telemetry $(BUILD)/paper-telemetry.csv --canlog $(BUILD)/paper-can.log --plots $(BUILD)/plots
	@echo "Depth path (renderer -> perception -> UKF):"
	$(BUILD)/aca sim --scenario scenarios/paper.toml --camera depth --compare
	@echo "Simulated skeleton sensor (the paper's input):"
	$(BUILD)/aca sim --scenario scenarios/paper.toml --camera skeleton --compare
	@echo "Harder variant: he stands 3 s by the path before leaving (skeleton sensor):"
	$(BUILD)/aca sim --scenario scenarios/paper_stand.toml --camera skeleton --compare
	@echo "report $(BUILD)/paper-report.json, telemetry $(BUILD)/paper-telemetry.csv, CAN log $(BUILD)/paper-can.log, plots $(BUILD)/plots/"

bench: $(BUILD)/aca
	$(BUILD)/aca_bench --benchmark_out=$(BUILD)/bench.json --benchmark_out_format=json

cycletime: $(BUILD)/aca
	$(BUILD)/aca cycletime --json $(BUILD)/cycletime.json --plot $(BUILD)/cycletime.png

# The soak (docs/reliability.md), niced: the machine's other work goes first. SOAK_CYCLES and
# UKF_STEPS make shorter runs.
SOAK_CYCLES ?= 1000000
UKF_STEPS ?= 10000000
soak: $(BUILD)/aca
	nice -n 10 $(BUILD)/aca sim --scenario scenarios/soak.toml --no-empty-cell --cycles $(SOAK_CYCLES) \
	  --report $(BUILD)/soak-depth.json
	python3 tools/soak_check.py $(BUILD)/soak-depth.json $(SOAK_CYCLES)
	ACA_UKF_STEPS=$(UKF_STEPS) nice -n 10 $(BUILD)/tests/firmware/tracking/test_tracking \
	  --gtest_filter='RandomSteps.*'

fault-campaign: $(BUILD)/aca
	nice -n 10 $(BUILD)/aca fault-campaign --scenario scenarios/fault_campaign.toml \
	  --markdown $(BUILD)/fault_campaign.md

# The safety suites (docs/suites.md), niced: both strategies, reports in
# $(BUILD)/suite-<camera>-<strategy>.json; fails when any run has a robot-caused cycle.
SUITE_RUNS ?= 1000
SUITE_CAMERA ?= depth
SUITE_SEED ?= 1
suite: $(BUILD)/aca
	for s in expert flacco; do \
	  nice -n 10 $(BUILD)/aca sim --suite $(SUITE_RUNS) --seed $(SUITE_SEED) --camera $(SUITE_CAMERA) \
	    --strategy $$s --report $(BUILD)/suite-$(SUITE_CAMERA)-$$s.json || exit 1; \
	  python3 -c 'import json, sys; r = json.load(open(sys.argv[1])); \
	    sys.exit(1 if r["robot_caused_violations"] or r["heap_allocations_in_loop"] else 0)' \
	    $(BUILD)/suite-$(SUITE_CAMERA)-$$s.json || { echo "suite: robot-caused cycles or heap in $$s"; exit 1; }; \
	done

config-doc: $(BUILD)/aca
	$(BUILD)/aca check-config --doc > docs/config.md

CROSS_BUILD ?= build-aarch64
cross-aarch64:
	DEPS_EXTRA="g++-aarch64-linux-gnu qemu-user" tools/install_deps.sh
	cmake -S . -B $(CROSS_BUILD) -DCMAKE_TOOLCHAIN_FILE=cmake/aarch64-linux-gnu.cmake \
	  -DCMAKE_BUILD_TYPE=Release -DACA_WITH_FREENECT=OFF -DACA_BUILD_TESTS=OFF $(CMAKE_FLAGS)
	cmake --build $(CROSS_BUILD) -j $(JOBS) --target aca
	qemu-aarch64 -L /usr/aarch64-linux-gnu $(CROSS_BUILD)/aca sim --scenario scenarios/paper.toml \
	  --camera depth

package: $(BUILD)/aca
	cd $(BUILD) && cpack -G DEB

format:
	find core firmware hal platform tests tools -name '*.cpp' -o -name '*.hpp' | xargs clang-format -i

clean:
	rm -rf $(BUILD) $(DEBUG_BUILD) $(FUZZ_BUILD)
