#!/usr/bin/env python3
"""Train the Apollo-style FCNN (docs/fcnn.md) on a `lidarbench dataset` folder and export ONNX.

Architecture: exactly detectors/src/fcnn/architecture.cpp (full or compact widths). Input blob
`data` 1 x C x H x W (the features/NNNNNN.npy the dataset writes with the C++ feature
generator), output `deconv0` 1 x 12 x H x W raw. Losses (Apollo cnnseg): class-balanced BCE on
objectness and confidence, smooth-L1 on the centre offsets, heading (cos 2t, sin 2t) and
height on object cells, cross-entropy over the 5 class logits on object cells.

  train_fcnn.py --data DIR --variant compact --steps 2000 --checkpoint ckpt.pt --onnx out.onnx
  train_fcnn.py ... --eval-input features.npy --eval-output out.npy   (PyTorch output of one blob)
"""
import argparse
import os
import sys
import time

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F


class Fcnn(nn.Module):
    """detectors/src/fcnn/architecture.cpp, layer for layer (names kept)."""

    def __init__(self, variant="compact", in_channels=6):
        super().__init__()
        d = 1 if variant == "full" else 2
        c0, c1, c2, c3, c4, c5 = (w // d for w in (24, 48, 64, 96, 128, 192))
        conv = lambda i, o, k=3, s=1: nn.Conv2d(i, o, k, s, k // 2)
        self.enc = nn.ModuleDict({
            "conv0_1": conv(in_channels, c0, 1), "conv0": conv(c0, c0),
            "conv1_1": conv(c0, c1, 3, 2), "conv1": conv(c1, c1),
            "conv2_1": conv(c1, c2, 3, 2), "conv2_2": conv(c2, c2), "conv2": conv(c2, c2),
            "conv3_1": conv(c2, c3, 3, 2), "conv3_2": conv(c3, c3), "conv3": conv(c3, c3),
            "conv4_1": conv(c3, c4, 3, 2), "conv4_2": conv(c4, c4), "conv4": conv(c4, c4),
            "conv5_1": conv(c4, c5, 3, 2), "conv5": conv(c5, c5),
            "deconv5_1": conv(c5, c5)})
        widths = {"4": c4, "3": c3, "2": c2, "1": c1}
        prev = c5
        self.up = nn.ModuleDict()
        self.refine = nn.ModuleDict()
        for lv in ("4", "3", "2", "1"):
            self.up["deconv" + lv] = nn.ConvTranspose2d(prev, widths[lv], 4, 2, 1)
            self.refine["deconv" + lv + "_1"] = conv(2 * widths[lv], widths[lv])
            prev = widths[lv]
        self.deconv0 = nn.ConvTranspose2d(prev, 12, 4, 2, 1)

    def forward(self, x):
        e = self.enc
        skip = {}
        x = F.relu(e["conv0"](F.relu(e["conv0_1"](x))))
        x = F.relu(e["conv1"](F.relu(e["conv1_1"](x))))
        skip["1"] = x
        for lv in ("2", "3", "4"):
            x = F.relu(e["conv%s_1" % lv](x))
            x = F.relu(e["conv%s_2" % lv](x))
            x = F.relu(e["conv" + lv](x))
            skip[lv] = x
        x = F.relu(e["conv5"](F.relu(e["conv5_1"](x))))
        x = F.relu(e["deconv5_1"](x))
        for lv in ("4", "3", "2", "1"):
            x = F.relu(self.up["deconv" + lv](x))
            x = torch.cat([skip[lv], x], 1)  # encoder first, as concatL in the C++ runtime
            x = F.relu(self.refine["deconv" + lv + "_1"](x))
        return self.deconv0(x)


def load_split(data, split):
    with open(os.path.join(data, "ImageSets", split + ".txt")) as f:
        names = [l.strip() for l in f if l.strip()]
    feats = [np.load(os.path.join(data, "features", n + ".npy")) for n in names]
    targs = [np.load(os.path.join(data, "targets", n + ".npy")) for n in names]
    return np.stack(feats) if feats else None, np.stack(targs) if targs else None


def balanced_bce(logit, target, mask):
    """Mean of the positive and the negative cells' BCE (Apollo's class balancing)."""
    loss = F.binary_cross_entropy_with_logits(logit, target, reduction="none") * mask
    pos = (target > 0.5).float() * mask
    neg = (1 - pos) * mask
    return 0.5 * ((loss * pos).sum() / pos.sum().clamp(min=1) +
                  (loss * neg).sum() / neg.sum().clamp(min=1))


def fcnn_loss(out, feat, targ, offset_weight=1.0):
    nonempty = feat[:, -1]
    obj = targ[:, 0]
    m = obj  # object cells
    n = m.sum().clamp(min=1)
    l_obj = balanced_bce(out[:, 0], obj, torch.ones_like(obj))
    l_conf = balanced_bce(out[:, 3], targ[:, 3] * nonempty, nonempty)
    reg = lambda a, b: (F.smooth_l1_loss(a, b, reduction="none") * m).sum() / n
    l_off = reg(out[:, 1], targ[:, 1]) + reg(out[:, 2], targ[:, 2])
    l_head = reg(out[:, 9], targ[:, 5]) + reg(out[:, 10], targ[:, 6])
    l_h = reg(out[:, 11], targ[:, 7])
    cls = targ[:, 4].long().clamp(min=0)
    ce = F.cross_entropy(out[:, 4:9], cls, reduction="none")
    l_cls = (ce * m).sum() / n
    return l_obj + l_conf + offset_weight * l_off + l_head + 0.5 * l_h + l_cls


def mirror(x, y, axis):
    """The BEV grid mirrored along rows (axis 1: x -> -x) or columns (axis 2: y -> -y).

    The features (heights, counts, intensities, non-empty) do not change under a mirror; the
    offset along the mirrored axis (target 1 or 2) and sin 2 theta (target 6) change sign."""
    x = np.flip(x, axis)
    y = np.flip(y, axis).copy()
    y[axis] *= -1.0
    y[6] *= -1.0
    return x, y


def random_crop(rng, feats, targs, batch, crop, flip=False):
    n, _, h, w = feats.shape
    idx = rng.integers(0, n, size=batch)
    xs, ys = [], []
    for i in idx:
        r = rng.integers(0, h - crop + 1)
        c = rng.integers(0, w - crop + 1)
        x = feats[i, :, r:r + crop, c:c + crop]
        y = targs[i, :, r:r + crop, c:c + crop]
        if flip:
            for axis in (1, 2):
                if rng.integers(0, 2):
                    x, y = mirror(x, y, axis)
        xs.append(np.ascontiguousarray(x))
        ys.append(np.ascontiguousarray(y))
    return torch.from_numpy(np.stack(xs)), torch.from_numpy(np.stack(ys))


def export_onnx(model, channels, path):
    model.eval()
    x = torch.zeros(1, channels, 64, 64)
    torch.onnx.export(model, x, path, input_names=["data"], output_names=["deconv0"],
                      opset_version=11, dynamic_axes={"data": {2: "height", 3: "width"}})


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--data", required=True, nargs="+",
                   help="lidarbench dataset folder(s): their train splits together")
    p.add_argument("--variant", choices=["full", "compact"], default="compact")
    p.add_argument("--steps", type=int, default=1000, help="optimiser steps in total")
    p.add_argument("--batch", type=int, default=4)
    p.add_argument("--crop", type=int, default=128, help="crop side [cells], multiple of 32")
    p.add_argument("--lr", type=float, default=1e-3)
    p.add_argument("--lr-end", type=float,
                   help="decay the rate linearly to this by --steps (default: constant --lr)")
    p.add_argument("--decay-from", type=int, default=0,
                   help="step where the linear decay starts at --lr (resuming keeps the schedule)")
    p.add_argument("--stop-at", type=int,
                   help="stop (checkpoint, export) at this step; the schedule still ends at --steps")
    p.add_argument("--flip", action="store_true", help="random row and column mirrors")
    p.add_argument("--offset-weight", type=float, default=1.0, help="weight of the offset loss")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--checkpoint", help="resumed from when present, saved every --save-every")
    p.add_argument("--save-every", type=int, default=100)
    p.add_argument("--onnx", help="export the trained network here (opset 11)")
    p.add_argument("--eval-input", help=".npy C x H x W: write the network's output for it")
    p.add_argument("--eval-output", help="where --eval-input's output goes (.npy, 12 x H x W)")
    a = p.parse_args()
    if a.crop % 32:
        sys.exit("--crop must be a multiple of 32")
    torch.manual_seed(a.seed)
    torch.set_num_threads(a.threads)
    rng = np.random.default_rng(a.seed)
    parts = [load_split(d, "train") for d in a.data]
    parts = [(f, t) for f, t in parts if f is not None]
    if not parts:
        sys.exit("no training frames in " + " ".join(a.data))
    feats = np.concatenate([f for f, _ in parts]) if len(parts) > 1 else parts[0][0]
    targs = np.concatenate([t for _, t in parts]) if len(parts) > 1 else parts[0][1]
    del parts  # the per-folder arrays: training would otherwise hold every frame twice
    crop = min(a.crop, feats.shape[2] // 32 * 32)
    model = Fcnn(a.variant, feats.shape[1])
    opt = torch.optim.Adam(model.parameters(), lr=a.lr)
    step = 0
    if a.checkpoint and os.path.exists(a.checkpoint):
        ck = torch.load(a.checkpoint)
        model.load_state_dict(ck["model"])
        opt.load_state_dict(ck["opt"])
        step = ck["step"]
        rng.bit_generator.state = ck["rng"]
        torch.set_rng_state(ck["torch_rng"])
        print("resumed at step", step)
    t0 = time.time()
    model.train()
    end = a.steps if a.stop_at is None else min(a.steps, a.stop_at)
    while step < end:
        lr = a.lr
        if a.lr_end is not None:  # linear from --lr at --decay-from to --lr-end at --steps
            frac = (step - a.decay_from) / max(1, a.steps - a.decay_from)
            lr = a.lr + (a.lr_end - a.lr) * min(1.0, max(0.0, frac))
        for g in opt.param_groups:
            g["lr"] = lr
        x, y = random_crop(rng, feats, targs, a.batch, crop, a.flip)
        loss = fcnn_loss(model(x), x, y, a.offset_weight)
        opt.zero_grad()
        loss.backward()
        opt.step()
        step += 1
        if step % 20 == 0 or step == end:
            print("step %d loss %.4f (%.0f s)" % (step, loss.item(), time.time() - t0), flush=True)
        if a.checkpoint and (step % a.save_every == 0 or step == end):
            tmp = a.checkpoint + ".tmp"
            torch.save({"model": model.state_dict(), "opt": opt.state_dict(), "step": step,
                        "rng": rng.bit_generator.state, "torch_rng": torch.get_rng_state()}, tmp)
            os.replace(tmp, a.checkpoint)
    model.eval()
    if a.onnx:
        export_onnx(model, feats.shape[1], a.onnx)
    if a.eval_input:
        x = torch.from_numpy(np.load(a.eval_input)[None].astype(np.float32))
        with torch.no_grad():
            np.save(a.eval_output, model(x)[0].numpy().astype(np.float32))


if __name__ == "__main__":
    main()
