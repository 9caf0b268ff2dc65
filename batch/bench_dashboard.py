"""How fast the dashboard plays, measured in a real (headless) browser.

Starts ``solara run app.py`` on a free loopback port, opens it in Debian's Chromium
(every off-machine request aborted), presses Play and, after a warm-up, counts for a
while every arena the browser actually draws and the model step each one shows.

Reports model steps per second while playing and frames drawn per second (the
dashboard's targets with the defaults, N = 50: >= 100 steps/s and >= 5 frames/s).

With ``--screenshots docs/img`` it takes the teaching guide's pictures instead.

Usage::

    python batch/bench_dashboard.py [--seconds 10] [--steps-per-frame 10 50] [--n 50]
    python batch/bench_dashboard.py --screenshots docs/img
"""

from __future__ import annotations

import argparse
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

from PIL import Image
from playwright.sync_api import sync_playwright

ROOT = Path(__file__).resolve().parent.parent
CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]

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


def free_port() -> int:
    """A free TCP port on the loopback interface."""
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def wait_for(url: str, process: subprocess.Popen, timeout: float = 90) -> None:
    """Wait until the server answers at ``url``."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if process.poll() is not None:
            raise SystemExit(f"solara exited with code {process.returncode}")
        try:
            with urllib.request.urlopen(url, timeout=2):
                return
        except OSError:
            time.sleep(0.3)
    raise SystemExit(f"solara did not answer at {url}")


def measure(page, seconds: float, warmup: float) -> tuple[float, float, int]:
    """Play for warmup + seconds; frames/s and steps/s over the last ``seconds``."""
    page.evaluate(OBSERVE)
    page.get_by_role("button", name="Play", exact=True).click()
    page.wait_for_selector("button:has-text('Pause')")
    page.wait_for_timeout(warmup * 1000)
    page.evaluate("window.__frames = []")
    page.wait_for_timeout(seconds * 1000)
    frames = page.evaluate("window.__frames")
    page.get_by_role("button", name="Pause", exact=True).click()
    page.wait_for_selector("button:has-text('Play')")
    if len(frames) < 2:
        return 0.0, 0.0, len(frames)
    (t0, s0), (t1, s1) = frames[0], frames[-1]
    elapsed = (t1 - t0) / 1000
    return (len(frames) - 1) / elapsed, (s1 - s0) / elapsed, len(frames)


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
        # 128 colours keep the pictures sharp at a third of the size in git
        Image.open(path).convert("RGB").quantize(128).save(path, optimize=True)
        print(f"wrote {path}")


def bench(page, args) -> None:
    """Print frames/s and steps/s for each steps-per-frame value asked for."""
    if args.n is not None:
        field = page.get_by_label("N, trackers (2..1000)")
        field.fill(str(args.n))
        field.press("Enter")
        page.wait_for_function(f"document.querySelector('svg#arena')?.dataset.n === '{args.n}'")
    n = page.evaluate("document.querySelector('svg#arena').dataset.n")
    print(f"N = {n}, {args.seconds:g} s per measurement after {args.warmup:g} s warm-up")
    for spf in args.steps_per_frame:
        choose_steps_per_frame(page, spf)
        fps, sps, count = measure(page, args.seconds, args.warmup)
        print(
            f"steps per frame {spf:4d}: {fps:6.1f} frames/s drawn, "
            f"{sps:8.1f} model steps/s ({count} frames)"
        )


def main() -> None:
    """Serve the app, drive it, print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--warmup", type=float, default=2.0)
    parser.add_argument("--steps-per-frame", type=int, nargs="+", default=[10])
    parser.add_argument("--n", type=int, default=None, help="swarm size (default: the page's)")
    parser.add_argument(
        "--screenshots", type=Path, default=None, help="write the docs' pictures here instead"
    )
    args = parser.parse_args()

    port = free_port()
    url = f"http://127.0.0.1:{port}/"
    server = subprocess.Popen(
        [
            *(str(Path(sys.executable).with_name("solara")), "run", "app.py", "--production"),
            *("--no-open", "--port", str(port), "--host", "127.0.0.1"),
        ],
        cwd=ROOT,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        wait_for(url, server)
        with sync_playwright() as playwright:
            browser = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
            # tall enough that the whole page fits: solara's layout scrolls inside itself
            page = browser.new_page(viewport={"width": 1400, "height": 1150})
            page.set_default_timeout(60_000)
            page.route(
                "**/*",
                lambda r: r.continue_() if "//127.0.0.1" in r.request.url else r.abort(),
            )
            page.goto(url)
            page.wait_for_selector("svg#arena circle.tracker", timeout=60_000)
            if args.screenshots is not None:
                screenshots(page, args.screenshots)
            else:
                bench(page, args)
            browser.close()
    finally:
        server.terminate()
        try:
            server.wait(timeout=10)
        except subprocess.TimeoutExpired:
            server.kill()


if __name__ == "__main__":
    main()
