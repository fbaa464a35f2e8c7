"""A playable snapshot of a teacher fit stopped between rounds (session 34). Loads RUN/teacher_fit.pt
(the actor, encoder and normalisers as fitted after its last saved round) into the run's own
trainer and writes OUT/checkpoints/policy_fit.pt|json and OUT/checkpoints/latest.pt|json (a
policy snapshot, which play-llc and the probes load like any run's).

    python docs/results/2026-12-24/fit_export.py RUN OUT
"""
import sys
from pathlib import Path

import torch

from anyskill_cli.llc.setup import build_demo_table, make_llc_env
from anyskill_cli.llc.trainer import Trainer
from anyskill_cli.motion.library import MotionLibrary
from anyskill_cli.runs.checkpoint import FIT_STATE
from anyskill_cli.stages.train_llc import build_config, save_checkpoint


def main() -> None:
    run, out = sys.argv[1], Path(sys.argv[2])
    cfg = build_config(resume=run, overrides={"threads": 1, "env.num_threads": 1})
    lib = MotionLibrary.load(cfg.motions)
    env = make_llc_env(cfg, lib)
    trainer = Trainer(cfg, env, build_demo_table(lib, float(env.control_dt)), cfg.resolved_device())
    state = torch.load(f"{run}/{FIT_STATE}", map_location="cpu", weights_only=True)
    trainer.actor.load_state_dict(state["networks"]["actor"])
    trainer.encoder.load_state_dict(state["networks"]["encoder"])
    trainer.obs_norm.load_state_dict(state["normalizers"]["obs"])
    trainer.amp_norm.load_state_dict(state["normalizers"]["amp"])
    for name in ("policy_fit", "latest"):
        print(save_checkpoint(trainer, out, name, full=False))
    print(f"{run}: the fit after {int(state['rounds_done'])} rounds")
    env.close()


if __name__ == "__main__":
    main()
