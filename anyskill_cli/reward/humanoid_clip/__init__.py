"""`humanoid-clip`: an offline image-text reward model trained by the toolkit on renders of its own humanoid.

    captioner   rule-based captions from body geometry (CAPTIONER_VERSION)
    poses       canonical poses and the procedural pose sampler (balance, self-collision filters)
    dataset     the MCAP frame dataset (schema, writer, streaming reader)
    make_data   `anyskill reward-model make-data`
    model       the towers: frozen MiniLM sentence encoder + linear projection, a small CNN
    train       `anyskill reward-model train`
    evaluate    `anyskill reward-model eval` and `score`
    scorer      the `Scorer` of `anyskill_cli.reward.base` (`load("default" | RUN_DIR, device)`)
"""

from __future__ import annotations


def load(spec: str, device: str = "cpu"):
    """The scorer named `humanoid-clip:SPEC`: "default" (the shipped model) or a train run / checkpoint."""
    from anyskill_cli.reward.humanoid_clip.scorer import load_scorer

    return load_scorer(spec, device)
