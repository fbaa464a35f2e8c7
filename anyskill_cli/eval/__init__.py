"""Evaluation: metrics over recorded trajectories, CLIP_S helpers, evaluation suites and the
blinded human rating study (docs/method.md section 8).

Everything here is numpy and the standard library; rollouts and image-text scoring live in their
own modules beside these, so metrics can be computed on plain motion files without a simulator.
"""
