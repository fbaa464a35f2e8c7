"""`anyskill bench sim`: raw MuJoCo physics vs the full environment step, threads, PyBullet beside.

For each N: the full env step (physics, PD, observations, histories, resets, terminations) with one
thread and with every core, and raw physics on copies of the same MjData (mj_step with the same
substeps, single-threaded, nothing else), all in env steps per second. The three are measured in
turn, `--repeats` times, and the medians reported, so a change in machine speed during the run
affects all of them alike. Actions are the standing pose's
targets plus noise (sigma 0.3), so characters stand, stumble, fall and get reset as in training.
Targets: full step at N=64 >= 0.6x raw physics; both cores >= 1.6x one thread.
The core-scaling figure needs idle cores (it fell to 0.9x on a loaded machine), so the load average
before and after the run is printed and saved, with a warning when other work was running.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

# A 1-minute load average above this share of the cores means other work competes with the bench.
BUSY_LOAD_PER_CORE = 0.25


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--envs", default="16,64,256", help="comma-separated numbers of envs")
    p.add_argument("--steps", type=int, default=100, help="timed control steps per measurement")
    p.add_argument("--repeats", type=int, default=3, help="alternating repeats of each measurement (the median is reported)")
    p.add_argument("--pybullet-envs", type=int, default=4, help="envs for the PyBullet measurement (0 = skip)")
    p.add_argument("--motions", default="", help="motion library for reference-state resets (default: standing resets only)")


def load_average() -> list[float] | None:
    """The 1-, 5- and 15-minute load averages (None where the OS has none)."""
    try:
        return [round(x, 2) for x in os.getloadavg()]
    except (OSError, AttributeError):
        return None


def busy_warning(load: list[float] | None, cores: int) -> str | None:
    """A warning when the machine was busy before the bench started, else None."""
    if load is None or load[0] <= BUSY_LOAD_PER_CORE * cores:
        return None
    return (f"bench sim: warning: the machine is busy (load average {load[0]:.2f} over {cores} cores before the "
            "run); other work competes for the cores, so the rates, and the core speed-up most, read low")


def _actions(env, rng, n):
    import numpy as np

    from anyskill_cli.humanoid.spec import pose_action

    stand = pose_action(np.zeros(env.num_actions))
    return np.clip(stand + 0.3 * rng.standard_normal((n, env.num_actions)), -1.0, 1.0)


class _Timed:
    """An env stepped by pre-drawn actions, timed in slices (so measurements can alternate)."""

    def __init__(self, cfg, lib, warmup: int = 5):
        import numpy as np

        from anyskill_cli.envs import make_env

        self.env = make_env(cfg, lib)
        self.env.reset()
        self.rng = np.random.default_rng(0)
        for _ in range(warmup):
            self.env.step(_actions(self.env, self.rng, cfg.num_envs))

    def rate(self, steps: int) -> float:
        """Env steps per second over the next `steps` control steps."""
        n = self.env.num_envs
        acts = [_actions(self.env, self.rng, n) for _ in range(steps)]
        t0 = time.perf_counter()
        for a in acts:
            self.env.step(a)
        return n * steps / (time.perf_counter() - t0)

    def raw_rate(self, steps: int) -> float:
        """mj_step alone (same substeps, one thread) on copies of the env's current MjData."""
        import copy

        import mujoco

        m = self.env.backend.model
        datas = [copy.copy(d) for d in self.env.backend.datas]
        substeps = self.env.cfg.substeps
        t0 = time.perf_counter()
        for _ in range(steps):
            for d in datas:
                mujoco.mj_step(m, d, substeps)
        return len(datas) * steps / (time.perf_counter() - t0)

    def close(self) -> None:
        self.env.close()


def run(args: argparse.Namespace) -> dict:
    import numpy as np

    from anyskill_cli.envs import EnvConfig

    lib = None
    if args.motions:
        from anyskill_cli.motion.library import MotionLibrary

        lib = MotionLibrary.load(args.motions)
    cores = os.cpu_count() or 1
    load_before = load_average()
    warning = busy_warning(load_before, cores)
    if warning:
        print(warning, file=sys.stderr)
    rows = []
    for n in [int(x) for x in args.envs.split(",") if x]:
        base = dict(num_envs=n, init_fall_prob=0.0)
        one, many = _Timed(EnvConfig(num_threads=1, **base), lib), _Timed(EnvConfig(num_threads=cores, **base), lib)
        rates: dict[str, list[float]] = {"one": [], "many": [], "raw": []}
        try:  # alternate the three measurements so that drifts in machine speed hit all of them
            for _ in range(max(1, args.repeats)):
                rates["one"].append(one.rate(args.steps))
                rates["many"].append(many.rate(args.steps))
                rates["raw"].append(one.raw_rate(args.steps))
        finally:
            one.close()
            many.close()
        o, m, raw = (float(np.median(rates[k])) for k in ("one", "many", "raw"))
        rows.append({"envs": n, "raw_physics": round(raw, 1), "env_1thread": round(o, 1), "env_all_cores": round(m, 1),
                     "env_vs_raw": round(m / raw, 3), "env_1thread_vs_raw": round(o / raw, 3), "cores_speedup": round(m / o, 3),
                     "cores_speedup_per_repeat": [round(b / a, 3) for a, b in zip(rates["one"], rates["many"])]})
    pyb = None
    if args.pybullet_envs > 0:
        nb = args.pybullet_envs
        pb, mjt = (_Timed(EnvConfig(backend=b, num_envs=nb, num_threads=1, init_fall_prob=0.0), lib, warmup=2)
                   for b in ("pybullet", "mujoco"))
        try:
            rate, mj = pb.rate(max(5, args.steps // 3)), mjt.rate(args.steps)
        finally:
            pb.close()
            mjt.close()
        pyb = {"envs": nb, "pybullet_env": round(rate, 1), "mujoco_env_1thread": round(mj, 1), "mujoco_vs_pybullet": round(mj / rate, 2)}
    substeps = EnvConfig().substeps
    load_after = load_average()
    if load_before is not None:
        print(f"load average (1, 5, 15 min): {', '.join(map(str, load_before))} before, "
              f"{', '.join(map(str, load_after or []))} after (the bench itself adds up to {cores})")
    print(f"env steps per second ({substeps} physics steps each, {cores} cores); raw = mj_step alone, one thread")
    print(f"{'N':>5s} {'raw':>9s} {'env 1 thr':>10s} {'env all':>9s} {'env/raw':>8s} {'cores x':>8s}")
    for r in rows:
        print(f"{r['envs']:5d} {r['raw_physics']:9.1f} {r['env_1thread']:10.1f} {r['env_all_cores']:9.1f} {r['env_vs_raw']:8.2f} {r['cores_speedup']:8.2f}")
    if pyb:
        print(f"PyBullet, N={pyb['envs']}: {pyb['pybullet_env']:.1f} env steps/s vs MuJoCo (1 thread) {pyb['mujoco_env_1thread']:.1f} "
              f"({pyb['mujoco_vs_pybullet']:.1f}x)")
    at64 = next((r for r in rows if r["envs"] == 64), None)
    if at64:
        ok = at64["env_vs_raw"] >= 0.6 and at64["cores_speedup"] >= 1.6
        print(f"targets at N=64 (env >= 0.6x raw, cores >= 1.6x): {'met' if ok else 'NOT met'}"
              + (" (measured on a busy machine)" if warning else ""))
    if warning:  # repeated at the end, where the figures are read
        print(warning, file=sys.stderr)
    return {"bench": "sim", "cores": cores, "substeps": substeps, "rows": rows, "pybullet": pyb,
            "load_average": {"before": load_before, "after": load_after}, "busy": warning is not None}
