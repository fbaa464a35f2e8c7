"""Session 37: train-hlc control steps/s on hlc_quick.toml (40 updates, the first not counted), with
the rollout on one torch thread ("new") or the code as it was before it ("old", the wrapper undone).

From the repository root:

    for i in 1 2 3; do python docs/results/2026-12-24/hlc_ab.py old; python docs/results/2026-12-24/hlc_ab.py new; done
"""
import json
import sys
import tempfile

from anyskill_cli.hlc import trainer as H
from anyskill_cli.stages.train_hlc import build_config, run

mode = sys.argv[1]
if mode == "old":  # the rollout without the wrapper that gives torch one thread
    H.HLCTrainer.rollout = H.HLCTrainer._rollout
tmp = tempfile.mkdtemp()
cfg = build_config("pipelines/hlc_quick.toml", {"texts": ["raise both arms above the head"], "max_updates": 40, "max_minutes": 30.0,
                                                "play": False, "progress": False, "out": tmp + "/o"})
res = run(cfg, argv=["ab"])
rows = [json.loads(x) for x in (res.run_dir / "metrics.jsonl").read_text().splitlines()][1:]
steps = sum(cfg.horizon * cfg.num_envs * cfg.llc_steps for _ in rows)
print(mode, round(steps / sum(r["time/update_s"] for r in rows), 1), {k: round(sum(r.get(k, 0) for r in rows), 2) for k in rows[0] if k.startswith("time/")})
