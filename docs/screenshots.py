"""Regenerate the viewer screenshots the README shows (docs/img/*.png): run each scenario,
open its recording in the real Rerun viewer and save what the viewer draws.

    python docs/screenshots.py [--out docs/img] [--size 1400x800] [SCENARIO ...]

Needs a display: the one in $DISPLAY, else a virtual one started here with Xvfb (Debian:
`apt install xvfb mesa-vulkan-drivers libgl1-mesa-dri`). The viewer renders with its own GPU
backend (software Vulkan on a machine without a GPU).
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from mjsync.cli import main as mjsync

ROOT = Path(__file__).resolve().parents[1]
DEFAULT = ("ch2_sync_rise", "ch2_sync_smc_tuned", "ch5_reputation", "ch2_sync_smc_motor")


def _display() -> subprocess.Popen | None:
    """Start Xvfb on :99 unless a display is set; the process to stop afterwards."""
    if os.environ.get("DISPLAY"):
        return None
    xvfb = shutil.which("Xvfb")
    if xvfb is None:
        sys.exit("no display and no Xvfb: apt install xvfb mesa-vulkan-drivers libgl1-mesa-dri")
    proc = subprocess.Popen([xvfb, ":99", "-screen", "0", "1600x1000x24"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)  # fmt: skip
    os.environ["DISPLAY"] = ":99"
    time.sleep(2.0)
    return proc


def _halve(png: Path) -> None:
    """The viewer saves at twice the window size (a HiDPI frame buffer): keep the window's."""
    from PIL import Image

    with Image.open(png) as im:
        small = im.resize((im.width // 2, im.height // 2), Image.Resampling.LANCZOS)
    small.save(png, optimize=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scenarios", nargs="*", default=list(DEFAULT))
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "img")
    ap.add_argument("--size", default="1400x800")
    args = ap.parse_args()
    rerun = Path(sys.executable).parent / "rerun"
    viewer = str(rerun) if rerun.exists() else (shutil.which("rerun") or "rerun")
    args.out.mkdir(parents=True, exist_ok=True)
    xvfb = _display()
    try:
        with tempfile.TemporaryDirectory() as tmp:
            for name in args.scenarios:
                run = Path(tmp) / name
                if mjsync(["run", name, "--out", str(run)]) != 0:
                    print(f"note: {name}'s checks did not all pass", file=sys.stderr)
                shot = args.out / f"{name}.png"
                # RUST_LOG=error: the viewer's warnings (a container, a software rasterizer)
                # would otherwise be drawn as notifications over the plots
                subprocess.run([viewer, str(run / "recording.rrd"), "--screenshot-to", str(shot),
                                "--window-size", args.size], check=True, timeout=300,
                               env={**os.environ, "RUST_LOG": "error"},
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)  # fmt: skip
                _halve(shot)
                print(f"wrote {shot}")
    finally:
        if xvfb is not None:
            xvfb.terminate()


if __name__ == "__main__":
    main()
