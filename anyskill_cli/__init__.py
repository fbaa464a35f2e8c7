"""anyskill: open-vocabulary physical skills for a simulated humanoid (AnySkill, CVPR 2024).

The package is both the CLI (`anyskill ...`) and the library the commands call. Importing it is
cheap: heavy dependencies (torch, mujoco, pybullet) are imported inside the functions that need them.
"""

__version__ = "0.1.0"
