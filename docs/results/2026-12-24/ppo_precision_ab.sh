#!/usr/bin/env bash
# ppo_precision_ab.sh: PPO after llc_cpu.toml's teacher fit on the four standing clips, fp32 against bf16
# (session 33). The fit (fp32, seed 1, one update) is made once:
#   anyskill retarget motions/default/{idle,raise_arms,squat,wave}.bvh --out runs/lib4
#   anyskill train-llc --motions runs/lib4 --config pipelines/llc_cpu.toml --set seed=1 --set max_updates=1 \
#       --set threads=1 --set env.num_threads=1 --set precision=fp32 --out runs/fit4_s1
# then both precisions go on from it side by side (one thread each) to UPDATES updates and are played.
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)"; export MUJOCO_GL=egl
run() { anyskill train-llc --resume runs/fit4_s1 --out runs/ppo4_$1 --overwrite --set precision=$1 \
  --set max_updates=${UPDATES:-150} --set progress=false > runs/ppo4_$1.log 2>&1; }
run fp32 & run bf16 & wait
play() { anyskill play-llc runs/ppo4_$1 --motions runs/lib4 --latent $2 --envs-per-clip 8 --out runs/ppo4_$1/play_$2 \
  > runs/ppo4_$1.play_$2.log 2>&1; }
for k in spread track; do play fp32 $k & play bf16 $k & wait; done
