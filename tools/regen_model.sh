#!/usr/bin/env bash
# Regenerates models/fcnn_compact.onnx from scratch (docs/models.md): the training set, the
# training run (resumable through the checkpoint), the export, and the held-out evaluation.
# Usage: tools/regen_model.sh [WORK_DIR] [STEPS]   (needs python3-torch, python3-numpy)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
work="${1:-$root/out/fcnn_train}"
steps="${2:-16000}"
bin="${LIDARBENCH:-$root/build/bin/lidarbench}"
py="${LB_PYTHON:-/usr/bin/python3}"
mkdir -p "$work"
[ -d "$work/data/velodyne" ] || "$bin" dataset --config "$root/datasets/fcnn_train.yaml" --out "$work/data"
[ -d "$work/eval/velodyne" ] || "$bin" dataset --config "$root/datasets/fcnn_eval.yaml" --out "$work/eval"
# Two phases, as the shipped model was trained (docs/models.md): 2,450 steps at a constant
# 2e-3, then mirrored crops, twice the offset weight and a linear decay 1e-3 -> 5e-5 to STEPS.
# Both resume from the checkpoint; the second does nothing until the first is done.
train=("$py" "$root/tools/train_fcnn.py" --data "$work/data" --variant compact --batch 4 \
  --crop 128 --seed 1 --threads 2 --checkpoint "$work/compact.pt" --save-every 25)
phase1=$(( steps < 2450 ? steps : 2450 ))
"${train[@]}" --steps "$phase1" --lr 2e-3
"${train[@]}" --steps "$steps" --lr 1e-3 --lr-end 5e-5 --decay-from 2450 --flip \
  --offset-weight 2 --onnx "$root/models/fcnn_compact.onnx"
rm -rf "$work/detect"
"$bin" detect "$work/eval/velodyne" --out "$work/detect" --detector fcnn \
  --param model="$root/models/fcnn_compact.onnx" --param grid=256 --param range_m=40 --param box=amodal --param objectness_thresh=0.65 \
  --param confidence_thresh=0.5 \
  --labels "$work/eval/label_2" --calib "$work/eval/calib" --camera-fov 0
echo "scores: $work/detect/results.json"
