# Verity's two commands. Each runs the set-up first (idempotent: quick when already done).
#   make report   the main job: render every bundled scene with both renderers, compare, gate
#   make test     the test suite
.PHONY: setup report test bench textures fuzz

setup:
	bash scripts/setup

# The dev profile (dependencies optimised, see Cargo.toml) shares its build with the tests.
report: setup
	cargo run -p compare -- report --gate compare/thresholds.toml --out report

# The test set-up also installs a browser (scripts/setup-test: chromium, chromium-driver) for the
# report's page tests; `make report` installs none.
test: setup
	bash scripts/setup-test
	cargo test --workspace

bench: setup
	cargo bench --workspace

textures:
	cargo run -p scene --bin make-textures

# Bounded fuzzing of the OBJ loader and the scene-file parser, one after the other on one
# libFuzzer process each: FUZZ_RUNS inputs per target, each allowed FUZZ_TIMEOUT seconds, so a
# slow input (a hang) is a failure like a crash, saved under fuzz/artifacts/. The defaults take
# about 7 min on 2 busy cores (most of it the scene parser); `make fuzz FUZZ_RUNS=100000` is a
# quick run. cargo-fuzz needs nightly features of rustc; RUSTC_BOOTSTRAP=1 lets the stable
# toolchain build them.
FUZZ_RUNS ?= 1000000
FUZZ_TIMEOUT ?= 5
fuzz:
	cargo install cargo-fuzz --locked
	cd fuzz && RUSTC_BOOTSTRAP=1 cargo fuzz run -O obj -- -runs=$(FUZZ_RUNS) -timeout=$(FUZZ_TIMEOUT)
	cd fuzz && RUSTC_BOOTSTRAP=1 cargo fuzz run -O scene_file -- -runs=$(FUZZ_RUNS) -timeout=$(FUZZ_TIMEOUT)
