"""`anyskill info`: versions, the working GL backend, devices and CLIP weights. Never raises."""

from __future__ import annotations

import argparse
import importlib.metadata as md
import importlib.util
import os
import platform
import re
import subprocess
import sys
from pathlib import Path

from anyskill_cli.config import cpu_has_bf16


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "info", help="print versions, the GL backend that works, devices and CLIP weight status",
        description="Print the versions of anyskill and its dependencies (torch with its build tag: +cpu, "
        "+cu..., or none for the CUDA build from PyPI), which offscreen OpenGL backends work (each tried in a "
        "subprocess), the CPUs and GPUs, whether torch can use a GPU, and the CLIP weights' status. Never fails.")
    p.add_argument("--no-probe", action="store_true", help="skip the subprocess probes (rendering, torch's GPU check)")
    p.set_defaults(func=main)
    return p


def _version(dist: str) -> str:
    try:
        return md.version(dist)
    except md.PackageNotFoundError:
        return "not installed"
    except Exception as exc:  # noqa: BLE001 - info must never fail
        return f"unknown ({exc})"


def torch_build() -> dict[str, str | None]:
    """torch's full version and the CUDA / ROCm version it was built for, read from torch/version.py.

    The wheel's metadata drops the local tag (PyPI's CUDA build says plain "2.x.y"); reading the
    file instead of importing torch keeps `info` fast."""
    try:
        spec = importlib.util.find_spec("torch")
        if spec is None or not spec.submodule_search_locations:
            return {"version": None}
        text = (Path(list(spec.submodule_search_locations)[0]) / "version.py").read_text()
    except Exception:  # noqa: BLE001 - info must never fail
        return {"version": _version("torch")}

    def value(name: str) -> str | None:
        m = re.search(rf"^{name}\s*(?::[^=]*)?=\s*['\"]([^'\"]*)['\"]", text, re.M)
        return m.group(1) if m else None

    return {"version": value("__version__") or _version("torch"), "cuda": value("cuda"), "hip": value("hip")}


def _torch_line(build: dict[str, str | None]) -> str:
    v = build.get("version")
    if not v:
        return "not installed"
    if build.get("cuda"):
        kind = f"CUDA {build['cuda']} build" + ("" if "+" in v else ", the default from PyPI: about 6 GB installed")
    elif build.get("hip"):
        kind = f"ROCm {build['hip']} build"
    else:
        kind = "CPU-only build"
    return f"{v} ({kind})"


_GPU_PROBE = ("import torch; ok = torch.cuda.is_available(); "
              "print('yes', torch.cuda.device_count(), torch.cuda.get_device_name(0) if ok else '') if ok else print('no')")


def torch_gpu(timeout: float = 60.0) -> str:
    """Whether torch can use a GPU, asked of torch itself in a subprocess (importing it takes seconds)."""
    try:
        res = subprocess.run([sys.executable, "-c", _GPU_PROBE], capture_output=True, text=True, timeout=timeout)
    except Exception as exc:  # noqa: BLE001
        return f"unknown ({type(exc).__name__})"
    words = res.stdout.split(maxsplit=2)
    if res.returncode != 0 or not words:
        last = (res.stderr.strip().splitlines() or ["no output"])[-1]
        return f"unknown (torch failed to load: {last[:120]})"
    if words[0] == "yes":
        return f"yes, {words[1]} CUDA device(s)" + (f" ({words[2].strip()})" if len(words) > 2 else "")
    return "no (CPU only)"


def main(args: argparse.Namespace) -> int:
    from anyskill_cli import __version__

    print(f"anyskill        {__version__}")
    print(f"python          {platform.python_version()} ({platform.machine()}, {os.cpu_count()} cpus)")
    build = torch_build()
    for dist in ("numpy", "mujoco", "torch", "pybullet", "opencv-python-headless", "open_clip_torch", "imageio-ffmpeg", "trimesh", "mcap", "PyYAML"):
        print(f"{dist:15s} {_torch_line(build) if dist == 'torch' else _version(dist)}")
    gpu_answer = pool = None
    if not args.no_probe:
        from concurrent.futures import ThreadPoolExecutor

        pool = ThreadPoolExecutor(4)  # the GL probes and torch's GPU check run side by side
        if build.get("version"):
            gpu_answer = pool.submit(torch_gpu)
        try:
            from anyskill_cli.render.gl import BACKENDS, probe

            results = list(pool.map(lambda b: probe(b, timeout=15.0)[0], BACKENDS))
            working = [b for b, ok in zip(BACKENDS, results) if ok]
            chosen = os.environ.get("MUJOCO_GL")
            print(f"gl backends     {', '.join(working) or 'none (install Mesa: libegl1 libgl1-mesa-dri libosmesa6)'}"
                  + (f" (MUJOCO_GL={chosen})" if chosen else ""))
        except Exception as exc:  # noqa: BLE001
            print(f"gl backends     probe failed: {exc}")
    # Importing torch takes seconds; the NVIDIA driver's proc entry tells whether a GPU is there.
    gpus = sorted(p.name for p in Path("/proc/driver/nvidia/gpus").glob("*")) if Path("/proc/driver/nvidia/gpus").is_dir() else []
    bf16 = "native bf16" if cpu_has_bf16() else "no native bf16: precision auto trains in fp32"
    print(f"devices         cpu ({os.cpu_count()} cores, {bf16})" + (f", {len(gpus)} NVIDIA GPU(s)" if gpus else ", no GPU"))
    if not build.get("version"):
        can = "torch is not installed"
    elif gpu_answer is not None:
        can = gpu_answer.result()
    elif not (build.get("cuda") or build.get("hip")):
        can = "no (CPU-only build)"
    else:
        can = "not checked (--no-probe)" + ("; a GPU driver is present" if gpus else "; no GPU driver found")
    print(f"torch on GPU    {can}")
    if pool is not None:
        pool.shutdown(wait=False)
    try:
        from anyskill_cli.reward.openclip import default_weights_status

        print(f"clip weights    openclip:ViT-B-32/laion2b_s34b_b79k: {default_weights_status()}")
    except Exception as exc:  # noqa: BLE001 - info must never fail
        print(f"clip weights    unknown ({exc})")
    shipped = Path(__file__).resolve().parent.parent / "data" / "humanoid_clip"
    print(f"offline scorer  humanoid-clip:default: {'shipped' if shipped.is_dir() else 'missing from this installation'}")
    from anyskill_cli.llc.policy import DEFAULT_DIR

    if (DEFAULT_DIR / "policy.pt").is_file():
        clips = sorted(p.stem for p in (DEFAULT_DIR / "motions" / "clips").glob("*.npz"))
        print(f"controller      --llc default: shipped ({', '.join(clips)}; model card {DEFAULT_DIR / 'README.md'})")
    else:
        print("controller      --llc default: missing from this installation (train one with `anyskill train-llc`)")
    from anyskill_cli.projection.scorer import DEFAULT_DIR as PROJECTION_DIR

    if (PROJECTION_DIR / "latest.pt").is_file():
        print(f"projection      projection:default: shipped (the default controller's states -> humanoid-clip:default "
              f"image features; model card {PROJECTION_DIR / 'README.md'})")
    else:
        print("projection      projection:default: missing from this installation (make one with `anyskill "
              "collect-states` and `anyskill finetune-projection`)")
    return 0
