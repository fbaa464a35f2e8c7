"""Session 25 probe: train-llc with the sampling teacher's random plan offsets drawn from a stream
seeded by each env's clip frame (its demo-table row) and the search round, so that two bodies on
the same frame choose among the same plans (common random numbers), instead of one stream for all.
    python docs/results/2026-12-23/crn_fit.py TRAIN-LLC-ARGS..."""
import sys

import numpy as np

from anyskill_cli.cli import main
from anyskill_cli.llc import mpc

plain = mpc.SamplingTeacher._chunk


class FrameStreams:
    """Stands in for the teacher's generator in one _chunk call: standard_normal((k, s, 1, 28))
    gives env i the draws of a generator seeded by (its row, the call's round)."""

    def __init__(self, rows):
        self.rows, self.round = rows, 0

    def standard_normal(self, shape):
        k = shape[0]
        out = np.stack([np.random.default_rng((int(self.rows[i]), self.round)).standard_normal(shape[1:]) for i in range(k)])
        self.round += 1
        return out


def chunk(self, ids, qpos, qvel, ref, rows):
    if rows is None:
        return plain(self, ids, qpos, qvel, ref, rows)
    saved, self.rng = self.rng, FrameStreams(rows[:, 0])
    try:
        return plain(self, ids, qpos, qvel, ref, rows)
    finally:
        self.rng = saved


mpc.SamplingTeacher._chunk = chunk
sys.exit(main(sys.argv[1:]))
