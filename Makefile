# One command each: `make run` sets up and runs the main job, `make test` sets up and tests.
.PHONY: setup run test lint sweep bench docs docs-serve mutants

setup:
	bash scripts/setup.sh

run: setup
	.venv/bin/solara run app.py --no-check-version

test:
	bash scripts/setup.sh --browser
	.venv/bin/ruff check .
	.venv/bin/ruff format --check .
	.venv/bin/python -m pytest -q

sweep: setup
	.venv/bin/python batch/phase_sweep.py

bench: setup
	.venv/bin/python batch/bench.py

docs: setup
	.venv/bin/mkdocs build --strict

docs-serve: setup
	.venv/bin/mkdocs serve

# Mutation testing of metrics, phases, published, claims and algorithms (slow: not in CI).
mutants: setup
	bash scripts/mutants.sh
