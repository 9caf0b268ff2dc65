#!/usr/bin/env bash
# Mutation testing with cosmic-ray: `make mutants` (all five modules) or
# `bash scripts/mutants.sh phases published` (some). Not in CI: it runs the covering tests once
# per mutant, about an hour per 500 mutants on 2 cores.
#
# Each module is mutated in a scratch copy of the repository (the work tree is never touched),
# one mutant at a time, and only the test files that cover it run (`-x`: the first failure
# kills the mutant). The session is kept in mutants/<module>.sqlite: running again resumes
# it; delete the file to start afresh after changing the module or its tests. The report of
# each module (every surviving mutant with its diff) goes to mutants/<module>.txt, and the
# share killed is printed. docs/development.md lists the survivors judged equivalent.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
PY=$ROOT/.venv/bin

declare -A TESTS=(
    [metrics]="tests/test_metrics.py"
    [phases]="tests/test_phases.py tests/test_claims.py"
    [published]="tests/test_published.py tests/test_claims.py"
    [claims]="tests/test_claims.py"
    [algorithms]="tests/test_algorithms.py tests/test_properties.py tests/test_golden.py -k 'not N1000'"
)
# The compiled modules run as plain Python (the same results bit for bit, docs/development.md):
# a mutant of them would otherwise recompile every function, a minute each. Their tests are
# those that stay quick without the compiler (small swarms, few steps).
declare -A ENV=([metrics]="NUMBA_DISABLE_JIT=1" [algorithms]="NUMBA_DISABLE_JIT=1")

modules=("$@")
[ $# -gt 0 ] || modules=(metrics phases published claims algorithms)
mkdir -p mutants
for m in "${modules[@]}"; do
    [ -n "${TESTS[$m]:-}" ] || { echo "mutants: no module $m (one of ${!TESTS[*]})" >&2; exit 2; }
    work=$(mktemp -d /tmp/mutants-"$m".XXXX)
    # A copy without the venv and git (tar keeps the timestamps the compile cache checks).
    tar -C "$ROOT" --exclude=./.venv --exclude=./.git --exclude=./mutants --exclude=./site \
        -cf - . | tar -C "$work" -xf -
    cat >"$work/cosmic-ray.toml" <<EOF
[cosmic-ray]
module-path = "swarm_abm/$m.py"
timeout = 300.0
excluded-modules = []
test-command = "env ${ENV[$m]:-} PYTHONPATH=$work $PY/python -m pytest -x -q -p no:cacheprovider -m 'not slow' ${TESTS[$m]}"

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
    session=$ROOT/mutants/$m.sqlite
    (
        cd "$work"
        if [ ! -f "$session" ]; then
            "$PY/cosmic-ray" init cosmic-ray.toml "$session"
            "$PY/cr-filter-operators" "$session" cosmic-ray.toml
        fi
        # The covering tests must pass on the module as it is, or every mutant looks killed.
        nice -n 15 "$PY/cosmic-ray" baseline cosmic-ray.toml ||
            { echo "mutants: $m: the covering tests fail without a mutant" >&2; exit 1; }
        nice -n 15 "$PY/cosmic-ray" exec cosmic-ray.toml "$session"
    )
    "$PY/cr-report" "$session" --show-diff >"mutants/$m.txt"
    rm -rf "$work"
    echo "mutants: $m: $(tail -n 3 "mutants/$m.txt" | tr '\n' ' ')"
done
