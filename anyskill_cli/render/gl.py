"""Choosing an offscreen OpenGL backend for MuJoCo before it is imported."""

from __future__ import annotations

import os
import subprocess
import sys

from anyskill_cli.errors import AnyskillError

BACKENDS = ("egl", "osmesa")
_PROBE = "import mujoco; r = mujoco.Renderer(mujoco.MjModel.from_xml_string('<mujoco><worldbody><geom size=\"1\"/></worldbody></mujoco>'), 16, 16); r.render()"


def probe(backend: str, timeout: float = 30.0) -> tuple[bool, str]:
    """Whether MuJoCo can render offscreen with `backend` (checked in a subprocess; never raises)."""
    env = dict(os.environ, MUJOCO_GL=backend, PYOPENGL_PLATFORM=backend)
    try:
        res = subprocess.run([sys.executable, "-c", _PROBE], env=env, capture_output=True, text=True, timeout=timeout)
    except (OSError, subprocess.TimeoutExpired) as exc:
        return False, str(exc)
    msg = (res.stderr.strip().splitlines() or [""])[-1]
    return res.returncode == 0, msg


def _load_triton_first() -> None:
    """Import triton (shipped with torch's CUDA builds) before any GL context exists: its bundled
    LLVM clashes with Mesa's, and importing it after an EGL context was created segfaults (the other
    order works). transformers and torch._dynamo import it lazily, so take it first, once."""
    try:
        import triton  # noqa: F401
    except ImportError:
        pass


def ensure_backend() -> str:
    """Set MUJOCO_GL to a working backend (respecting a user's choice) and return it."""
    _load_triton_first()
    chosen = os.environ.get("MUJOCO_GL")
    if chosen:
        os.environ.setdefault("PYOPENGL_PLATFORM", chosen)
        return chosen
    if "mujoco" in sys.modules:  # too late to choose; whatever MuJoCo picked applies
        return "default"
    for backend in BACKENDS:
        ok, _ = probe(backend)
        if ok:
            os.environ["MUJOCO_GL"] = backend
            os.environ["PYOPENGL_PLATFORM"] = backend
            return backend
    raise AnyskillError(
        "no offscreen OpenGL backend works; install Mesa (apt-get install -y libegl1 libgl1-mesa-dri libosmesa6) "
        "or set MUJOCO_GL=egl|osmesa"
    )
