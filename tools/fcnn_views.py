#!/usr/bin/env python3
"""Recall at 1 m of a `lidarbench detect` run by view (docs/models.md, "fcnn_apollo").

A labelled vehicle is seen end-on when the line of sight lies within 20 deg of its long axis
(one face: the paper's in-line case), obliquely otherwise (two faces, an L-shape). Found = a
detection centre within 1 m of its centre (any detection; on the shipped sets the totals equal
the bench's one-to-one centre_1m counts).
  fcnn_views.py DATASET_DIR DETECT_OUT_DIR"""
import json, math, sys, os, collections
data, det = sys.argv[1], sys.argv[2]
dets = collections.defaultdict(list)
for l in open(os.path.join(det, "detections.jsonl")):
    o = json.loads(l)
    dets[o["frame"]].append(o["centre"][:2])
names = sorted(os.listdir(os.path.join(data, "training", "label_2")))
stat = collections.Counter()
for i, n in enumerate(names):
    for line in open(os.path.join(data, "training", "label_2", n)):
        f = line.split()
        xc, zc, ry = float(f[11]), float(f[13]), float(f[14])
        x, y = zc, -xc                      # sensor frame (camera x = -y, z = x)
        yaw = -ry - math.pi / 2             # KITTI rotation_y -> heading in the sensor frame
        los = math.atan2(y, x)
        d = abs(math.sin(yaw - los))        # 0: looking along the vehicle's axis
        view = "end-on" if d < math.sin(math.radians(20)) else "oblique"
        hit = any(math.hypot(x - a, y - b) <= 1.0 for a, b in dets[i])
        stat[view, hit] += 1
for v in ("end-on", "oblique"):
    t, h = stat[v, True] + stat[v, False], stat[v, True]
    print("%s: %d of %d found within 1 m (%.3f)" % (v, h, t, h / max(t, 1)))
