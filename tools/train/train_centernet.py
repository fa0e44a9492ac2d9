#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Train the small CenterNet-style cone detector on fsd-dataset renders and export ONNX.

One reproducible command (fixed seeds, one thread; see data/models/cone_centernet.md) renders
the data with fsd-dataset, trains and exports:

    nice -n 10 /usr/bin/python3 tools/train/train_centernet.py \
        --render build/<dir>/apps/fsd-dataset/fsd-dataset --data /tmp/cones --out data/models

--render runs `fsd-dataset render` for DATA/train (--train-frames, seed 1) and DATA/test
(--test-frames, seed 1000) first; without it, DATA must already hold both renders.

Heads at stride 4 (CHW, what fsd::perception::CenterNetDecoder reads):
  heatmap   4 x H/4 x W/4   sigmoid centre score per class (blue, yellow, orange small, orange big)
  size      2               box width, height in output pixels
  offset    2               sub-pixel centre offset
  keypoints 22              (dx, dy) of the 11 ConeKeypointModel points from the integer centre
                            (a small cone uses the first 7)
Fine-tuning on real images: --fsoco DIR (tools/train/fsoco.py, format documented there).
"""
import argparse
import os
import subprocess
import sys
import time


def ensure_packages():
    try:
        import numpy  # noqa: F401
        import onnx  # noqa: F401
        import torch  # noqa: F401
    except ImportError:
        print("installing python3-torch python3-onnx with apt-get ...", flush=True)
        subprocess.check_call(["apt-get", "install", "-y", "python3-torch", "python3-onnx", "python3-numpy"])
        os.execv(sys.executable, [sys.executable] + sys.argv)


ensure_packages()
import numpy as np  # noqa: E402
import torch  # noqa: E402
import torch.nn as nn  # noqa: E402
import torch.nn.functional as F  # noqa: E402

NUM_CLASSES = 4
NUM_KEYPOINTS = 11
STRIDE = 4
# Horizontal flip swaps the left/right silhouette points (ConeKeypointModel order:
# tip, per stripe z0-left z0-right z1-left z1-right, base left, base right).
FLIP_KEYPOINTS = [0, 2, 1, 4, 3, 6, 5, 8, 7, 10, 9]


# ----------------------------------------------------------------------------- data
class RenderedSet:
    """fsd-dataset output: images.u8 (N x H x W x 3 BGR), labels.csv, meta.txt."""

    def __init__(self, directory):
        meta = dict(line.split() for line in open(os.path.join(directory, "meta.txt")) if line.strip())
        self.n, self.w, self.h = int(meta["frames"]), int(meta["width"]), int(meta["height"])
        self.images = np.memmap(os.path.join(directory, "images.u8"), dtype=np.uint8, mode="r",
                                shape=(self.n, self.h, self.w, 3))
        self.objects = [[] for _ in range(self.n)]
        with open(os.path.join(directory, "labels.csv")) as f:
            next(f)
            for line in f:
                v = line.strip().split(",")
                frame, cls = int(v[0]), int(v[1])
                box = np.array([float(x) for x in v[2:6]], dtype=np.float32)
                kps = np.array([float(x) for x in v[8:8 + 2 * NUM_KEYPOINTS]], dtype=np.float32).reshape(-1, 2)
                self.objects[frame].append({"cls": cls, "box": box, "ignore": v[6] == "1",
                                            "range": float(v[7]), "kps": kps})

    def __len__(self):
        return self.n

    def sample(self, i):
        return self.images[i], self.objects[i]


def gaussian_radius(h, w, min_overlap=0.7):
    """CenterNet's radius: the largest centre shift that keeps IoU >= min_overlap."""
    a1, b1, c1 = 1, h + w, w * h * (1 - min_overlap) / (1 + min_overlap)
    r1 = (b1 + np.sqrt(b1 ** 2 - 4 * a1 * c1)) / 2
    a2, b2, c2 = 4, 2 * (h + w), (1 - min_overlap) * w * h
    r2 = (b2 + np.sqrt(b2 ** 2 - 4 * a2 * c2)) / 2
    a3, b3, c3 = 4 * min_overlap, -2 * min_overlap * (h + w), (min_overlap - 1) * w * h
    r3 = (b3 + np.sqrt(b3 ** 2 - 4 * a3 * c3)) / 2
    return min(r1, r2, r3)


def make_targets(objects, crop_x, crop_y, cw, ch, flip):
    """Heatmap, regression targets and masks for one crop (output resolution)."""
    ow, oh = cw // STRIDE, ch // STRIDE
    heat = np.zeros((NUM_CLASSES, oh, ow), np.float32)
    ignore = np.ones((oh, ow), np.float32)  # 0 where a cone is too hidden to be a label
    reg = np.zeros((4 + 2 * NUM_KEYPOINTS, oh, ow), np.float32)
    reg_mask = np.zeros((1, oh, ow), np.float32)
    kp_mask = np.zeros((2 * NUM_KEYPOINTS, oh, ow), np.float32)
    yy, xx = np.mgrid[0:oh, 0:ow]
    for o in objects:
        x0, y0, x1, y1 = o["box"] - np.array([crop_x, crop_y, crop_x, crop_y], np.float32)
        kps = o["kps"] - np.array([crop_x, crop_y], np.float32)
        if flip:
            x0, x1 = cw - x1, cw - x0
            kps = kps[FLIP_KEYPOINTS].copy()
            kps[:, 0] = cw - kps[:, 0]
        bx0, by0, bx1, by1 = x0 / STRIDE, y0 / STRIDE, x1 / STRIDE, y1 / STRIDE
        cx, cy = (bx0 + bx1) / 2, (by0 + by1) / 2
        ix, iy = int(np.floor(cx)), int(np.floor(cy))
        if o["ignore"]:
            xa, xb = max(0, int(np.floor(bx0)) - 1), min(ow, int(np.ceil(bx1)) + 1)
            ya, yb = max(0, int(np.floor(by0)) - 1), min(oh, int(np.ceil(by1)) + 1)
            if xa < xb and ya < yb:
                ignore[ya:yb, xa:xb] = 0
            continue
        if not (0 <= ix < ow and 0 <= iy < oh):
            continue
        bw, bh = bx1 - bx0, by1 - by0
        r = max(0.0, int(gaussian_radius(bh, bw)))
        sigma = (2 * r + 1) / 6.0
        g = np.exp(-((xx - ix) ** 2 + (yy - iy) ** 2) / (2 * sigma * sigma))
        heat[o["cls"]] = np.maximum(heat[o["cls"]], g)
        heat[o["cls"], iy, ix] = 1.0
        reg[0:2, iy, ix] = (bw, bh)
        reg[2:4, iy, ix] = (cx - ix, cy - iy)
        reg_mask[0, iy, ix] = 1.0
        for k in range(NUM_KEYPOINTS):
            if np.isfinite(kps[k, 0]):
                reg[4 + 2 * k, iy, ix] = kps[k, 0] / STRIDE - ix
                reg[5 + 2 * k, iy, ix] = kps[k, 1] / STRIDE - iy
                kp_mask[2 * k:2 * k + 2, iy, ix] = 1.0
    return heat, ignore, reg, reg_mask, kp_mask


def batch(sets, rng, size, cw, ch):
    imgs, heats, igns, regs, rms, kms = [], [], [], [], [], []
    for _ in range(size):
        ds = sets[rng.integers(len(sets))]
        i = int(rng.integers(len(ds)))
        img, objs = ds.sample(i)
        H, W = img.shape[:2]
        # Crops centred on a random cone most of the time (cones are small), else anywhere.
        real = [o for o in objs if not o["ignore"]]
        if real and rng.random() < 0.8:
            o = real[int(rng.integers(len(real)))]
            cx, cy = (o["box"][0] + o["box"][2]) / 2, (o["box"][1] + o["box"][3]) / 2
            x = int(np.clip(cx - rng.uniform(0.1, 0.9) * cw, 0, W - cw))
            y = int(np.clip(cy - rng.uniform(0.1, 0.9) * ch, 0, H - ch))
        else:
            x, y = int(rng.integers(0, W - cw + 1)), int(rng.integers(0, H - ch + 1))
        x, y = x // STRIDE * STRIDE, y // STRIDE * STRIDE
        crop = np.asarray(img[y:y + ch, x:x + cw])
        flip = rng.random() < 0.5
        if flip:
            crop = crop[:, ::-1]
        h, ig, r, rm, km = make_targets(objs, x, y, cw, ch, flip)
        imgs.append(np.ascontiguousarray(crop.transpose(2, 0, 1)))
        heats.append(h), igns.append(ig), regs.append(r), rms.append(rm), kms.append(km)
    t = lambda a: torch.from_numpy(np.stack(a))  # noqa: E731
    return t(imgs).float() / 255.0, t(heats), t(igns), t(regs), t(rms), t(kms)


# ---------------------------------------------------------------------------- model
def conv_bn(cin, cout, stride=1):
    return nn.Sequential(nn.Conv2d(cin, cout, 3, stride, 1, bias=False), nn.BatchNorm2d(cout), nn.ReLU(inplace=True))


class ConeNet(nn.Module):
    """Encoder to stride 32, two-level FPN-style decoder back to stride 4, four heads."""

    def __init__(self):
        super().__init__()
        self.s2 = conv_bn(3, 16, 2)
        self.s4 = nn.Sequential(conv_bn(16, 24, 2), conv_bn(24, 24))
        self.s8 = nn.Sequential(conv_bn(24, 48, 2), conv_bn(48, 48))
        self.s16 = nn.Sequential(conv_bn(48, 64, 2), conv_bn(64, 64))
        self.lat16 = nn.Conv2d(64, 48, 1)
        self.fuse8 = conv_bn(48, 48)
        self.lat8 = nn.Conv2d(48, 24, 1)
        self.fuse4 = conv_bn(24, 32)
        self.heat = nn.Sequential(conv_bn(32, 32), nn.Conv2d(32, NUM_CLASSES, 1))
        self.size = nn.Conv2d(32, 2, 1)
        self.offset = nn.Conv2d(32, 2, 1)
        self.kps = nn.Sequential(conv_bn(32, 32), nn.Conv2d(32, 2 * NUM_KEYPOINTS, 1))
        nn.init.constant_(self.heat[-1].bias, -2.19)

    def forward(self, x):
        f4 = self.s4(self.s2(x))
        f8 = self.s8(f4)
        f16 = self.s16(f8)
        u8 = self.fuse8(f8 + F.interpolate(self.lat16(f16), scale_factor=2.0, mode="nearest"))
        u4 = self.fuse4(f4 + F.interpolate(self.lat8(u8), scale_factor=2.0, mode="nearest"))
        return torch.sigmoid(self.heat(u4)), self.size(u4), self.offset(u4), self.kps(u4)


def losses(out, heat, ignore, reg, reg_mask, kp_mask):
    hm, size, off, kps = out
    hm = hm.clamp(1e-4, 1 - 1e-4)
    pos = heat.eq(1).float()
    neg = (1 - pos) * ignore.unsqueeze(1)
    n = pos.sum().clamp(min=1)
    focal = -((1 - hm) ** 2 * torch.log(hm) * pos + (1 - heat) ** 4 * hm ** 2 * torch.log(1 - hm) * neg).sum() / n
    m = reg_mask
    l_size = (F.l1_loss(size, reg[:, 0:2], reduction="none") * m).sum() / (2 * m.sum().clamp(min=1))
    l_off = (F.l1_loss(off, reg[:, 2:4], reduction="none") * m).sum() / (2 * m.sum().clamp(min=1))
    l_kp = (F.l1_loss(kps, reg[:, 4:], reduction="none") * kp_mask).sum() / kp_mask.sum().clamp(min=1)
    return focal, l_size, l_off, l_kp


# --------------------------------------------------------------------------- export
def export(model, out_dir, ref_image, w, h):
    """ONNX + a reference (fixed input, PyTorch outputs) for the cv::dnn agreement test."""
    model.eval()
    onnx_path = os.path.join(out_dir, "cone_centernet.onnx")
    dummy = torch.zeros(1, 3, h, w)
    torch.onnx.export(model, dummy, onnx_path, input_names=["image"],
                      output_names=["heatmap", "size", "offset", "keypoints"], opset_version=11,
                      do_constant_folding=True)
    import onnx
    onnx.checker.check_model(onnx.load(onnx_path))
    # Reference: a held-back test image (raw BGR bytes) and every output value.
    ref_image.tofile(os.path.join(out_dir, "cone_centernet_reference_input.u8"))
    x = torch.from_numpy(np.ascontiguousarray(ref_image.transpose(2, 0, 1))).float().unsqueeze(0) / 255.0
    with torch.no_grad():
        outs = model(x)
    with open(os.path.join(out_dir, "cone_centernet_reference.txt"), "w") as idx:
        idx.write(f"input cone_centernet_reference_input.u8 {h} {w} 3\n")
        with open(os.path.join(out_dir, "cone_centernet_reference_output.f32"), "wb") as f:
            for name, t in zip(["heatmap", "size", "offset", "keypoints"], outs):
                a = t[0].numpy().astype("<f4")
                idx.write(f"head {name} {a.shape[0]} {a.shape[1]} {a.shape[2]}\n")
                f.write(a.tobytes())
    return onnx_path, outs


# ----------------------------------------------------------------------------- main
def render_splits(fsd_dataset, data_dir, train_frames, test_frames):
    """Renders DATA/train and DATA/test with fsd-dataset (deterministic per split seed)."""
    for split, frames in (("train", train_frames), ("test", test_frames)):
        cmd = [fsd_dataset, "render", "--out", os.path.join(data_dir, split), "--split", split,
               "--frames", str(frames)]
        print("+ " + " ".join(cmd), flush=True)
        try:
            subprocess.check_call(cmd)
        except (OSError, subprocess.CalledProcessError) as e:
            sys.exit(f"error: --render: {' '.join(cmd)} failed: {e}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", required=True, help="directory with train/ and test/ from fsd-dataset render")
    ap.add_argument("--render", metavar="FSD_DATASET", default=None,
                    help="render DATA/train and DATA/test with this fsd-dataset binary first")
    ap.add_argument("--train-frames", type=int, default=1600, help="frames rendered for train/ (with --render)")
    ap.add_argument("--test-frames", type=int, default=200, help="frames rendered for test/ (with --render)")
    ap.add_argument("--out", default="data/models")
    ap.add_argument("--steps", type=int, default=1600)
    ap.add_argument("--batch", type=int, default=12)
    ap.add_argument("--crop", default="192x128", help="training crop WxH (multiple of 16)")
    ap.add_argument("--lr", type=float, default=3e-3)
    ap.add_argument("--seed", type=int, default=12)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--fsoco", default=None, help="optional FSOCO-style annotated real images (tools/train/fsoco.py)")
    ap.add_argument("--init", default=None, help="start from this state_dict (.pt), e.g. to fine-tune")
    args = ap.parse_args()
    if args.train_frames < 1 or args.test_frames < 1 or args.steps < 1:
        ap.error("--train-frames, --test-frames and --steps must be >= 1")
    if args.render:
        render_splits(args.render, args.data, args.train_frames, args.test_frames)

    torch.set_num_threads(args.threads)
    torch.manual_seed(args.seed)
    rng = np.random.default_rng(args.seed)
    cw, ch = (int(v) for v in args.crop.split("x"))
    train = RenderedSet(os.path.join(args.data, "train"))
    sets = [train]
    if args.fsoco:
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        import fsoco
        sets.append(fsoco.FsocoSet(args.fsoco, train.w, train.h))
    print(f"train {len(train)} frames, input {train.w}x{train.h}, crops {cw}x{ch}", flush=True)

    model = ConeNet()
    if args.init:
        model.load_state_dict(torch.load(args.init))
    print(f"parameters: {sum(p.numel() for p in model.parameters())}", flush=True)
    opt = torch.optim.Adam(model.parameters(), lr=args.lr)
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=args.lr, total_steps=args.steps, pct_start=0.05)
    t0 = time.time()
    for step in range(args.steps):
        model.train()
        x, heat, ign, reg, rm, km = batch(sets, rng, args.batch, cw, ch)
        focal, l_size, l_off, l_kp = losses(model(x), heat, ign, reg, rm, km)
        loss = focal + 0.1 * l_size + l_off + 0.5 * l_kp
        opt.zero_grad()
        loss.backward()
        opt.step()
        sched.step()
        if step % 50 == 0 or step == args.steps - 1:
            print(f"step {step:5d} loss {loss.item():.3f} (heat {focal.item():.3f} size {l_size.item():.3f} "
                  f"off {l_off.item():.3f} kp {l_kp.item():.3f}) {time.time() - t0:.0f} s", flush=True)

    # Held-back loss on full test frames (the figures come from fsd-dataset evaluate in C++).
    test = RenderedSet(os.path.join(args.data, "test"))
    model.eval()
    vrng = np.random.default_rng(1)
    with torch.no_grad():
        tot = np.zeros(4)
        for _ in range(10):
            x, heat, ign, reg, rm, km = batch([test], vrng, 8, test.w, test.h)
            tot += [v.item() for v in losses(model(x), heat, ign, reg, rm, km)]
    print("test losses (heat, size, offset, keypoints):", np.round(tot / 10, 4), flush=True)
    os.makedirs(args.out, exist_ok=True)
    torch.save(model.state_dict(), os.path.join(args.data, "cone_centernet.pt"))
    ref = np.asarray(test.images[0]).copy()
    path, _ = export(model, args.out, ref, train.w, train.h)
    print(f"exported {path} ({os.path.getsize(path) / 1e6:.2f} MB) in {time.time() - t0:.0f} s total", flush=True)


if __name__ == "__main__":
    main()
