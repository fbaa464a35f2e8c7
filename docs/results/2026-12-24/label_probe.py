"""How well can a network predict a teacher fit's labels, and from what? (session 31)

Reads a fit's labelled data (RUN/teacher_fit.pt: every round's observations, windows, clip frames
and teacher actions), fits a fresh MLP (512-256, ELU, Adam 1e-3, STEPS minibatches of 512) on the
first 26 of 32 envs and prints the mean squared error on the last 6 envs (other trajectories), per
clip. Modes, one question each:

  inputs    the actor's information (observation + its latent's window) against more: the steps
            since that window began, or the teacher's current clip frame instead
  size      6, 13 and 26 training envs
  smooth    labels averaged over +-W steps along each trajectory before fitting (scored against the
            raw labels)
  residual  the labels against their residual from the clip's own targets one frame ahead
  steps     one fit, scored after 1k, 3k, 10k and 20k minibatches (does it overfit?)
  width     networks of 256-128, 512-256 (the actor's in llc_cpu.toml), 1024-512 and 1024-1024-512

ROUNDS (session 32) keeps the first ROUNDS rounds' labels only, so fits stopped at different
rounds compare on the same data.

    python docs/results/2026-12-24/label_probe.py MODE RUN LIB [STEPS [ROUNDS]]
"""
import json
import sys
from typing import Any

import numpy as np
import tomllib
import torch

from anyskill_cli.envs.interface import ENC_FRAMES
from anyskill_cli.humanoid import spec

HELD_OUT = 6


def fit(x: torch.Tensor, target: torch.Tensor, train: torch.Tensor, steps: int,
        on: tuple[int, ...] = (), score: Any = None, hidden: tuple[int, ...] = (512, 256)) -> torch.Tensor:
    """(N, D) predictions of an MLP (`hidden` ELU layers) fitted on rows `train` of (x, target);
    `score(k, pred)` after each step count in `on`."""
    torch.manual_seed(0)
    layers, width = [], x.shape[1]
    for h in hidden:
        layers += [torch.nn.Linear(width, h), torch.nn.ELU()]
        width = h
    net = torch.nn.Sequential(*layers, torch.nn.Linear(width, target.shape[1]))
    opt = torch.optim.Adam(net.parameters(), lr=1e-3)
    for k in range(1, steps + 1):
        b = train[torch.randint(len(train), (512,))]
        loss = ((net(x[b]) - target[b]) ** 2).mean()
        opt.zero_grad()
        loss.backward()
        opt.step()
        if k in on:
            with torch.no_grad():
                score(k, net(x))
    with torch.no_grad():
        return net(x)


def main() -> None:
    mode, run, lib = sys.argv[1:4]
    steps = int(sys.argv[4]) if len(sys.argv) > 4 else 3000
    torch.set_num_threads(1)
    d = torch.load(f"{run}/teacher_fit.pt", weights_only=False)["data"]
    T, E = d["frame"].shape
    if len(sys.argv) > 5:  # the first ROUNDS rounds, teacher_steps steps each
        with open(f"{run}/config.json") as f:
            T = min(T, json.load(f)["teacher_steps"] * int(sys.argv[5]))
        d = {k: v[:T] if v.shape[:2] == (len(d["frame"]), E) else v[:T * E] for k, v in d.items()}
    obs, clip, end, act = d["obs"], d["clip"], d["end"], d["act"]
    frame = d["frame"].reshape(-1)
    with open(f"{lib}/library.toml", "rb") as f:
        clips = tomllib.load(f)["clips"]
    K, longest = len(clips), max(c["frames"] for c in clips)
    env = torch.arange(E).repeat(T)
    test = env >= E - HELD_OUT
    train = torch.nonzero(~test).squeeze(1)
    obs = (obs - obs.mean(0)) / (obs.std(0) + 1e-6)
    onehot = torch.nn.functional.one_hot(clip, K).float()
    window = end.float()[:, None] / longest
    actor = torch.cat([obs, onehot, window], 1)
    print(f"{run}: {len(obs)} samples ({T} steps x {E} envs), {K} clips; label variance per clip: "
          + ", ".join(f"{c['name']} {act[clip == k].var(0).mean():.5f}" for k, c in enumerate(clips)))

    def report(name: str, pred: torch.Tensor, target: torch.Tensor, rows: torch.Tensor = train) -> None:
        err = ((pred - target) ** 2).mean(1)
        per = ", ".join(f"{c['name']} {err[test & (clip == k)].mean():.5f}" for k, c in enumerate(clips))
        print(f"{name:44s} train {err[rows].mean():.5f}, held out {err[test].mean():.5f} ({per})", flush=True)

    if mode == "inputs":
        since = (frame - (end - (ENC_FRAMES - 1))).float()[:, None] / 30.0
        for name, x in (("observation + window (the actor's)", actor),
                        ("+ steps since the window began", torch.cat([actor, since], 1)),
                        ("observation + current frame (the teacher's)", torch.cat([obs, onehot, frame.float()[:, None] / longest], 1))):
            report(name, fit(x, act, train, steps), act)
    elif mode == "size":
        for n in (6, 13, 26):
            rows = torch.nonzero(env < n).squeeze(1)
            report(f"{n} training envs ({len(rows)} samples)", fit(actor, act, rows, steps), act, rows)
    elif mode == "smooth":
        runs = d["run"]  # (T, E) steps since the env's window was drawn: 0 on a draw or a fall
        rounds = len([k for k in d.get("metrics", {}) if k.endswith("_mse")]) or 1
        start = (runs == 0) | (torch.arange(T)[:, None] % (T // rounds) == 0)
        seg = torch.cumsum(start.T.reshape(-1).long(), 0).reshape(E, T).T  # a stretch between draws, per env
        A = act.reshape(T, E, -1)
        for w in (0, 1, 2, 4, 8):
            total, count = torch.zeros_like(A), torch.zeros(T, E, 1)
            for s in range(-w, w + 1):
                lo, hi = max(0, -s), min(T, T - s)
                same = (seg[lo:hi] == seg[lo + s:hi + s]).float()[..., None]
                total[lo:hi] += A[lo + s:hi + s] * same
                count[lo:hi] += same
            target = (total / count).reshape(-1, A.shape[-1])
            gap = ((target - act) ** 2).mean(1)[clip == K - 1].mean()
            report(f"+-{w} steps (from the raw by {gap:.5f} on {clips[-1]['name']})", fit(actor, target, train, steps), act)
    elif mode == "residual":
        dofs = [np.load(f"{lib}/{c['file']}")["dof_pos"] for c in clips]
        ref = np.stack([dofs[c][min(f + 1, len(dofs[c]) - 1)] for c, f in zip(clip.tolist(), frame.tolist())])
        ref = torch.from_numpy(spec.pose_action(ref)).float()  # in action units, as the labels are
        res = act - ref
        print("variance per clip, the clip's targets and the residual: "
              + ", ".join(f"{c['name']} {ref[clip == k].var(0).mean():.5f} and {res[clip == k].var(0).mean():.5f}"
                          for k, c in enumerate(clips)))
        report("labels", fit(actor, act, train, steps), act)
        report("residual from the clip's targets", fit(actor, res, train, steps), res)
    elif mode == "steps":
        marks = (1000, 3000, 10000, 20000)
        fit(actor, act, train, marks[-1], marks, lambda k, pred: report(f"after {k} minibatches", pred, act))
    elif mode == "width":
        for hidden in ((256, 128), (512, 256), (1024, 512), (1024, 1024, 512)):
            report("-".join(map(str, hidden)), fit(actor, act, train, steps, hidden=hidden), act)
    else:
        raise SystemExit(f"mode {mode!r}: use inputs, size, smooth, residual, steps or width")


if __name__ == "__main__":
    main()
