#!/usr/bin/env python3
"""The table of docs/paper.md, "What if the FCNN had been trained on 16 beams?", from a sweep of
studies/training_domain.yaml: per sensor and model, availability (4 m gate) and
availability_centre_1m in line (phase `following`) and laterally offset (`offset_following`),
the box length and x offset by phase; then per sensor the measured reasons from each point's
gt.csv and per_frame.csv: the returns on the van and the faces in view, by phase.

  training_domain_table.py out/sweeps/training_domain [PLOT.png]

With PLOT.png, also the figure of docs/paper.md (gnuplot): availability_centre_1m against the
sensor, a line per model and phase.
"""
import csv
import os
import subprocess
import sys
from collections import defaultdict

PHASES = ("following", "offset_following")
# The study runs models/fcnn_apollo_park.onnx under the name fcnn_apollo (the 64-beam recipe)
# and the shipped models/fcnn_apollo.onnx under the name fcnn.
NAMES = {"fcnn_apollo": "64 beams (fcnn_apollo_park)", "fcnn_apollo16": "16 beams (fcnn_apollo16)",
         "fcnn": "64 beams (shipped fcnn_apollo: pre-park world, 2,400 steps)"}
ORDER = ("fcnn_apollo", "fcnn_apollo16", "fcnn")


def fmt(v, digits=2):
    return "" if v in ("", None) else ("%.*f" % (digits, float(v)))


def main(sweep):
    rows = list(csv.DictReader(open(os.path.join(sweep, "sweep.csv"))))
    by = {(r["sensors.lidar.model"], r["detector"]): r for r in rows}
    sensors = list(dict.fromkeys(r["sensors.lidar.model"] for r in rows))
    print("| sensor | model trained on | availability in line / offset | centre within 1 m in "
          "line / offset | box length in line / offset [m] | x offset in line / offset [m] |")
    print("|---|---|---|---|---|---|")
    p = "exact.by_phase.%s."
    for s in sensors:
        for d in ORDER:
            r = by.get((s, d))
            if r is None:
                continue
            cell = lambda key, dg=2: " / ".join(fmt(r.get((p % ph) + key, ""), dg) for ph in PHASES)
            avail = " / ".join(fmt(r.get("exact.availability_by_phase." + ph, "")) for ph in PHASES)
            print("| %s | %s | %s | **%s** | %s | %s |" % (
                s, NAMES.get(d, d), avail, cell("availability_centre_1m"),
                cell("length.mean_m", 1), cell("x_loc.mean_offset_m")))
    print()
    print("| sensor | frames in line / offset | returns on the van in line / offset (mean) | "
          "faces in view in line / offset (most frequent, gt.csv visible_faces) |")
    print("|---|---|---|---|")
    for i, s in enumerate(sensors):
        pdir = os.path.join(sweep, "points", "%04d" % i)
        phase = {}
        for r in csv.DictReader(open(os.path.join(pdir, "per_frame.csv"))):
            phase[r["frame"]] = r["phase"]
        pts, faces = defaultdict(list), defaultdict(lambda: defaultdict(int))
        for r in csv.DictReader(open(os.path.join(pdir, "gt.csv"))):
            if r["name"] != "van" or phase.get(r["frame"]) not in PHASES:
                continue
            ph = phase[r["frame"]]
            pts[ph].append(int(r["n_points"]))
            faces[ph][(r["visible_faces"] or "none").replace("|", "+")] += 1
        top = lambda ph: max(faces[ph].items(), key=lambda kv: kv[1]) if faces[ph] else ("", 0)
        print("| %s | %s | %s | %s |" % (
            s, " / ".join(str(len(pts[ph])) for ph in PHASES),
            " / ".join("%.0f" % (sum(pts[ph]) / max(len(pts[ph]), 1)) for ph in PHASES),
            " / ".join("%s (%d of %d)" % (top(ph)[0], top(ph)[1], len(pts[ph]))
                       for ph in PHASES)))


def plot(sweep, png):
    rows = list(csv.DictReader(open(os.path.join(sweep, "sweep.csv"))))
    sensors = list(dict.fromkeys(r["sensors.lidar.model"] for r in rows))
    by = {(r["sensors.lidar.model"], r["detector"]): r for r in rows}
    data, plots = [], []
    for d in ORDER:
        for ph, label, dash in (("following", "in line", 1), ("offset_following", "offset", 2)):
            key = "exact.by_phase.%s.availability_centre_1m" % ph
            data.append("\n".join("%d %s" % (i, by[(s, d)][key] or "NaN")
                                   for i, s in enumerate(sensors) if (s, d) in by) + "\ne")
            plots.append("'-' using 1:2 with linespoints lw 2 dt %d lc %d title '%s, %s'" % (
                dash, 1 + ORDER.index(d), "trained on " + NAMES[d].split(" (")[0] + (", shipped" if d == "fcnn" else ""), label))
    tics = ", ".join('"%s" %d' % (s, i) for i, s in enumerate(sensors))
    script = """set terminal pngcairo size 640,480 noenhanced
set output '%s'
set title 'The van found with its centre within 1 m (availability_centre_1m)'
set xlabel 'sensor the model runs on'
set ylabel 'fraction of frames'
set yrange [0:1.05]
set xrange [-0.3:%f]
set xtics (%s)
set key below
set grid
plot %s
%s
""" % (png, len(sensors) - 0.7, tics, ", ".join(plots), "\n".join(data))
    subprocess.run(["gnuplot"], input=script.encode(), check=True)


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    main(sys.argv[1])
    if len(sys.argv) == 3:
        plot(sys.argv[1], sys.argv[2])
