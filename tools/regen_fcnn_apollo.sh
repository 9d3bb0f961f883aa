#!/usr/bin/env bash
# Regenerates models/fcnn_apollo.onnx (docs/models.md, "fcnn_apollo"): an FCNN trained the way
# the paper says Apollo's was, on 64-beam frames of vehicles seen mostly as L-shapes, never on
# 16-beam frames nor on the paper's route. Writes the four sets (datasets/fcnn_apollo_*.yaml),
# trains (resumable through WORK_DIR/apollo.pt, apollo16.pt for vlp16), exports, chooses the post-processing on the
# val split only, then scores the held-out sets at 64 and at 16 beams with that choice.
# SENSOR=vlp16 trains its 16-beam counterpart, models/fcnn_apollo16.onnx (docs/models.md,
# "fcnn_apollo16"; the training-domain study, docs/paper.md): the same recipe, traffic and data
# config, the train and val sets derived from datasets/fcnn_apollo_{train,val}.yaml with only
# `lidar.model` changed; the same two held-out sets.
# MODEL=PATH writes the model elsewhere (default models/fcnn_apollo.onnx, fcnn_apollo16.onnx).
# Usage: [SENSOR=hdl64e|vlp16] [MODEL=PATH] tools/regen_fcnn_apollo.sh [WORK_DIR] [STEPS1] [STEPS] [THREADS]
#   (needs python3-torch, python3-numpy; phase 1 to STEPS1 (1400), phase 2 to STEPS (2400);
#   THREADS default 1; WORK_DIR default out/fcnn_apollo, out/fcnn_apollo16 for vlp16)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
sensor="${SENSOR:-hdl64e}"
case "$sensor" in
  hdl64e) suffix="" ;;
  vlp16) suffix="16" ;;
  *) echo "regen_fcnn_apollo.sh: SENSOR '$sensor': valid choices are hdl64e, vlp16" >&2; exit 2 ;;
esac
work="${1:-$root/out/fcnn_apollo$suffix}"
steps1="${2:-1400}"
steps="${3:-2400}"
threads="${4:-1}"
bin="${LIDARBENCH:-$root/build/bin/lidarbench}"
py="${LB_PYTHON:-/usr/bin/python3}"
model="${MODEL:-$root/models/fcnn_apollo$suffix.onnx}"
mkdir -p "$work"
# config SET: the dataset config of SET. The held-out sets are the same for both sensors; the
# train and val sets of another sensor are the 64-beam ones with the one line `lidar.model`
# replaced (checked: exactly one line differs), so nothing but the sensor can change.
config() {
  local src="$root/datasets/fcnn_apollo_$1.yaml"
  if [ "$sensor" = hdl64e ] || [ "$1" = eval ] || [ "$1" = eval16 ]; then
    echo "$src"
    return
  fi
  local dst="$work/fcnn_apollo${suffix}_$1.yaml"
  sed -E "s/^  model: hdl64e( .*)?$/  model: $sensor          # derived: $(basename "$src") at $sensor/" \
    "$src" > "$dst"
  [ "$(diff "$src" "$dst" | grep -c '^>')" = 1 ] ||
    { echo "regen_fcnn_apollo.sh: $src: expected one 'model: hdl64e' line under lidar" >&2; exit 2; }
  echo "$dst"
}
for set in train val eval eval16; do
  [ -d "$work/$set/training/velodyne" ] && continue
  cfg="$(config "$set")"
  "$bin" dataset --config "$cfg" --out "$work/$set"
done
# Two phases (a budget of about 35 minutes on one core), resumed from one checkpoint: compact
# widths, 128-cell crops of the 672 grid (26.7 m), random mirrors, offset loss weight 2, half the
# crops around an object cell; phase 1 to STEPS1 with the rate decayed linearly 2e-3 -> 5e-5,
# phase 2 to STEPS at 5e-4 -> 2e-5. The frames are read through memory maps (25 MB each).
train=("$py" "$root/tools/train_fcnn.py" --data "$work/train" --variant compact --batch 4 \
  --crop 128 --seed 1 --threads "$threads" --mmap --checkpoint "$work/apollo$suffix.pt" --save-every 25 \
  --flip --offset-weight 2 --object-crops 0.5)
"${train[@]}" --steps "$steps1" --lr 2e-3 --lr-end 5e-5
"${train[@]}" --steps "$steps" --lr 5e-4 --lr-end 2e-5 --decay-from "$steps1" --onnx "$model"

# score SET OBJ CONF: the detector on a set; prints "f1 recall precision tp fn" (centre within
# 1 m; f1 = their harmonic mean; precision 0 when nothing was detected).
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
r, q = p["recall"], p["precision"] or 0.0  # precision is null when nothing was detected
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
