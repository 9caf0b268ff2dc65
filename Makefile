# One command each: `make run` sets up and runs the main job, `make test` sets up and tests.
.PHONY: setup run test test-latest lock lint sweep bench docs docs-serve mutants

setup:
	bash scripts/setup.sh

run: setup
	.venv/bin/solara run app.py --no-check-version

test:
	bash scripts/setup.sh --browser
	.venv/bin/ruff check .
	.venv/bin/ruff format --check .
	.venv/bin/python -m pytest -q

# The newest versions pyproject.toml allows, in their own environment: a user who installs
# with pip meets these, not those of scripts/constraints.txt.
test-latest:
	rm -rf .venv-latest
	VENV=.venv-latest bash scripts/setup.sh --browser --latest
	.venv-latest/bin/python -m pytest -q

# Refresh scripts/constraints.txt to the newest versions, once the suite passes on them.
lock: test-latest
	{ sed -n '1,2p' scripts/constraints.txt; \
	  .venv-latest/bin/pip freeze --exclude-editable | grep -v '^swarm.abm'; } > scripts/constraints.new
	mv scripts/constraints.new scripts/constraints.txt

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
