"""Session 17 probe: the balance teacher (teacher_kh 5) on 32 bodies from standing for 10 s, drawing a
random window of the shipped controller's library every N steps without a reset; with a blend of B
steps, its targets first move from the body's joint angles to the new window's first frame
(smoothstep; the clip frame waits), and the hold starts after it. The blend was tried in the fit
(session 17, not kept).
    python docs/results/2026-12-18/teacher_switch_probe.py [B,...]"""
import sys, numpy as np, torch
from anyskill_cli.llc.setup import build_demo_table, make_play_env
from anyskill_cli.llc.policy import FrozenLLC, resolve_llc
from anyskill_cli.motion.library import MotionLibrary
from anyskill_cli.humanoid import spec
from anyskill_cli.llc import balance, teacher
llc = FrozenLLC.load(resolve_llc("default")); lib = MotionLibrary.load(llc.motions)
n = 32
Bs = [int(b) for b in sys.argv[1].split(",")] if len(sys.argv) > 1 else [0, 10, 20, 30]
for every in (15, 30, 60):
  for B in Bs:
    env = make_play_env(llc.config, lib, n, 300, seed=0, num_threads=1)
    table = build_demo_table(lib, float(env.control_dt))
    src = teacher.Sources(table, lib, n, float(env.control_dt), torch.Generator().manual_seed(0), np.random.default_rng(0), (every + B, every + B + 1))
    env.reset(); ids = np.arange(n); src.draw(ids)
    left = np.full(n, B); q0 = env.qpos()[:, 7:].copy(); h0 = env.body_states.body_pos[:, 0, 2].copy()
    gains = balance.BalanceGains(kh=5.0); fell = np.zeros(n, bool)
    for t in range(300):
        pose, ref = src.targets(); st = env.body_states
        if B:
            s = np.clip(1 - left / B, 0, 1); s = s * s * (3 - 2 * s)
            bl = left > 0
            pose = np.where(bl[:, None], q0 + (pose - q0) * s[:, None], pose)
            ref = np.where(bl, h0 + (ref - h0) * s, ref)
        pose = balance.height_targets(pose, st.body_pos[:, 0, 2], ref, gains.kh)
        fell |= env.step(spec.pose_action(balance.balance_targets(pose, st, gains)))[3]["fallen"]
        blending = left > 0
        drawn = src.advance()
        src.frame[blending] -= 1; left[blending] -= 1
        if len(drawn):
            src.draw(drawn); left[drawn] = B
            q0[drawn] = env.qpos()[drawn, 7:]; h0[drawn] = env.body_states.body_pos[drawn, 0, 2]
    env.close()
    print(f"teacher, random window every {every} (+blend {B}): {int(fell.sum())}/{n} fell", flush=True)
