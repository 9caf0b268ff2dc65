"""How fast the dashboard plays, measured in a real (headless) browser.

Serves the app on a free loopback port (``swarm_abm/dashboard/harness.py``: stopped with the
browser however this script ends, Ctrl-C and SIGTERM included), opens it in Debian's
Chromium in ``--tabs`` tabs (each its own session, as a class would; every off-machine
request aborted), presses Play in all of them and, after a warm-up, counts for a while
every arena each tab actually draws and the model step each one shows.

Reports, per steps-per-frame value, frames drawn per second (median and slowest tab) and
model steps per second; and the server's resident memory before the tabs open, after they
have played, and after they are closed (``--soak`` plays longer first).

With ``--screenshots docs/img`` it takes the teaching guide's pictures instead.

Usage::

    python batch/bench_dashboard.py [--tabs 30] [--seconds 10] [--steps-per-frame 10 50]
        [--n 1000] [--soak 300] [--cycles 3] [--app app.py]
    python batch/bench_dashboard.py --screenshots docs/img
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from pathlib import Path

from PIL import Image

from swarm_abm.dashboard.harness import chromium, cpu_seconds, open_tab, rss_mb, served

# Records (time, step) of every arena drawn: the svg is replaced on each frame.
OBSERVE = """() => {
  window.__frames = [];
  if (window.__observing) return;
  window.__observing = true;
  const seen = new WeakSet();
  const record = () => {
    const svg = document.querySelector('svg#arena');
    if (svg && !seen.has(svg)) {
      seen.add(svg);
      window.__frames.push([performance.now(), Number(svg.dataset.step)]);
    }
  };
  new MutationObserver(record).observe(document.body, {childList: true, subtree: true});
}"""


def cpu_share(before: dict, after: dict, server: int, seconds: float) -> str:
    """Where the machine's CPU went between two :func:`cpu_seconds` readings, in cores."""
    groups: dict[str, float] = {}
    for (pid, name), total in after.items():
        spent = total - before.get((pid, name), 0.0)
        if pid == server:
            group = "server"
        elif "chrom" in name:
            group = "chromium"
        else:
            group = "other"
        groups[group] = groups.get(group, 0.0) + spent
    return ", ".join(
        f"{g} {groups.get(g, 0.0) / seconds:.2f}" for g in ("server", "chromium", "other")
    )


def rates(frames: list) -> tuple[float, float]:
    """Frames/s and model steps/s from a tab's recorded (time ms, step) pairs."""
    if len(frames) < 2:
        return 0.0, 0.0
    (t0, s0), (t1, s1) = frames[0], frames[-1]
    elapsed = (t1 - t0) / 1000
    return (len(frames) - 1) / elapsed, (s1 - s0) / elapsed


def press_all(tabs, name: str) -> None:
    """Press a button (Play or Pause) in every tab."""
    other = "Pause" if name == "Play" else "Play"
    for tab in tabs:
        tab.get_by_role("button", name=name, exact=True).click()
    for tab in tabs:
        tab.wait_for_selector(f"button:has-text('{other}')")


def measure(tabs, seconds: float, warmup: float, server: int):
    """Play every tab for warmup + seconds.

    Returns:
        (frames/s, steps/s) of each tab over the last ``seconds``, and where the CPU went.
    """
    for tab in tabs:
        tab.evaluate(OBSERVE)
    press_all(tabs, "Play")
    time.sleep(warmup)
    for tab in tabs:
        tab.evaluate("window.__frames = []")
    before, start = cpu_seconds(), time.monotonic()
    time.sleep(seconds)
    cpu = cpu_share(before, cpu_seconds(), server, time.monotonic() - start)
    frames = [tab.evaluate("window.__frames") for tab in tabs]
    press_all(tabs, "Pause")
    return [rates(f) for f in frames], cpu


SCENES = (
    # (file, teaching button or None for the defaults, steps to play, show the k links)
    ("dashboard.png", None, 2_000, True),
    ("low.png", "Low density", 5_000, False),
    ("transition.png", "Transition", 5_000, False),
    ("high.png", "High density", 5_000, False),
    ("adaptive.png", "Adaptive (L = 20)", 5_000, False),
    ("baseline.png", "Baseline (L = 20)", 5_000, False),
)


def choose_steps_per_frame(page, spf: int) -> None:
    """Pick a value in the page's steps-per-frame menu."""
    page.get_by_label("steps per frame").click(force=True)
    page.get_by_role("option", name=str(spf), exact=True).click()
    page.wait_for_selector(".v-menu__content", state="hidden")


def play_until(page, steps: int) -> None:
    """Play until the step count reaches ``steps``, then pause."""
    page.get_by_role("button", name="Play", exact=True).click()
    page.wait_for_function(
        f"Number(document.querySelector('#step-count').innerText) >= {steps}", timeout=120_000
    )
    page.get_by_role("button", name="Pause", exact=True).click()
    page.wait_for_selector("button:has-text('Play')")


def screenshots(page, folder: Path) -> None:
    """The teaching guide's pictures: each scene played for a while, then photographed."""
    folder.mkdir(parents=True, exist_ok=True)
    choose_steps_per_frame(page, 100)
    for name, button, steps, links in SCENES:
        if button is not None:
            page.get_by_role("button", name=button, exact=True).click()
            page.wait_for_function("document.querySelector('#step-count')?.innerText === '0'")
        links_box = page.get_by_label("show k-nearest links of one tracker")
        if links:
            links_box.check(force=True)
            page.wait_for_selector("svg#arena line.link", state="attached")
        elif links_box.is_checked():
            links_box.uncheck(force=True)
            page.wait_for_selector("svg#arena line.link", state="detached")
        play_until(page, steps)
        page.wait_for_selector("svg#phase-diagram", state="attached", timeout=120_000)
        path = folder / name
        page.screenshot(path=str(path), full_page=True)
        shrink(Image.open(path)).save(path, optimize=True)
        print(f"wrote {path}")


def shrink(picture: Image.Image) -> Image.Image:
    """A screenshot in 128 colours: sharp at a third of the size in git.

    An octree, not the default median cut: median cut gives its colours to the many pixels,
    so a colour few pixels have (the orange of the few tracking robots) came out yellow or
    maroon; an octree splits colour space by position, so a colour far from the others keeps
    a leaf of its own.
    """
    return picture.convert("RGB").quantize(128, method=Image.Quantize.FASTOCTREE)


def set_n(tab, n: int) -> None:
    """Type a swarm size into the page."""
    field = tab.get_by_label("N, trackers")
    field.fill(str(n))
    field.press("Enter")
    tab.wait_for_function(f"document.querySelector('svg#arena')?.dataset.n === '{n}'")


def bench(browser, url: str, server, args) -> None:
    """Print frames/s and steps/s for each steps-per-frame value asked for, and memory."""
    print(f"server memory before any tab: {rss_mb(server.pid):.0f} MB")
    for cycle in range(args.cycles):
        opened = [open_tab(browser, url, 120_000) for _ in range(args.tabs)]
        tabs = [tab for _, tab in opened]
        if args.n is not None:
            for tab in tabs:
                set_n(tab, args.n)
        if cycle == 0:
            n = tabs[0].evaluate("document.querySelector('svg#arena').dataset.n")
            print(
                f"N = {n}, {args.tabs} tab(s) playing at once, {args.seconds:g} s per "
                f"measurement after {args.warmup:g} s warm-up"
            )
            for spf in args.steps_per_frame:
                report(tabs, spf, server, args)
        if args.soak:
            press_all(tabs, "Play")
            time.sleep(args.soak)
            press_all(tabs, "Pause")
            steps = max(int(tab.inner_text("#step-count")) for tab in tabs)
            print(f"after a {args.soak:g} s soak (up to {steps:,} steps a tab): ", end="")
        print(f"server memory with the tabs open: {rss_mb(server.pid):.0f} MB")
        for context, tab in opened:
            tab.close(run_before_unload=True)  # as a user closes a tab: the page says so
            context.close()
        time.sleep(10)
        print(f"server memory 10 s after closing them: {rss_mb(server.pid):.0f} MB")


def report(tabs, spf: int, server, args) -> None:
    """Measure the tabs at ``spf`` steps per frame and print the figures."""
    for tab in tabs:
        choose_steps_per_frame(tab, spf)
    computing = sum(tab.locator(".curve-computing").count() for tab in tabs)
    results, cpu = measure(tabs, args.seconds, args.warmup, server.pid)
    computing = min(computing, sum(tab.locator(".curve-computing").count() for tab in tabs))
    fps = [r[0] for r in results]
    sps = statistics.median(r[1] for r in results)
    print(
        f"steps per frame {spf:4d}: {statistics.median(fps):6.1f} frames/s drawn per tab "
        f"(median; slowest tab {min(fps):.1f}), {sps:8.1f} model steps/s per tab"
    )
    print(f"    CPU used meanwhile, in cores (of {os.cpu_count()}): {cpu}")
    if computing:
        print(f"    the curve of {computing} tab(s) was being computed all the while")


def main() -> None:
    """Serve the app, drive it, print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tabs", type=int, default=1, help="Tabs playing at once. Default: 1.")
    parser.add_argument(
        "--seconds", type=float, default=10.0, help="Seconds of each measurement. Default: 10."
    )
    parser.add_argument(
        "--warmup", type=float, default=3.0, help="Seconds played before it. Default: 3."
    )
    parser.add_argument(
        "--steps-per-frame", type=int, nargs="+", default=[10], help="Each measured. Default: 10."
    )
    parser.add_argument("--n", type=int, default=None, help="Swarm size. Default: the page's.")
    parser.add_argument(
        "--soak", type=float, default=0, help="Play this many seconds more. Default: 0."
    )
    parser.add_argument(
        "--cycles",
        type=int,
        default=1,
        help="Open, play and close the tabs this many times. Default: 1.",
    )
    parser.add_argument("--app", default="app.py", help="What solara serves. Default: app.py.")
    parser.add_argument(
        "--screenshots", type=Path, default=None, help="Write the docs' pictures here instead."
    )
    args = parser.parse_args()

    with served(args.app) as (url, server), chromium() as browser:
        if args.screenshots is not None:
            # tall enough that the whole page fits: solara's layout scrolls inside itself
            context, page = open_tab(browser, url, 60_000, {"width": 1400, "height": 1150})
            screenshots(page, args.screenshots)
            context.close()
        else:
            bench(browser, url, server, args)


if __name__ == "__main__":
    main()
