"""On-demand check (not in CI): write the HTML report of run folders, screenshot it in headless chromium.

Usage::

    python tools/screenshot_report.py RUN_DIR [RUN_DIR ...] [--out report.png] [--width 1200] [--height 3000]

Writes ``<out stem>.html`` beside the screenshot. Uses Debian's chromium (``/usr/bin/chromium``); when it
is missing and we are root, installs it with ``apt-get update && apt-get install -y chromium``. Chromium runs
with networking features off and a fresh profile folder, so the screenshot also shows that the report
needs nothing from the network. Look at the PNG afterwards, at a laptop width (1200) and a phone width (400).
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from prosim.render.report import write_report

CHROMIUM = Path("/usr/bin/chromium")


def ensure_chromium() -> Path:
    """The chromium executable, installing Debian's package when it is missing (root only)."""
    if CHROMIUM.exists():
        return CHROMIUM
    found = shutil.which("chromium")
    if found:
        return Path(found)
    if os.geteuid() != 0:
        raise SystemExit("chromium is missing: install it with `apt-get install -y chromium` (as root)")
    subprocess.run(["apt-get", "update"], check=True)
    subprocess.run(
        ["apt-get", "install", "-y", "chromium"],
        check=True,
        env={**os.environ, "DEBIAN_FRONTEND": "noninteractive"},
    )
    return CHROMIUM


def screenshot(html_file: Path, png: Path, width: int, height: int, chromium: Path) -> Path:
    """Screenshot ``html_file`` at ``width`` x ``height`` pixels into ``png`` with headless chromium."""
    with tempfile.TemporaryDirectory(prefix="prosim-chromium-") as profile:
        cmd = [
            str(chromium),
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
            f"--user-data-dir={profile}",
            f"--screenshot={png.resolve()}",
            f"--window-size={width},{height}",
            html_file.resolve().as_uri(),
        ]
        subprocess.run(cmd, check=True, timeout=120, capture_output=True)
    return png


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dirs", nargs="+", type=Path, help="run folders written by `prosim simulate`")
    parser.add_argument("--out", type=Path, default=Path("report.png"), help="the screenshot to write")
    parser.add_argument("--width", type=int, default=1200, help="window width (px); try 400 for a phone")
    parser.add_argument("--height", type=int, default=3000, help="window height (px)")
    args = parser.parse_args(argv)
    html_file = write_report(args.run_dirs, args.out.with_suffix(".html"))
    png = screenshot(html_file, args.out, args.width, args.height, ensure_chromium())
    print(f"report: {html_file}\nscreenshot: {png} ({args.width} x {args.height})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
