"""The dashboard while its compiled code is warmed: a message, no Play or Step; then the page."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
import threading

import ipyvuetify as v
import pytest
import solara

from swarm_abm.dashboard import page, warming


def buttons(rc) -> dict[str, v.Btn]:
    """The page's buttons by their text."""
    found = {}
    for button in rc.find(v.Btn).widgets:
        text = [c for c in button.children if isinstance(c, str)]
        if text:
            found[text[0].strip()] = button
    return found


def message(rc):
    """The compiling message (a finder: assert_single, assert_empty)."""
    return rc.find(v.Html, class_="model-compiling")


def ready_marker(rc):
    """The page's ready marker (what the browser tests wait for)."""
    return rc.find(v.Html, attributes={"id": "model-ready"})


def test_the_page_says_it_is_compiling_until_the_warm_up_is_done(monkeypatch):
    release = threading.Event()
    warm = warming.Warming(work=release.wait)
    monkeypatch.setattr(warming, "WARMING", warm)
    _box, rc = solara.render(page.Page(), handle_error=False)
    try:
        assert not warm.ready
        message(rc).assert_single()
        assert message(rc).widget.children[1].children == [warming.MESSAGE]
        ready_marker(rc).assert_empty()
        shown = buttons(rc)
        for name in ("Play", "Step", "Lose half the swarm"):
            assert shown[name].disabled, name
        assert not shown["Reset"].disabled
        release.set()
        assert warm.wait(10)
        ready_marker(rc).wait_for(timeout=10)
        message(rc).assert_empty()
        shown = buttons(rc)
        for name in ("Play", "Step", "Lose half the swarm"):
            assert not shown[name].disabled, name
    finally:
        release.set()
        rc.close()


def test_a_failed_warm_up_still_shows_the_page(monkeypatch, capsys):
    def fail():
        raise RuntimeError("no compiler")

    warm = warming.Warming(work=fail).start()
    assert warm.wait(10) and "no compiler" in warm.error
    monkeypatch.setattr(warming, "WARMING", warm)
    _box, rc = solara.render(page.Page(), handle_error=False)
    try:
        ready_marker(rc).wait_for(timeout=10)
        message(rc).assert_empty()
    finally:
        rc.close()


def test_the_warm_up_is_started_once():
    calls = []
    warm = warming.Warming(work=lambda: calls.append(1))
    assert warm.start() is warm and warm.start() is warm
    assert warm.wait(10) and calls == [1]


EMPTY_CACHE = textwrap.dedent(
    """
    import threading

    import ipyvuetify as v
    import solara
    from swarm_abm.dashboard import warming

    # The warm-up is held until the page has been drawn, however fast this machine compiles.
    gate, work = threading.Event(), warming.WARMING.work
    warming.WARMING.work = lambda: (gate.wait(), work())
    from swarm_abm.dashboard import app, page  # the app starts the warm-up
    from swarm_abm.dashboard.settings import DEFAULTS, build

    _box, rc = solara.render(page.Page(), handle_error=False)
    rc.find(v.Html, class_="model-compiling").assert_single()
    assert not warming.WARMING.ready
    gate.set()
    assert warming.WARMING.wait(900) and warming.WARMING.error is None
    rc.find(v.Html, attributes={"id": "model-ready"}).wait_for(timeout=30)
    rc.find(v.Html, class_="model-compiling").assert_empty()
    model = build(DEFAULTS).model
    model.advance(3)
    assert model.steps == 3
    print("ok")
    """
)


@pytest.mark.slow  # compiles the fast engine from nothing: tens of seconds
def test_an_empty_cache_shows_the_message_then_steps(tmp_path):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba")}
    done = subprocess.run(
        [sys.executable, "-c", EMPTY_CACHE],
        env=env,
        capture_output=True,
        text=True,
        timeout=1200,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    assert done.stdout.strip().endswith("ok")
    assert "warm-up: done" in done.stderr
    assert any((tmp_path / "numba").rglob("*.nbi")), "the compiled code was cached there"
