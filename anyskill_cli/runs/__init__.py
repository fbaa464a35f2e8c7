"""Run directories, the shared training loop and self-describing checkpoints.

    rundir.py      the run folder: plan (refuse mixing runs), create, config/command/version files, metrics
    loop.py        `train_loop`: updates, metrics JSONL, curves, checkpoint cadence, max_minutes, Ctrl-C;
                   `TrainResult` with the summary every training command prints
    checkpoint.py  tensors (.pt, loaded with weights_only) + JSON description, one schema per kind
                   (llc, hlc, projection, reward_model)
    plots.py       learning-curve PNGs from metrics JSONL
"""
