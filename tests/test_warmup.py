import pytest

from swarm_abm import warmup
from swarm_abm.params import ENGINES, strategies


def test_warm_up_covers_every_engine_and_strategy():
    covered = {(case["engine"], case["strategy"]) for case in warmup.cases()}
    assert covered == {(e, s) for e in ENGINES for s in strategies()}


@pytest.mark.slow  # on a cold cache it compiles every function: a minute
def test_warm_up_steps_every_case_and_reports_progress(capsys):
    seconds = warmup.warm_up()
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == len(warmup.cases()) + 1
    assert [line.split(":")[0] for line in lines[:-1]] == [
        f"warm-up {i}/{len(warmup.cases())}" for i in range(1, len(warmup.cases()) + 1)
    ]
    assert lines[-1] == f"warm-up: done in {seconds:.0f} s"
