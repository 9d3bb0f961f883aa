#!/usr/bin/env bash
# Regenerates models/fcnn_apollo.onnx (docs/models.md, "fcnn_apollo"): an FCNN trained the way
# the paper says Apollo's was, on 64-beam frames of vehicles seen mostly as L-shapes, never on
# 16-beam frames nor on the paper's route. Writes the four sets (datasets/fcnn_apollo_*.yaml),
# trains (resumable through WORK_DIR/apollo.pt), exports, chooses the post-processing on the
# val split only, then scores the held-out sets at 64 and at 16 beams with that choice.
# Usage: tools/regen_fcnn_apollo.sh [WORK_DIR] [STEPS1] [STEPS] [THREADS]
#   (needs python3-torch, python3-numpy; phase 1 to STEPS1 (1400), phase 2 to STEPS (2400);
#   THREADS default 1)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
work="${1:-$root/out/fcnn_apollo}"
steps1="${2:-1400}"
steps="${3:-2400}"
threads="${4:-1}"
bin="${LIDARBENCH:-$root/build/bin/lidarbench}"
py="${LB_PYTHON:-/usr/bin/python3}"
model="$root/models/fcnn_apollo.onnx"
mkdir -p "$work"
for set in train val eval eval16; do
  [ -d "$work/$set/training/velodyne" ] ||
    "$bin" dataset --config "$root/datasets/fcnn_apollo_$set.yaml" --out "$work/$set"
done
# Two phases (a budget of about 35 minutes on one core), resumed from one checkpoint: compact
# widths, 128-cell crops of the 672 grid (26.7 m), random mirrors, offset loss weight 2, half the
# crops around an object cell; phase 1 to STEPS1 with the rate decayed linearly 2e-3 -> 5e-5,
# phase 2 to STEPS at 5e-4 -> 2e-5. The frames are read through memory maps (25 MB each).
train=("$py" "$root/tools/train_fcnn.py" --data "$work/train" --variant compact --batch 4 \
  --crop 128 --seed 1 --threads "$threads" --mmap --checkpoint "$work/apollo.pt" --save-every 25 \
  --flip --offset-weight 2 --object-crops 0.5)
"${train[@]}" --steps "$steps1" --lr 2e-3 --lr-end 5e-5
"${train[@]}" --steps "$steps" --lr 5e-4 --lr-end 2e-5 --decay-from "$steps1" --onnx "$model"

# score SET OBJ CONF: the detector on a set; prints "f1 recall precision tp fn" (centre within
# 1 m; f1 = their harmonic mean).
score() {
  local out="$work/detect_$1_$2_$3"
  rm -rf "$out"
  "$bin" detect "$work/$1/training/velodyne" --out "$out" --detector fcnn \
    --param model="$model" --param grid=672 --param range_m=70 --param box=amodal \
    --param objectness_thresh="$2" --param confidence_thresh="$3" --param min_points=3 \
    --labels "$work/$1/training/label_2" --calib "$work/$1/training/calib" --camera-fov 0 \
    > "$out.log" 2>&1
  "$py" -c 'import json, sys
p = json.load(open(sys.argv[1]))["detectors"]["fcnn"]["exact"]["pr"]["centre_1m"]
r, q = p["recall"], p["precision"]
print("%.4f %.4f %.4f %d %d" % (2 * r * q / max(r + q, 1e-12), r, q, p["tp"], p["fn"]))' "$out/results.json"
}

# Post-processing chosen on val only: the best F1 at 1 m (ties: the higher recall, then the
# earlier pair) over objectness x confidence. (Not recall alone, as for fcnn_compact: a
# recall-only rule picks the lowest thresholds, which here pass dozens of false positives a
# frame, docs/models.md.)
best=""
best_key="-1 -1"
for obj in 0.5 0.7 0.9; do
  for conf in 0.1 0.5; do
    read -r f1 rec prec tp fn < <(score val "$obj" "$conf")
    echo "val objectness $obj confidence $conf: f1 $f1 recall $rec precision $prec ($tp of $((tp + fn)))"
    if "$py" -c 'import sys; a = sys.argv; sys.exit(0 if (float(a[1]), float(a[2])) > (float(a[3]), float(a[4])) else 1)' \
      "$f1" "$rec" $best_key; then
      best="$obj $conf"
      best_key="$f1 $rec"
    fi
  done
done
echo "chosen on val: objectness ${best% *} confidence ${best#* }"
for set in eval eval16; do
  read -r f1 rec prec tp fn < <(score "$set" ${best% *} ${best#* })
  echo "held-out $set: f1 $f1 recall $rec precision $prec ($tp of $((tp + fn))): $work/detect_${set}_${best% *}_${best#* }/results.json"
done
# The held-out vehicles by view: end-on (one face) against oblique (an L-shape).
for set in eval eval16; do
  echo "held-out $set by view:"
  "$py" "$root/tools/fcnn_views.py" "$work/$set" "$work/detect_${set}_${best% *}_${best#* }"
done
