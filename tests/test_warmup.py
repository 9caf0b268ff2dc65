from swarm_abm import warmup
from swarm_abm.params import ENGINES, strategies


def test_warm_up_covers_every_engine_and_strategy():
    covered = {(case["engine"], case["strategy"]) for case in warmup.cases()}
    assert covered == {(e, s) for e in ENGINES for s in strategies()}


def test_warm_up_steps_every_case_and_reports_progress(capsys):
    seconds = warmup.warm_up()
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == len(warmup.cases()) + 1
    assert lines[0].startswith("warm-up 1/")
    assert lines[-1].startswith("warm-up: done")
    assert seconds >= 0
