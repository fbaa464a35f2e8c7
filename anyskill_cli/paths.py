"""Where the user-editable data folders (pipelines/, motions/, prompts/, eval/) are."""

from __future__ import annotations

import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent


def data_dir(name: str) -> Path:
    """The folder `name` from the source tree (editable install) or <prefix>/share/anyskill."""
    for base in (REPO, Path(sys.prefix) / "share" / "anyskill"):
        if (base / name).is_dir():
            return base / name
    return REPO / name
