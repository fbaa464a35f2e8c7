"""Session 32: the bundled walk with a start and a stop, for probes; from session 33 it is the bundled
walk itself (motions/generate_default.py, `walk_frames`), and this writes the same poses.

Standing 0.6 s, the speed rising smoothly to the steady walk's over one stride, steady walking,
slowing to a stop over one stride, standing again. Writes WALK_START.bvh into DIR.

    python docs/results/2026-12-24/walk_start.py DIR [SECONDS]
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

_spec = importlib.util.spec_from_file_location("gen", Path(__file__).resolve().parents[3] / "motions" / "generate_default.py")
gen = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(gen)


def main() -> None:
    duration = float(sys.argv[2]) if len(sys.argv) > 2 else gen.WALK_DURATION
    poses = gen.walk_frames(duration)
    print(gen.write_clip("walk_start", lambda t: poses[round(t * gen.FPS)], len(poses) / gen.FPS, Path(sys.argv[1])))


if __name__ == "__main__":
    main()
