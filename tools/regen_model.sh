#!/usr/bin/env bash
# Regenerates models/fcnn_compact.onnx from scratch (docs/models.md): the training set, the
# training run (resumable through the checkpoint), the export, and the held-out evaluation.
# Usage: tools/regen_model.sh [WORK_DIR] [STEPS]   (needs python3-torch, python3-numpy)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
work="${1:-$root/out/fcnn_train}"
steps="${2:-2450}"
bin="${LIDARBENCH:-$root/build/bin/lidarbench}"
py="${LB_PYTHON:-/usr/bin/python3}"
mkdir -p "$work"
[ -d "$work/data/velodyne" ] || "$bin" dataset --config "$root/datasets/fcnn_train.yaml" --out "$work/data"
[ -d "$work/eval/velodyne" ] || "$bin" dataset --config "$root/datasets/fcnn_eval.yaml" --out "$work/eval"
"$py" "$root/tools/train_fcnn.py" --data "$work/data" --variant compact --steps "$steps" \
  --batch 4 --crop 128 --lr 2e-3 --seed 1 --threads 2 --checkpoint "$work/compact.pt" \
  --save-every 25 --onnx "$root/models/fcnn_compact.onnx"
rm -rf "$work/detect"
"$bin" detect "$work/eval/velodyne" --out "$work/detect" --detector fcnn \
  --param model="$root/models/fcnn_compact.onnx" --param grid=256 --param range_m=40 --param box=amodal --param objectness_thresh=0.65 \
  --param confidence_thresh=0.5 \
  --labels "$work/eval/label_2" --calib "$work/eval/calib" --camera-fov 0
echo "scores: $work/detect/results.json"
