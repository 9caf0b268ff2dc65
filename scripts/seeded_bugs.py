"""Nine seeded bugs, each alone in a scratch copy: the tests that cover its module must fail.

`.venv/bin/python scripts/seeded_bugs.py` (a few minutes) prints, for each bug, whether the
tests caught it and the first test that failed; it exits 1 if any got through. The bugs are
those a review once found the suite let through (seven of ten, then; the code of one, the
failure figure's recovery, is gone); the compiled modules run as plain Python, as under
`make mutants`.
"""

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PY = ROOT / ".venv" / "bin" / "python"
BUGS = [  # name, file, the code, the bug, the covering tests, plain Python
    (
        "metrics.running rho_L / steps",
        "swarm_abm/metrics.py",
        "rho_local = totals[LOCAL_DENSITY_SUM] / count if count else math.nan",
        "rho_local = totals[LOCAL_DENSITY_SUM] / steps if count else math.nan",
        "tests/test_metrics.py",
        True,
    ),
    (
        "metrics.record_step last mean not / count",
        "swarm_abm/metrics.py",
        "density_sum / density_count if density_count > 0 else np.nan",
        "density_sum if density_count > 0 else np.nan",
        "tests/test_metrics.py",
        True,
    ),
    (
        "metrics.local_density n_local + 1 -> n_local",
        "swarm_abm/metrics.py",
        "return (n_local + 1) / (math.pi",
        "return n_local / (math.pi",
        "tests/test_metrics.py",
        True,
    ),
    (
        "phases.point_means mean -> median",
        "swarm_abm/phases.py",
        "means = groups[list(RUN_METRICS)].mean()",
        "means = groups[list(RUN_METRICS)].median()",
        "tests/test_phases.py",
        False,
    ),
    (
        "phases.crossing >= -> >",
        "swarm_abm/phases.py",
        "above = np.flatnonzero(xi >= level)",
        "above = np.flatnonzero(xi > level)",
        "tests/test_phases.py",
        False,
    ),
    (
        "claims.adaptive_outstrips_baseline always holds",
        "swarm_abm/claims.py",
        '{"never behind": {NEVER_BEHIND.quantity: worst}, "ahead": {AHEAD.quantity: best}}',
        '{"never behind": {NEVER_BEHIND.quantity: 0.0}, "ahead": {AHEAD.quantity: 1.0}}',
        "tests/test_claims.py",
        False,
    ),
    (
        "claims.clustering_onset test -> True",
        "swarm_abm/claims.py",
        "CLUSTER_AFTER.quantity: rise / start,",
        "CLUSTER_AFTER.quantity: 1.0,",
        "tests/test_claims.py",
        False,
    ),
    (
        "agents share_and_steer needed = k",
        "swarm_abm/agents.py",
        "needed = max(m.swarm.k[i], m.kernel_params.n_local)",
        "needed = m.swarm.k[i]",
        "tests/test_model.py",
        False,
    ),
    (
        "algorithms.power d != 6 loop one longer",
        "swarm_abm/algorithms.py",
        "for _ in range(d - 1):",
        "for _ in range(d):",
        "tests/test_algorithms.py tests/test_golden.py -k 'not N1000'",
        True,
    ),
]


def main() -> int:
    """Seed each bug, run its tests; the number of bugs that got through."""
    missed = 0
    for name, path, old, new, tests, plain in BUGS:
        work = Path(tempfile.mkdtemp(prefix="bug-"))
        copy = f"tar -C {ROOT} --exclude=./.venv --exclude=./.git --exclude=./mutants -cf - ."
        subprocess.run(f"{copy} | tar -C {work} -xf -", shell=True, check=True)
        source = (work / path).read_text()
        assert source.count(old) == 1, name
        (work / path).write_text(source.replace(old, new))
        env = {**os.environ, "PYTHONPATH": str(work)} | (
            {"NUMBA_DISABLE_JIT": "1"} if plain else {}
        )
        done = subprocess.run(
            f"nice -n 15 {PY} -m pytest -x -q -p no:cacheprovider -m 'not slow' {tests}",
            shell=True,
            cwd=work,
            env=env,
            capture_output=True,
            text=True,
        )
        failed = [line for line in done.stdout.splitlines() if line.startswith("FAILED")]
        caught = done.returncode == 1 and failed
        missed += not caught
        print(f"{name}: {'caught by ' + failed[0] if caught else 'NOT CAUGHT'}", flush=True)
        shutil.rmtree(work)
    return missed


if __name__ == "__main__":
    raise SystemExit(1 if main() else 0)
