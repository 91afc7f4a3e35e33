# Verity's two commands. Each runs the set-up first (idempotent: quick when already done).
#   make report   the main job: render every bundled scene with both renderers, compare, gate
#   make test     the test suite
.PHONY: setup report test bench textures fuzz

setup:
	bash scripts/setup

# The dev profile (dependencies optimised, see Cargo.toml) shares its build with the tests.
report: setup
	cargo run -p compare -- report --gate compare/thresholds.toml --out report

test: setup
	cargo test --workspace

bench: setup
	cargo bench --workspace

textures:
	cargo run -p scene --bin make-textures

# Bounded fuzzing of the scene-file parser and the OBJ loader (60 s each). cargo-fuzz needs
# nightly features of rustc; RUSTC_BOOTSTRAP=1 lets the stable toolchain build them.
fuzz:
	cargo install cargo-fuzz --locked
	cd fuzz && RUSTC_BOOTSTRAP=1 cargo fuzz run -O obj -- -max_total_time=60
	cd fuzz && RUSTC_BOOTSTRAP=1 cargo fuzz run -O scene_file -- -max_total_time=60
