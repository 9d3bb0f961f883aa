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


def widen_to_full(compact, rng):
    """A full-width Fcnn computing exactly what `compact` computes (Net2WiderNet, Chen et al.
    2016): full channel j of a widened layer copies compact channel j mod c. A compact input
    channel that now arrives twice has its weight split between the two copies in a random
    ratio (summing to 1), so the function is unchanged but the copies get different gradients
    and come apart in training. The input (6 channels) and deconv0's 12 outputs stay as they are."""
    full = Fcnn("full", compact.enc["conv0_1"].in_channels)
    src = dict(compact.named_modules())

    def source(n_full, n_compact, concat=False):
        """Per full channel: the compact channel it copies (concat: [skip, up] halves)."""
        if n_full == n_compact:
            return np.arange(n_full)
        if concat:
            h, hc = n_full // 2, n_compact // 2
            j = np.arange(n_full)
            return np.where(j < h, j % hc, hc + (j - h) % hc)
        return np.arange(n_full) % n_compact

    with torch.no_grad():
        for name, layer in full.named_modules():
            if not isinstance(layer, (nn.Conv2d, nn.ConvTranspose2d)):
                continue
            c = src[name]
            w = c.weight.detach().numpy()
            deconv = isinstance(layer, nn.ConvTranspose2d)
            n_in, n_out = (layer.in_channels, layer.out_channels)
            ci, co = (c.in_channels, c.out_channels)
            gi = source(n_in, ci, concat=name.startswith("refine."))
            go = source(n_out, co)
            wf = w[gi][:, go] if deconv else w[go][:, gi]  # deconv [in, out, k, k]
            if n_in != ci:  # split each duplicated input between its two copies
                split = rng.uniform(0.25, 0.75, size=(ci, n_out)).astype(np.float32)
                first = np.zeros(n_in, bool)  # the first full copy of each compact input
                first[np.unique(gi, return_index=True)[1]] = True
                ratio = np.where(first[:, None], split[gi], 1 - split[gi])[:, :, None, None]
                wf = wf * (ratio if deconv else ratio.transpose(1, 0, 2, 3))
            layer.weight.copy_(torch.from_numpy(np.ascontiguousarray(wf)))
            layer.bias.copy_(c.bias.detach()[torch.from_numpy(go)])
    return full


def load_split(data, split, mmap=False):
    """The split's frames as lists of (C, H, W) arrays; with mmap, read-only memory maps (the
    frames stay on disk: a 672-cell frame's features and targets are 25 MB)."""
    with open(os.path.join(data, "ImageSets", split + ".txt")) as f:
        names = [l.strip() for l in f if l.strip()]
    mode = "r" if mmap else None
    feats = [np.load(os.path.join(data, "features", n + ".npy"), mmap_mode=mode) for n in names]
    targs = [np.load(os.path.join(data, "targets", n + ".npy"), mmap_mode=mode) for n in names]
    return feats, targs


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


def crop_origin(rng, at, size, crop):
    """A uniformly drawn crop start along one axis such that the crop holds cell `at`."""
    return rng.integers(max(0, at - crop + 1), min(at, size - crop) + 1)


def random_crop(rng, feats, targs, batch, crop, flip=False, object_cells=None, object_frac=0.0):
    """Uniform crops, or with probability object_frac one that holds a uniformly drawn object
    cell of the frame: a uniform crop holds a cell near the grid's border (the far range) far
    less often than one near the sensor, so distant objects would be seen too rarely."""
    n, (_, h, w) = len(feats), feats[0].shape
    idx = rng.integers(0, n, size=batch)
    xs, ys = [], []
    for i in idx:
        cells = object_cells[i] if object_frac > 0 else None
        if cells is not None and len(cells) and rng.random() < object_frac:
            at = cells[rng.integers(0, len(cells))]
            r = crop_origin(rng, at // w, h, crop)
            c = crop_origin(rng, at % w, w, crop)
        else:
            r = rng.integers(0, h - crop + 1)
            c = rng.integers(0, w - crop + 1)
        x = np.asarray(feats[i][:, r:r + crop, c:c + crop], np.float32)
        y = np.asarray(targs[i][:, r:r + crop, c:c + crop], np.float32)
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
    p.add_argument("--object-crops", type=float, default=0.0,
                   help="fraction of crops drawn around a random object cell (0: all uniform)")
    p.add_argument("--init-from",
                   help="checkpoint of the same variant and channels: start from its weights "
                        "with a fresh optimiser at step 0 (fine-tuning); ignored on resume")
    p.add_argument("--widen-from",
                   help="compact checkpoint: start --variant full from its widened copy")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--mmap", action="store_true",
                   help="read the frames' crops from disk (memory maps) instead of loading them")
    p.add_argument("--checkpoint", help="resumed from when present, saved every --save-every")
    p.add_argument("--save-every", type=int, default=100)
    p.add_argument("--onnx", help="export the trained network here (opset 11)")
    p.add_argument("--eval-input", help=".npy C x H x W: write the network's output for it")
    p.add_argument("--eval-output", help="where --eval-input's output goes (.npy, 12 x H x W)")
    a = p.parse_args()
    if a.crop % 32:
        sys.exit("--crop must be a multiple of 32")
    if not 0.0 <= a.object_crops <= 1.0:
        sys.exit("--object-crops must be in [0, 1]")
    torch.manual_seed(a.seed)
    torch.set_num_threads(a.threads)
    rng = np.random.default_rng(a.seed)
    feats, targs = [], []
    for d in a.data:
        f, t = load_split(d, "train", a.mmap)
        feats += f
        targs += t
    if not feats:
        sys.exit("no training frames in " + " ".join(a.data))
    channels = feats[0].shape[0]
    crop = min(a.crop, feats[0].shape[1] // 32 * 32)
    object_cells = None
    if a.object_crops > 0:  # flat indices of each frame's object cells (objectness target)
        object_cells = [np.flatnonzero(t[0] > 0.5) for t in targs]
    model = Fcnn(a.variant, channels)
    if a.widen_from and not (a.checkpoint and os.path.exists(a.checkpoint)):
        if a.variant != "full":
            sys.exit("--widen-from needs --variant full")
        compact = Fcnn("compact", channels)
        compact.load_state_dict(torch.load(a.widen_from)["model"])
        model = widen_to_full(compact, rng)
        print("widened", a.widen_from)
    if a.init_from and not (a.checkpoint and os.path.exists(a.checkpoint)):
        if a.widen_from:
            sys.exit("--init-from and --widen-from exclude each other")
        model.load_state_dict(torch.load(a.init_from)["model"])
        print("initialised from", a.init_from)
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
        x, y = random_crop(rng, feats, targs, a.batch, crop, a.flip, object_cells,
                           a.object_crops)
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
        export_onnx(model, channels, a.onnx)
    if a.eval_input:
        x = torch.from_numpy(np.load(a.eval_input)[None].astype(np.float32))
        with torch.no_grad():
            np.save(a.eval_output, model(x)[0].numpy().astype(np.float32))


if __name__ == "__main__":
    main()
