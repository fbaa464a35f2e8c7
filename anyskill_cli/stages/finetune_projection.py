"""The finetune-projection stage: (state, image feature) records -> a state projection
(docs/method.md section 6).

`run(cfg)` opens every DATA argument and checks, before any work, that all were recorded with one
scorer and one camera (and the ones `--reward-model` or `--init` ask for); splits the groups
(clips, rollouts) into training and held-out ones; sets the input normaliser from the training
records (unless fine-tuning from `--init`); then trains by Adam on squared error plus a cosine term
through `runs.loop.train_loop` (metrics JSONL, curves, checkpoints of kind `projection`, Ctrl-C,
`--resume`). Records stream from the shards through a shuffle buffer, so the data may be larger
than memory; the order of epoch e is a function of (seed, e), and a resumed run skips what it had
consumed. The held-out groups are measured before training, every `eval_every` updates and at the
end (`HeldOut`: cosine, MSE, within-batch top-1 retrieval, and the correlation of predicted with
true similarity to each text of a prompt set), beside a baseline that predicts the mean training
feature; RUN/heldout.json holds the three.
"""

from __future__ import annotations

import dataclasses
import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterator

from anyskill_cli.config import field
from anyskill_cli.errors import AnyskillError
from anyskill_cli.reward.base import same_image_features, scorer_record

PANELS = ("loss/total", "loss/squared_error", "train/cosine", "heldout/cosine", "heldout/mse", "heldout/top1",
          "heldout/sim_corr", "time/samples_per_s")
SUMMARY_KEYS = ("loss/total", "train/cosine")
DEFAULT_HIDDEN = {"paper": [512], "heading": [512, 512], "camera": [512, 512]}


@dataclass
class FinetuneProjectionConfig:
    data: list[str] = field([], "dataset folders from `anyskill collect-states` (or their .mcap shards)")
    out: str = field("", "run directory (default runs/finetune_projection/<time>)")
    resume: str = field("", "run directory or checkpoint to continue from")
    overwrite: bool = field(False, "replace the run already in --out")
    init: str = field("", "projection run or checkpoint to fine-tune from (its input, layers and normaliser)")
    arch: str = field("", "network input: camera (the default: pose in the camera's viewing frame) | heading | "
                      "paper (15 world body positions, as the published 45 -> 512 -> 512)")
    hidden: list[int] = field([], "hidden layer widths (empty: [512] for paper, [512, 512] otherwise)")
    reward_model: str = field("", "scorer the projection is for (empty: the data's); data of another is refused")
    clip_weights: str = field("", "OpenCLIP weights file, when the data's scorer is openclip:...")
    val_share: float = field(0.2, "share of groups (clips, rollouts) held out for validation, not frames")
    val_groups: list[str] = field([], "held-out groups by name (instead of val_share), e.g. lib/wave")
    batch_size: int = field(256, "records per update")
    lr: float = field(1e-3, "Adam learning rate (the published checkpoint: 1e-5)")
    weight_decay: float = field(0.0, "Adam weight decay")
    cos_weight: float = field(1.0, "weight of (1 - cosine) beside the squared error")
    max_updates: int = field(2000, "optimizer steps")
    max_minutes: float = field(0.0, "stop (resumable) after this many minutes; 0: no limit")
    shuffle_buffer: int = field(20000, "records held for the streaming shuffle (memory bound)")
    norm_records: int = field(100000, "training records the input normaliser is set from")
    eval_every: int = field(250, "measure the held-out groups every this many updates")
    eval_records: int = field(5000, "held-out records measured during training (0: all); the final one reads all")
    retrieval_batch: int = field(64, "batch size of the within-batch top-1 retrieval")
    prompts: str = field("", "prompt file whose texts the similarity correlation uses (default prompts/eval.yaml; "
                         "none: skip it, and the scorer's text tower)")
    seed: int = field(0, "random seed (initialisation, shuffling, split)")
    threads: int = field(0, "torch CPU threads (0: torch's default)")
    device: str = field("cpu", "cpu | cuda")
    log_every: int = field(50, "write a metrics line every this many updates")
    plot_every: int = field(250, "refresh the learning-curve PNG every this many updates")
    checkpoint_every: int = field(500, "save a resumable checkpoint every this many updates")
    progress: bool = field(True, "show a progress bar")

    def validate(self) -> None:
        from anyskill_cli.projection.inputs import ARCHS

        def need(ok: bool, msg: str) -> None:
            if not ok:
                raise AnyskillError(f"finetune-projection: {msg}")

        need(bool(self.data) or bool(self.resume), "give DATA..., dataset folders from `anyskill collect-states`")
        need(self.arch in ("",) + tuple(ARCHS), f"arch must be one of {', '.join(ARCHS)}, got {self.arch!r}")
        need(0.0 <= self.val_share < 1.0, "val_share must be in [0, 1)")
        need(self.batch_size >= 2 and self.lr > 0 and self.max_updates >= 0, "batch_size >= 2, lr > 0, max_updates >= 0")
        need(self.shuffle_buffer >= 1 and self.retrieval_batch >= 2 and self.eval_every >= 1, "shuffle_buffer >= 1, "
             "retrieval_batch >= 2, eval_every >= 1")
        need(all(h >= 1 for h in self.hidden), "hidden widths must be at least 1")


@dataclass
class Split:
    datasets: list[Any]
    heldout: set[str]
    train_records: int
    heldout_records: int

    def shards(self) -> list[Path]:
        return [s for d in self.datasets for s in d.shards]


def build_config(config: str | None = None, overrides: dict[str, Any] | None = None,
                 resume: str = "") -> FinetuneProjectionConfig:
    """defaults < `config` TOML < overrides; with `resume`, the run's saved config < overrides."""
    from anyskill_cli.config import load_config, refuse_shape_changes
    from anyskill_cli.runs.checkpoint import resolve

    overrides = dict(overrides or {})
    if resume:
        if config:
            raise AnyskillError("--resume uses the run's saved config; change settings with --set instead of --config")
        saved = json.loads(resolve(resume, "projection").with_suffix(".json").read_text())["config"]
        known = {f.name for f in dataclasses.fields(FinetuneProjectionConfig)}
        cfg = load_config(FinetuneProjectionConfig, None,
                          {**{k: v for k, v in saved.items() if k in known}, **overrides, "resume": resume})
        refuse_shape_changes(cfg, saved, ("arch", "hidden"))
        return cfg
    return load_config(FinetuneProjectionConfig, config, overrides)


def _prompt_texts(cfg: FinetuneProjectionConfig) -> list[str]:
    from anyskill_cli.paths import data_dir
    from anyskill_cli.prompts.format import read_prompts

    if cfg.prompts == "none":
        return []
    path = Path(cfg.prompts) if cfg.prompts else data_dir("prompts") / "eval.yaml"
    if not path.is_file():
        raise AnyskillError(f"--prompts {path}: file not found; pass a prompt file (prompts/*.yaml)")
    return [p.text for p in read_prompts(path)]


def open_data(cfg: FinetuneProjectionConfig, damage: Any, scorer: dict | None, camera: dict | None,
              wanted_by: str) -> tuple[Split, dict[str, Any], dict[str, Any]]:
    """The datasets, their one scorer and camera (checked), and the split by group."""
    from anyskill_cli.projection.dataset import check_compatible, open_dataset, split_groups

    datasets = [open_dataset(p, damage) for p in cfg.data]
    scorer, camera = check_compatible(datasets, scorer, camera, wanted_by)
    groups: dict[str, int] = {}
    for d in datasets:
        for g, n in d.groups.items():
            groups[g] = groups.get(g, 0) + n
    held = split_groups(list(groups), cfg.val_share, cfg.seed, cfg.val_groups)
    n_held = sum(n for g, n in groups.items() if g in held)
    split = Split(datasets, held, sum(groups.values()) - n_held, n_held)
    if split.train_records == 0:
        raise AnyskillError(f"{datasets[0].where}: no training records left after holding out {sorted(held)}; "
                            "lower val_share or collect more clips")
    if cfg.val_share > 0 and not held and not cfg.val_groups:
        print(f"finetune-projection: warning: {len(groups)} group(s) only, so nothing is held out; the held-out "
              "measures are skipped (collect more clips or rollouts)", file=sys.stderr)
    return split, scorer, camera


class ProjectionTrainer:
    """One update: the next `batch_size` training records, one Adam step on `projection_loss`."""

    def __init__(self, cfg: FinetuneProjectionConfig, net: Any, split: Split, damage: Any, text_feat: Any):
        import torch

        self.cfg, self.net, self.split, self.damage, self.text_feat = cfg, net, split, damage, text_feat
        self.device = cfg.device
        self.opt = torch.optim.Adam(net.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
        self.counters = {"update": 0, "steps": 0, "epoch": 0, "epoch_records": 0, "seconds": 0.0}
        self.steps_per_update = cfg.batch_size
        self._stream: Iterator | None = None
        self.last_heldout: dict[str, float] = {}
        self.mean_feature: Any = None  # (D,) mean training feature: the baseline, saved with the checkpoints

    # ------------------------------------------------------------ data

    def _epoch(self, epoch: int) -> Iterator[Any]:
        import numpy as np

        from anyskill_cli.projection.dataset import iter_records, shuffled

        rng = np.random.default_rng([self.cfg.seed, epoch])
        shards = self.split.shards()
        order = [shards[i] for i in rng.permutation(len(shards))]
        held = self.split.heldout
        return shuffled(iter_records(order, self.damage, lambda r: r.group not in held), self.cfg.shuffle_buffer, rng)

    def _records(self) -> Iterator[tuple[int, int, Any]]:
        """(epoch, position in the epoch, record) from the counters' place on, for ever."""
        e, skip = self.counters["epoch"], self.counters["epoch_records"]
        while True:
            seen = 0
            for pos, r in enumerate(self._epoch(e)):
                seen += 1
                if pos >= skip:
                    yield e, pos, r
            if seen == 0:
                raise AnyskillError(f"{self.split.datasets[0].where}: no training record could be read (every chunk "
                                    "damaged?); collect the data again")
            e, skip = e + 1, 0

    def next_batch(self) -> Any:
        from anyskill_cli.projection.dataset import stack

        if self._stream is None:
            self._stream = self._records()
        rows = []
        for e, pos, r in self._stream:
            rows.append(r)
            if len(rows) == self.cfg.batch_size:
                break
        self.counters["epoch"], self.counters["epoch_records"] = e, pos + 1
        return stack(rows)

    def inputs(self, batch: Any) -> Any:
        import torch

        from anyskill_cli.projection.inputs import state_inputs

        return torch.from_numpy(state_inputs(self.net.arch["input"], batch.qpos, batch.eye)).to(self.device)

    # ------------------------------------------------------------ updates

    def update(self) -> dict[str, float]:
        import torch

        from anyskill_cli.projection.model import projection_loss

        t0 = time.perf_counter()
        b = self.next_batch()
        x, y = self.inputs(b), torch.from_numpy(b.feature).to(self.device)
        self.net.train()
        loss, m = projection_loss(self.net(x), y, self.cfg.cos_weight)
        self.opt.zero_grad(set_to_none=True)
        loss.backward()
        self.opt.step()
        self.counters["update"] += 1
        self.counters["steps"] += len(b.feature)
        dt = time.perf_counter() - t0
        self.counters["seconds"] += dt
        m.update({"update": self.counters["update"], "steps": self.counters["steps"], "epoch": self.counters["epoch"],
                  "time/samples_per_s": len(b.feature) / max(dt, 1e-9)})
        u = self.counters["update"]
        if self.split.heldout and (u % self.cfg.eval_every == 0 or u == self.cfg.max_updates):
            self.last_heldout = self.evaluate(self.cfg.eval_records)
            m.update({f"heldout/{k}": v for k, v in self.last_heldout.items()})
        return m

    def evaluate(self, limit: int = 0, constant: Any = None) -> dict[str, float]:
        """The held-out measures over (at most `limit`, 0: all) held-out records, in a fixed shuffled order;
        with `constant` (D,), those of predicting it for every state (a baseline)."""
        import numpy as np
        import torch

        from anyskill_cli.projection.dataset import batches, iter_records, shuffled
        from anyskill_cli.projection.model import HeldOut

        held = self.split.heldout
        rng = np.random.default_rng([self.cfg.seed, 1 << 20])
        recs = shuffled(iter_records(self.split.shards(), self.damage, lambda r: r.group in held),
                        self.cfg.shuffle_buffer, rng)
        acc = HeldOut(self.text_feat, self.cfg.retrieval_batch)
        self.net.eval()
        seen = 0
        with torch.no_grad():
            for b in batches(recs, self.cfg.retrieval_batch * 16):
                if limit and seen >= limit:
                    break
                pred = constant.expand(len(b.feature), -1) if constant is not None else self.net(self.inputs(b)).cpu()
                acc.add(pred, torch.from_numpy(b.feature))
                seen += len(b.feature)
        return acc.result()

    # ------------------------------------------------------------ state

    def state_dict(self, full: bool) -> dict[str, Any]:
        import torch

        state: dict[str, Any] = {"networks": {"projection": self.net.state_dict()}, "mean_feature": self.mean_feature}
        if full:
            state.update(optimizer=self.opt.state_dict(), rng={"torch": torch.get_rng_state()},
                         counters=dict(self.counters))
        return state

    def load_state_dict(self, state: dict[str, Any]) -> None:
        import torch

        self.net.load_state_dict(state["networks"]["projection"])
        self.opt.load_state_dict(state["optimizer"])
        torch.set_rng_state(state["rng"]["torch"])
        self.counters.update(state["counters"])
        self.mean_feature = state.get("mean_feature")


def training_statistics(split: Split, damage: Any, limit: int, arch_input: str, norm: Any = None) -> Any:
    """The mean training feature (D,) over up to `limit` training records (the baseline), folding
    their inputs into `norm` (the network's input normaliser) when given."""
    import torch

    from anyskill_cli.projection.dataset import batches, iter_records
    from anyskill_cli.projection.inputs import state_inputs

    held = split.heldout
    total, n = None, 0
    for b in batches(iter_records(split.shards(), damage, lambda r: r.group not in held), 4096):
        if norm is not None:
            norm.update(torch.from_numpy(state_inputs(arch_input, b.qpos, b.eye)))
        f = torch.from_numpy(b.feature).double().sum(0)
        total = f if total is None else total + f
        n += len(b.feature)
        if n >= limit:
            break
    return (total / max(n, 1)).float()


def format_heldout(m: dict[str, float]) -> str:
    return (f"cosine {m['cosine']:.3f}, MSE {m['mse']:.2e}, top-1 {m['top1']:.2f} (chance {m['top1_chance']:.2f}), "
            f"similarity correlation {m['sim_corr']:.3f}")


def save_checkpoint(trainer: ProjectionTrainer, run_dir: Path, name: str, full: bool, made_with: dict[str, Any]) -> Path:
    from anyskill_cli.runs import checkpoint
    from anyskill_cli.runs.rundir import code_version

    meta = {"kind": "resumable" if full else "projection", "arch": trainer.net.arch, **made_with,
            "config": dataclasses.asdict(trainer.cfg), "counters": dict(trainer.counters), "code_version": code_version(),
            "heldout": trainer.last_heldout}
    return checkpoint.save(run_dir / "checkpoints" / name, trainer.state_dict(full), meta, "projection")


def _init_from(cfg: FinetuneProjectionConfig) -> tuple[dict[str, Any], dict[str, Any]]:
    from anyskill_cli.runs import checkpoint

    try:
        return checkpoint.load(cfg.init, "projection")
    except AnyskillError as exc:
        raise AnyskillError(f"--init: {exc}") from None


def run(cfg: FinetuneProjectionConfig, argv: list[str] | None = None) -> Any:
    import torch

    from anyskill_cli.projection.dataset import DamageLog
    from anyskill_cli.projection.inputs import ARCHS, DEFAULT_ARCH
    from anyskill_cli.projection.model import ProjectionNet
    from anyskill_cli.runs import checkpoint, rundir
    from anyskill_cli.runs.loop import LoopSettings, TrainResult, train_loop

    cfg.validate()
    if cfg.threads > 0:
        torch.set_num_threads(cfg.threads)
    torch.manual_seed(cfg.seed)
    damage = DamageLog()
    resume_state = resume_meta = resume_dir = None
    if cfg.resume:
        resume_state, resume_meta = checkpoint.load(cfg.resume, "projection")
        resume_dir = checkpoint.resolve(cfg.resume, "projection").parent.parent
    run_dir = rundir.plan(cfg.out, resume_dir, cfg.overwrite, "runs/finetune_projection")
    init_state = init_meta = None
    if cfg.init and resume_meta is None:
        init_state, init_meta = _init_from(cfg)
    source = resume_meta or init_meta
    want_scorer = dict(source["scorer"]) if source else None
    wanted_by = (f"--resume {cfg.resume}" if resume_meta else f"--init {cfg.init}") if source else ""
    if cfg.reward_model and want_scorer and want_scorer["name"] != cfg.reward_model:
        raise AnyskillError(f"--reward-model {cfg.reward_model}: {wanted_by} is a projection for {want_scorer['name']}; "
                            "a projection is trained for one scorer")
    split, scorer_info, camera = open_data(cfg, damage, want_scorer, source["camera"] if source else None, wanted_by)
    if cfg.reward_model and scorer_info["name"] != cfg.reward_model:
        raise AnyskillError(f"{split.datasets[0].where}: recorded with the scorer {scorer_info['name']}, but "
                            f"--reward-model asks for {cfg.reward_model}; collect the data with that scorer")
    # The scorer itself: its text features for the similarity correlation, and a check of its version.
    from anyskill_cli.hlc.config import TrainHLCConfig
    from anyskill_cli.stages.train_hlc import load_reward_model

    scorer = load_reward_model(TrainHLCConfig(reward_model=scorer_info["name"], clip_weights=cfg.clip_weights), cfg.device)
    if not same_image_features(scorer_info, scorer_record(scorer)):
        raise AnyskillError(f"{split.datasets[0].where}: recorded with {scorer_info['name']} version "
                            f"{scorer_info['version']}, but that scorer is version {scorer.version} here; collect the "
                            "data again with it, or load the weights it was recorded with")
    if scorer.is_random:
        print(f"finetune-projection: {scorer.name} has RANDOM weights (tests and benchmarks only)", file=sys.stderr)
    texts = _prompt_texts(cfg)
    text_feat = scorer.encode_texts(texts).float() if texts else None
    if source:
        arch = dict(source["arch"])
        for key, value in (("arch", cfg.arch), ("hidden", cfg.hidden)):
            have = arch["input"] if key == "arch" else arch["hidden"]
            if value and value != have:
                raise AnyskillError(f"--{key} {value}: {wanted_by} has {key} {have}; its network is continued as it is")
    else:
        name = cfg.arch or DEFAULT_ARCH
        arch = {"input": name, "in_dim": ARCHS[name], "hidden": cfg.hidden or DEFAULT_HIDDEN[name],
                "out_dim": int(scorer_info["feature_dim"])}
    net = ProjectionNet(arch).to(cfg.device)
    trainer = ProjectionTrainer(cfg, net, split, damage, text_feat)
    if resume_state is not None:
        trainer.load_state_dict(resume_state)
    elif init_state is not None:
        net.load_state_dict(init_state["networks"]["projection"])  # its input normaliser too
    if trainer.mean_feature is None:  # a new network also takes its input normaliser from the data
        fresh = resume_state is None and init_state is None
        trainer.mean_feature = training_statistics(split, damage, cfg.norm_records, arch["input"],
                                                   net.norm if fresh else None)
    made_with = {"scorer": scorer_info, "camera": camera,
                 "data": {"paths": [str(Path(d.path).resolve()) for d in split.datasets], "train_records": split.train_records,
                          "heldout_records": split.heldout_records, "heldout_groups": sorted(split.heldout)},
                 "init": str(cfg.init) if cfg.init else ""}
    initial = trainer.evaluate(0) if split.heldout and trainer.counters["update"] == 0 else {}
    rundir.create(run_dir, cfg.overwrite, resume_dir is not None and run_dir.resolve() == Path(resume_dir).resolve())
    rundir.write_run_files(run_dir, dataclasses.asdict(cfg), argv, cfg.seed)
    save = lambda name, full: save_checkpoint(trainer, run_dir, name, full, made_with)  # noqa: E731
    outcome = train_loop("finetune-projection", trainer, run_dir, LoopSettings.from_config(cfg), save, PANELS,
                         lambda m: f"upd {trainer.counters['update']} cos {m.get('train/cosine', 0):.3f}")
    extra: dict[str, Any] = {"scorer": scorer.name + (" (RANDOM weights: test only)" if scorer.is_random else "")}
    if split.heldout:
        final = trainer.evaluate(0)
        trainer.last_heldout = final
        report = {"heldout": final, "initial": initial, "mean_feature_baseline": trainer.evaluate(0, trainer.mean_feature),
                  "heldout_groups": sorted(split.heldout), "train_records": split.train_records,
                  "damaged_chunks": damage.count, "damaged_files": damage.files(), "scorer": scorer_info,
                  "update": trainer.counters["update"]}
        (run_dir / "heldout.json").write_text(json.dumps(report, indent=1) + "\n")
        save("latest", True)  # with the final held-out measures in its description
        extra["held-out"] = f"{format_heldout(final)} ({int(final['records'])} records of {len(split.heldout)} groups)"
        extra["mean baseline"] = format_heldout(report["mean_feature_baseline"])
        extra["report"] = str(run_dir / "heldout.json")
    if damage.count:
        extra["damaged"] = f"{damage.count} MCAP chunk(s) skipped in {', '.join(damage.files())}"
    return TrainResult("finetune-projection", run_dir, outcome.checkpoint, run_dir / "metrics.jsonl",
                       run_dir / "learning_curves.png", trainer.counters["update"], trainer.counters["steps"],
                       outcome.seconds, outcome.interrupted, True, outcome.last, outcome.time_limited,
                       SUMMARY_KEYS, extra, step_unit="records")
