"""Session 18 probe (docs/results/2026-12-22): the balance teacher (teacher_kh 5) from standing, 32
bodies for 10 s, drawing a random window of the shipped library every N steps without a reset. With
DELTA > 0 it approaches each new window first, by the body's state alone (no timer): the clip frame
waits at the window's first frame until every joint is within ARRIVE rad of it, and meanwhile the PD
targets are the body's joint angles moved at most DELTA rad toward that frame (with 'h': no height
feedback while approaching).
    python docs/results/2026-12-22/approach_probe.py DELTA ARRIVE [h]"""
import sys, numpy as np, torch
from anyskill_cli.llc.setup import build_demo_table, make_play_env
from anyskill_cli.llc.policy import FrozenLLC, resolve_llc
from anyskill_cli.motion.library import MotionLibrary
from anyskill_cli.humanoid import spec
from anyskill_cli.llc import balance, teacher
torch.set_num_threads(1)
llc = FrozenLLC.load(resolve_llc("default")); lib = MotionLibrary.load(llc.motions)
n = 32
delta, arrive = float(sys.argv[1]), float(sys.argv[2]); noh = len(sys.argv) > 3
for every in (15, 30, 60):
    env = make_play_env(llc.config, lib, n, 300, seed=0, num_threads=1)
    table = build_demo_table(lib, float(env.control_dt))
    src = teacher.Sources(table, lib, n, float(env.control_dt), torch.Generator().manual_seed(0), np.random.default_rng(0), (every, every + 1))
    env.reset(); ids = np.arange(n); src.draw(ids)
    gains = balance.BalanceGains(kh=5.0); fell = np.zeros(n, bool)
    approaching = np.ones(n, bool) if delta > 0 else np.zeros(n, bool)
    waits = []
    wait = np.zeros(n, int)
    for t in range(300):
        pose, ref = src.targets(); st = env.body_states
        q = env.qpos()[:, 7:]
        if delta > 0:
            # the frame the teacher waits at is the current one (targets() gives frame+1; use it)
            err = pose - q
            far = np.abs(err).max(1) > arrive
            approaching &= far
            pose = np.where(approaching[:, None], q + np.clip(err, -delta, delta), pose)
            if noh: ref = np.where(approaching, 0.0, ref)
        pose = balance.height_targets(pose, st.body_pos[:, 0, 2], ref, gains.kh)
        fell |= env.step(spec.pose_action(balance.balance_targets(pose, st, gains)))[3]["fallen"]
        wait[approaching] += 1
        drawn = src.advance()
        src.frame[approaching] -= 1; src.left[approaching] += 1
        if len(drawn):
            waits.extend(wait[drawn].tolist()); wait[drawn] = 0
            src.draw(drawn); approaching[drawn] = delta > 0
    env.close()
    w = np.array(waits) if waits else np.zeros(1)
    print(f"delta {delta} arrive {arrive}: every {every}: {int(fell.sum())}/{n} fell; approach steps median {np.median(w):.0f} p90 {np.percentile(w,90):.0f}", flush=True)
