"""Does a less overfitted actor walk? (session 31) Loads a teacher fit stopped between rounds
(RUN/teacher_fit.pt), runs train-llc's own validation on its actor as fitted, then refits a freshly
initialised actor (the fit's encoder and normalisers kept, frozen) on the same labels for each
STEPS in turn and validates each.

    python docs/results/2026-12-24/refit_probe.py RUN STEPS [STEPS ...]
"""
import copy
import sys

import torch

from anyskill_cli.llc.fit import fit_actor
from anyskill_cli.llc.setup import build_demo_table, make_llc_env
from anyskill_cli.llc.trainer import Trainer
from anyskill_cli.motion.library import MotionLibrary
from anyskill_cli.runs.checkpoint import FIT_STATE
from anyskill_cli.stages.train_llc import _fit_validator, build_config


def main() -> None:
    run, counts = sys.argv[1], [int(s) for s in sys.argv[2:]]
    cfg = build_config(resume=run, overrides={"threads": 1, "env.num_threads": 1, "progress": True})
    torch.set_num_threads(1)
    lib = MotionLibrary.load(cfg.motions)
    env = make_llc_env(cfg, lib)
    trainer = Trainer(cfg, env, build_demo_table(lib, float(env.control_dt)), cfg.resolved_device())
    fresh = copy.deepcopy(trainer.actor.state_dict())
    state = torch.load(f"{run}/{FIT_STATE}", map_location="cpu", weights_only=True)
    trainer.actor.load_state_dict(state["networks"]["actor"])
    trainer.encoder.load_state_dict(state["networks"]["encoder"])
    trainer.obs_norm.load_state_dict(state["normalizers"]["obs"])
    trainer.amp_norm.load_state_dict(state["normalizers"]["amp"])
    done = int(state["rounds_done"])
    validate = _fit_validator(cfg, trainer, lib)
    print(f"{run}: the actor as fitted after {done} rounds", file=sys.stderr)
    validate(done - 1)
    d = state["data"]
    obs_n = trainer.obs_norm(d["obs"])
    for steps in counts:
        trainer.actor.load_state_dict(fresh)
        opt = torch.optim.Adam(trainer.actor.parameters(), lr=cfg.imitate_lr)
        losses, _ = fit_actor(trainer, opt, obs_n, d["clip"], d["end"], d["act"], steps, 512)
        print(f"{run}: a fresh actor, {steps} minibatches on the {len(obs_n)} labels (MSE of the last 50: "
              f"{sum(losses[-50:]) / len(losses[-50:]):.5f})", file=sys.stderr)
        validate(done - 1)
    env.close()


if __name__ == "__main__":
    main()
