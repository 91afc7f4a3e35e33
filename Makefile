# Verity's two commands. Each runs the set-up first (idempotent: quick when already done).
#   make report   the main job: render every bundled scene with both renderers, compare, gate
#   make test     the test suite
.PHONY: setup report test bench textures

setup:
	bash scripts/setup

report: setup
	cargo run --release -p compare -- report --gate compare/thresholds.toml --out report

test: setup
	cargo test --workspace

bench: setup
	cargo bench --workspace

textures:
	cargo run -p scene --bin make-textures
