# Thin wrappers over the CMake presets. `make demo` and `make test` set up everything they need.
.PHONY: deps demo test test-host-release test-host-debug test-m4 test-mcu $(addprefix test-,$(MCU_PRESETS)) test-determinism test-fuzz test-max-config clean

JOBS ?= 2

deps:
	@bash scripts/install-deps.sh

demo: deps
	cmake --preset host-release >/dev/null
	cmake --build --preset host-release -j $(JOBS)
	bash scripts/demo.sh build/host-release

test-host-release: deps
	cmake --preset host-release
	cmake --build --preset host-release -j $(JOBS)
	ctest --preset host-release

test-host-debug: deps
	cmake --preset host-debug
	cmake --build --preset host-debug -j $(JOBS)
	ctest --preset host-debug

# The MCU targets: doctest suite, heap proofs, stack bound and planner replay under QEMU; the
# stm32f405 board: its images and the firmware-in-the-loop team (eta.fil.*, with the host's eta_team).
MCU_PRESETS = cortex-m4f cortex-m7 cortex-m7-double rv32imac stm32f405
$(addprefix test-,$(MCU_PRESETS)): test-%: deps
	cmake --preset $*
	cmake --build --preset $* -j $(JOBS)
	ctest --preset $*
test-m4: test-cortex-m4f
test-stm32f405: host-team
.PHONY: host-team team-m4
host-team: deps
	cmake --preset host-release >/dev/null
	cmake --build --preset host-release -j $(JOBS) --target eta_team

# The paper's team of 8 Cortex-M4 firmware images (QEMU netduinoplus2, lock step) against eta_sim.
team-m4: host-team
	cmake --preset stm32f405 >/dev/null
	cmake --build --preset stm32f405 -j $(JOBS)
	build/host-release/bin/eta_team --port m4 --m4-build build/stm32f405 --logs build/stm32f405/team_logs --check-sim
test-mcu: $(addprefix test-,$(MCU_PRESETS))

# Same inputs, same bits: the determinism digest on the host and on every MCU target (the
# double-scalar M7 build against the double-scalar host build).
test-determinism: test-host-release test-mcu
	cmake --preset host-debug >/dev/null
	cmake --build --preset host-debug -j $(JOBS) --target eta_digest
	bash scripts/compare_determinism.sh build/host-release m4=build/cortex-m4f m7=build/cortex-m7 rv32=build/rv32imac
	bash scripts/compare_determinism.sh build/host-debug m7=build/cortex-m7-double

# libFuzzer targets (clang), 60 s each from the seed corpus in tests/fuzz/corpus.
test-fuzz: deps
	cmake --preset fuzz
	cmake --build --preset fuzz -j $(JOBS)
	ctest --preset fuzz

# The largest configuration config.hpp accepts (255 robots, targets, obstacles, explored, MTU 255,
# the solver's 16-bit limits): the whole doctest suite compiles and passes with it.
test-max-config: deps
	cmake --preset host-max >/dev/null
	cmake --build --preset host-max -j $(JOBS)
	build/host-max/bin/eta_tests

test: test-host-release test-mcu test-determinism test-fuzz test-max-config test-host-debug  # ends on a ctest summary

clean:
	rm -rf build

.PHONY: bench bench-m4 record-m4 loss-sweep quality stress tuning-pairs results
# Every published figure (scripts/results.py): builds the host and the MCU targets, measures them
# (footprint, stack, replays per capacity rung, the paper run, the solver's instances, host
# timing, the quality and capacity benchmarks, the loss sweep, the stress worlds) into
# docs/results/*.json, then writes the tables of README.md and docs/*.md from them. About 40
# minutes. ctest checks the deterministic ones.
RESULT_MCUS = cortex-m4f cortex-m7 rv32imac
results: deps
	cmake --preset host-release >/dev/null
	cmake --build --preset host-release -j $(JOBS)
	for p in $(RESULT_MCUS); do cmake --preset $$p >/dev/null && cmake --build --preset $$p -j $(JOBS) || exit 1; done
	mkdir -p docs/results
	for p in $(RESULT_MCUS); do python3 scripts/results.py measure-mcu $$p build/$$p docs/results/$$p.json || exit 1; done
	python3 scripts/results.py measure-host build/host-release docs/results/host.json
	python3 scripts/results.py bench build/host-release docs/results/host-timing.json
	python3 sim_host/tools/quality.py build/host-release/bin/eta_sim build/host-release/quality
	cp build/host-release/quality/quality.json docs/results/quality.json
	cp build/host-release/quality/quality.svg docs/quality.svg
	python3 scripts/results.py capacity-quality build/host-release/bin/eta_sim docs/results/capacity-quality.json
	python3 sim_host/tools/loss_sweep.py build/host-release/bin/eta_sim build/host-release/loss_sweep --steps 5 --seeds 3
	cp build/host-release/loss_sweep/loss_sweep.json docs/results/loss-sweep.json
	cp build/host-release/loss_sweep/loss_sweep.svg docs/loss_sweep.svg
	python3 sim_host/tools/stress.py build/host-release/bin/eta_sim build/host-release/stress --seeds 3
	cp build/host-release/stress/stress.json docs/results/stress.json
	python3 scripts/results.py solver-stages build/host-release docs/results/solver-stages.json
	python3 sim_host/tools/tuning_pairs.py build/host-release/bin/eta_local_vs_cbc build/host-release/tuning_pairs
	cp build/host-release/tuning_pairs/tuning_pairs.json docs/results/tuning-pairs.json
	python3 scripts/results.py render

# World stress under the default trap handler: worlds past every capacity, 3 seeds each, and
# teams of 256 and 1,024 robots (table in build/host-release/stress/stress.md; a report).
stress: deps
	cmake --preset host-release >/dev/null
	cmake --build --preset host-release -j $(JOBS) --target eta_sim
	python3 sim_host/tools/stress.py build/host-release/bin/eta_sim build/host-release/stress --seeds 3

# Paired comparisons of the new-ground tuning against variants on the same local MILPs (table in
# build/host-release/tuning_pairs; a benchmark, never a test).
tuning-pairs: deps
	cmake --preset host-release >/dev/null
	cmake --build --preset host-release -j $(JOBS) --target eta_local_vs_cbc
	python3 sim_host/tools/tuning_pairs.py build/host-release/bin/eta_local_vs_cbc build/host-release/tuning_pairs

# The loss sweep of the ETA modes on the paper's scenario (table + SVG in build/host-release/loss_sweep).
loss-sweep: deps
	cmake --preset host-release >/dev/null
	cmake --build --preset host-release -j $(JOBS) --target eta_sim
	python3 sim_host/tools/loss_sweep.py build/host-release/bin/eta_sim build/host-release/loss_sweep --steps 5 --seeds 3

# The allocation-quality benchmark: every method on 20 generated scenarios x 20 periods and the
# rounds table (tables and plot in build/host-release/quality; a benchmark, never a test).
quality: deps
	cmake --preset host-release >/dev/null
	cmake --build --preset host-release -j $(JOBS) --target eta_sim
	python3 sim_host/tools/quality.py build/host-release/bin/eta_sim build/host-release/quality

# Re-records the paper scenario's planning calls that the M4 planner benchmarks replay, one per capacity rung (run it
# after changing the planner; eta.m4.planner_replay_matches_host then checks bit identity).
record-m4: deps
	cmake --preset host-release >/dev/null
	cmake --build --preset host-release -j $(JOBS) --target eta_sim
	build/host-release/bin/eta_sim --scenario paper --method intdirtgt --steps 5 --quiet \
	  --record benchmarks/mcu/paper_calls.inc
	for rung in medium small; do build/host-release/bin/eta_sim --scenario paper --method intdirtgt --steps 5 --quiet \
	  --capacity $$rung --record benchmarks/mcu/paper_calls_$$rung.inc || exit 1; done
	build/host-release/bin/eta_sim --scenario paper --method intdirtgt --steps 5 --quiet --preset new-ground \
	  --record benchmarks/mcu/paper_calls_new_ground.inc
bench: deps
	cmake --preset host-release >/dev/null
	cmake --build --preset host-release -j $(JOBS)
	build/host-release/bin/eta_bench_milp
	build/host-release/bin/eta_bench --json build/host-release/bench.json

bench-m4: deps
	cmake --preset cortex-m4f >/dev/null
	cmake --build --preset cortex-m4f -j $(JOBS)
	scripts/qemu-mcu-icount.sh m4 build/cortex-m4f/bin/eta_mcu_bench | tail -n 6
	scripts/qemu-mcu-icount.sh m4 build/cortex-m4f/bin/eta_mcu_bench_planner | tail -n 5
