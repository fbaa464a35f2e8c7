"""State projection (docs/method.md section 6): an MLP from the humanoid's state to the image feature
of its rendered frame, which replaces render + scorer while a high-level policy trains.

    inputs    what the network reads: pure functions of qpos and the camera eye (paper, heading, camera)
    dataset   (state, image feature) records in MCAP shards: schema, writer, streaming reader, split
    model     the network, its loss and the held-out measures
    scorer    `projection:RUN_DIR` as a scorer: features from states, texts by the scorer it was trained for

`anyskill collect-states` (stages/collect_states.py) makes the data, `anyskill finetune-projection`
(stages/finetune_projection.py) trains it, `anyskill train-hlc --reward-model projection:RUN_DIR` uses it.
"""

from __future__ import annotations


def load(spec: str, device: str = "cpu"):
    """The scorer named `projection:SPEC` (a finetune-projection run directory or checkpoint)."""
    from anyskill_cli.projection.scorer import load_projection

    return load_projection(spec, device)
