#!/usr/bin/env bash
# Mutation testing with cosmic-ray: `make mutants` (the scored modules, SCORED below) or
# `bash scripts/mutants.sh phases published` (any module of swarm_abm: `claims`,
# `dashboard/player`, ...); `bash scripts/mutants.sh --again phases` runs the surviving mutants
# again, on the tests as they are now; `--sample N` runs a seeded random sample of N mutants
# of a new session, the others marked skipped (algorithms.py is sampled by default, SAMPLE).
# Not in CI: it runs the covering tests once per mutant, 5 to 60 s each on the project's 2 cores.
#
# Each module is mutated in a scratch copy of the repository (the work tree is never touched),
# one mutant at a time, and only the test files that cover it run (`-x`: the first failure
# kills the mutant). The session is kept in mutants/<module>.sqlite: running again resumes
# it; delete the file to start afresh after changing the module or its tests. The report of
# each module (every surviving mutant with its diff) goes to mutants/<module>.txt, and the
# share killed is printed. docs/development.md lists the survivors judged equivalent.
# VENV names the environment to use (default: the repository's .venv).
set -euo pipefail

# Every module and the test files that run its code: those that import it (for drops, landscape
# and claims, checked by coverage: no other file runs a line of it that these do not). The
# browser tests, marked slow, are left out by `-m 'not slow'`.
declare -A TESTS=(
    [__init__]="tests/test_params.py tests/test_structure.py"
    [__main__]="tests/test_cli.py"
    [agents]="tests/test_engines.py tests/test_model.py"
    [algorithms]="tests/test_algorithms.py tests/test_properties.py tests/test_golden.py -k 'not N1000'"
    [analysis]="tests/test_claims.py tests/test_report.py tests/test_landscape.py tests/test_drops.py tests/test_sweep.py"
    [claims]="tests/test_claims.py"
    [cli]="tests/test_cli.py"
    [decide]="tests/test_decide.py"
    [drops]="tests/test_drops.py"
    [figures]="tests/test_claims.py tests/test_landscape.py tests/test_drops.py tests/test_phases.py tests/test_sweep.py tests/test_failure.py tests/test_widening.py"
    [kernel]="tests/test_engines.py tests/test_model.py tests/test_odd.py"
    [landscape]="tests/test_landscape.py tests/test_drops.py"
    [metrics]="tests/test_metrics.py"
    [model]="tests/test_model.py tests/test_engines.py tests/test_identity.py tests/test_contributing.py"
    [neighbours]="tests/test_engines.py tests/test_model.py"
    [paper]="tests/test_claims.py tests/test_landscape.py tests/test_drops.py tests/test_published.py tests/test_sweep.py tests/test_failure.py tests/test_fidelity.py"
    [params]="tests/test_params.py"
    [phases]="tests/test_phases.py tests/test_claims.py"
    [published]="tests/test_published.py tests/test_claims.py"
    [report]="tests/test_report.py tests/test_claims.py tests/test_landscape.py tests/test_drops.py tests/test_phases.py"
    [runs]="tests/test_sweep.py tests/test_failure.py"
    [sweep]="tests/test_sweep.py tests/test_drops.py tests/test_landscape.py tests/test_failure.py tests/test_widening.py tests/test_identity.py"
    [table]="tests/test_claims.py tests/test_report.py"
    [warmup]="tests/test_warmup.py"
    [dashboard/__init__]="tests/test_dashboard.py"
    [dashboard/__main__]="tests/test_dashboard.py"
    [dashboard/app]="tests/test_dashboard.py tests/test_structure.py tests/test_warming.py"
    [dashboard/curves]="tests/test_dashboard.py"
    [dashboard/drawing]="tests/test_dashboard.py"
    [dashboard/export]="tests/test_dashboard.py"
    [dashboard/harness]="tests/test_harness.py"
    [dashboard/page]="tests/test_dashboard.py tests/test_warming.py"
    [dashboard/player]="tests/test_dashboard.py"
    [dashboard/settings]="tests/test_dashboard.py tests/test_warming.py"
    [dashboard/warming]="tests/test_warming.py"
)
# The modules with a score in docs/development.md: what `make mutants` runs.
SCORED=(metrics phases published drops landscape algorithms claims)
# The compiled modules run as plain Python (the same results bit for bit, docs/development.md):
# a mutant of them would otherwise recompile every function, a minute each. Their tests are
# those that stay quick without the compiler (small swarms, few steps).
declare -A ENV=([metrics]="NUMBA_DISABLE_JIT=1" [algorithms]="NUMBA_DISABLE_JIT=1")
# A module scored on a random sample of its mutants (a new session only), and the seed of
# every sample: the same mutants each time.
declare -A SAMPLE=([algorithms]=150)
SEED=2026

usage() { echo "mutants: $1 (usage: mutants.sh [--again] [--sample N] [MODULE ...])" >&2; exit 2; }

main() {
    cd "$(dirname "$0")/.."
    local ROOT=$PWD PY=${VENV:-$PWD/.venv}/bin again="" sample=""
    while [ $# -gt 0 ]; do
        case $1 in
            --again) again=1; shift ;;
            --sample)
                [[ ${2:-} =~ ^[1-9][0-9]*$ ]] || usage "--sample takes a number of mutants, got '${2:-}'"
                sample=$2; shift 2 ;;
            -*) usage "no option $1" ;;
            *) break ;;
        esac
    done
    local modules=("$@")
    [ $# -gt 0 ] || modules=("${SCORED[@]}")
    for m in "${modules[@]}"; do
        [ -n "${TESTS[$m]:-}" ] || usage "no module $m (one of $(printf "%s\n" "${!TESTS[@]}" | sort | xargs))"
    done
    mkdir -p mutants/dashboard
    for m in "${modules[@]}"; do
        one "$m" "${sample:-${SAMPLE[$m]:-}}"
    done
}

# Mutate module $1 (a sample of $2 mutants if given, for a new session).
one() {
    local m=$1 n=$2 work session=$ROOT/mutants/$m.sqlite map=$ROOT/mutants/$m.lines.json
    local pytest="-x -q -p no:cacheprovider -m 'not slow' ${TESTS[$m]}"
    work=$(mktemp -d /tmp/mutants-"${m//\//-}".XXXX)
    # A copy without the venv and git (tar keeps the timestamps the compile cache checks).
    tar -C "$ROOT" --exclude=./.venv --exclude=./.git --exclude=./mutants --exclude=./site \
        -cf - . | tar -C "$work" -xf -
    cp "$work/swarm_abm/$m.py" "$work/original.py"
    # The package's data as found, which scripts/mutant_tests.py puts back before each mutant.
    cp -a "$work/swarm_abm/data" "$work/original-data"
    cat >"$work/cosmic-ray.toml" <<EOF
[cosmic-ray]
module-path = "swarm_abm/$m.py"
timeout = 300.0
excluded-modules = []
test-command = "env ${ENV[$m]:-} PYTHONPATH=$work $PY/python $work/scripts/mutant_tests.py run $m $work/original.py $map -- $pytest"

[cosmic-ray.distributor]
name = "local"

# One replacement per operator (the boundary of a comparison, the inverse of an arithmetic
# operator), as mutmut does; cosmic-ray's others (a + b into a << b, a < b into a is b, ...)
# only add mutants that any test run kills by a TypeError. @njit and @check stay on.
[cosmic-ray.filters.operators-filter]
exclude-operators = [
    "core/ReplaceBinaryOperator_(?!(Add_Sub|Sub_Add|Mul_Div|Div_Mul|FloorDiv_Div|Mod_FloorDiv|Pow_Mul)\$)",
    "core/ReplaceComparisonOperator_(?!(Lt_LtE|LtE_Lt|Gt_GtE|GtE_Gt|Eq_NotEq|NotEq_Eq|Is_IsNot|IsNot_Is|In_NotIn|NotIn_In)\$)",
    "core/ReplaceUnaryOperator_(?!Delete_)",
    "core/RemoveDecorator",
]
EOF
    (
        cd "$work"
        if [ ! -f "$map" ] || [ -n "$again" ] ||
            [ -n "$(find "swarm_abm/$m.py" tests -name '*.py' -newer "$map")" ]; then
            # Which tests run each line (coverage, if installed): a mutant's run puts them first
            # (made again after a change and with --again, for the tests that kill survivors).
            eval "args=($pytest)"
            env ${ENV[$m]:-} PYTHONPATH="$work${PYTHONPATH:+:$PYTHONPATH}" nice -n 15 \
                "$PY/python" scripts/mutant_tests.py map "$m" "$map" -- "${args[@]}"
        fi
        if [ ! -f "$session" ]; then
            "$PY/cosmic-ray" init cosmic-ray.toml "$session"
            "$PY/cr-filter-operators" "$session" cosmic-ray.toml
            [ -z "$n" ] || "$PY/python" - "$session" "$n" "$SEED" <<'PY'
import random, sys

from cosmic_ray.work_db import WorkDB, use_db
from cosmic_ray.work_item import WorkerOutcome, WorkResult

# The pending mutants in a fixed order (their job ids are drawn afresh by each init), a
# sample of them drawn with the fixed seed, and the others skipped: the score counts the sample.
session, n, seed = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
with use_db(session, WorkDB.Mode.open) as db:
    def where(item):
        (spec,) = item.mutations
        return spec.operator_name, spec.occurrence, tuple(spec.start_pos)

    pending = sorted(db.pending_work_items, key=where)
    keep = {item.job_id for item in random.Random(seed).sample(pending, min(n, len(pending)))}
    skip = WorkResult(output="Not in the sample", worker_outcome=WorkerOutcome.SKIPPED)
    db.set_multiple_results([i.job_id for i in pending if i.job_id not in keep], skip)
print(f"mutants: a sample of {len(keep)} of {len(pending)} mutants, seed {seed}")
PY
        elif [ -n "$again" ]; then
            # The survivors become pending again: exec runs them on the tests as they are now.
            "$PY/python" -c 'import sqlite3, sys
with sqlite3.connect(sys.argv[1]) as db:
    db.execute("DELETE FROM work_results WHERE test_outcome = ?", ("SURVIVED",))' "$session"
        fi
        # The covering tests must pass on the module as it is, or every mutant looks killed.
        nice -n 15 "$PY/cosmic-ray" baseline cosmic-ray.toml ||
            { echo "mutants: $m: the covering tests fail without a mutant" >&2; exit 1; }
        nice -n 15 "$PY/cosmic-ray" exec cosmic-ray.toml "$session"
    )
    "$PY/cr-report" "$session" --show-diff --surviving-only >"mutants/$m.txt"
    rm -rf "$work"
    # The share killed of the mutants run (cr-report counts the skipped ones as done).
    "$PY/cosmic-ray" dump "$session" >"$work.json"
    "$PY/python" - "$m" "$work.json" <<'PY'
import collections, json, sys

outcomes = collections.Counter()
for line in open(sys.argv[2]):
    job, result = json.loads(line)
    if result is None:
        outcomes["pending"] += 1
    elif result["worker_outcome"] != "skipped":
        outcomes[result["test_outcome"] or result["worker_outcome"]] += 1
run = outcomes["killed"] + outcomes["survived"]
share = 100 * outcomes["killed"] / max(run, 1)
print(f"mutants: {sys.argv[1]}: {outcomes['killed']} of {run} killed ({share:.1f} %);", dict(outcomes))
PY
    rm -f "$work.json"
}

main "$@"
exit
