"""Session 39: timing two train-llc settings side by side in one process (gp_rows_ab.py, setting_ab.py).

`alternate(sides, rounds)`: `sides` maps a name to (trainer, config); the sides take turns update by
update (each trainer run under its config), so the machine's load falls on both alike, then each
side's minibatches alone (`_optimise` on one batch it prepared), again in turns. Prints the
medians and the old/new ratio of each, the first side being the old one.
"""
import statistics
import time


def alternate(sides: dict, rounds: int) -> None:
    for trainer, cfg in sides.values():
        trainer.cfg = cfg
        trainer.update()  # warm-up
    whole: dict[str, list[float]] = {name: [] for name in sides}
    for _ in range(rounds):
        for name, (trainer, cfg) in sides.items():
            trainer.cfg = cfg
            whole[name].append(trainer.update()["time/update_s"])
    batches = {}
    for name, (trainer, cfg) in sides.items():
        trainer.cfg = cfg
        ro, metrics = trainer.rollout()
        with trainer._one_cast():
            batches[name] = trainer._prepare(ro, metrics)
    mini: dict[str, list[float]] = {name: [] for name in sides}
    for _ in range(rounds):
        for name, (trainer, cfg) in sides.items():
            trainer.cfg = cfg
            t0 = time.perf_counter()
            trainer._optimise(batches[name])
            mini[name].append(time.perf_counter() - t0)
    a, b = sides
    for label, times in (("whole update", whole), ("minibatches", mini)):
        ratios = [x / y for x, y in zip(times[a], times[b])]
        print(f"{label}: {a} {statistics.median(times[a]):.3f} s -> {b} {statistics.median(times[b]):.3f} s, "
              f"{statistics.median(times[a]) / statistics.median(times[b]):.2f}x; pairs {min(ratios):.2f}-{max(ratios):.2f}")
