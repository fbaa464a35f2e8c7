# #12: what scoring after every low-level step gains over once per high-level step, at equal control
# steps, through projection:default (scoring is nearly free there, so only the reward signal differs).
# Two runs at a time, one thread each.
set -e
export MUJOCO_GL=egl
run() {  # seed every
  anyskill train-hlc --text "raise both arms above the head" --config pipelines/hlc_quick.toml \
    --set seed=$1 --set render_every_llc_step=$2 --set max_updates=300 --set max_minutes=0 \
    --set threads=1 --set physics_threads=1 --out runs/ab_every_s$1_$2 > runs/ab_every_s$1_$2.log 2>&1
}
for s in 0 1; do
  run $s true & run $s false & wait
done
