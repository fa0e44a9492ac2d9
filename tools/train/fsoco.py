#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Loader for real annotated cone images in FSOCO's bounding-box format (Supervisely JSON),
plus optional keypoints, for fine-tuning the CenterNet cone detector on a team's own data.

Layout (one FSOCO team folder, or any folder laid out the same way):

    DIR/img/<name>.jpg|png          the images
    DIR/ann/<name>.jpg.json         one annotation file per image (FSOCO names it image + ".json")

Annotation file (Supervisely, as FSOCO ships it):

    {"size": {"width": 1920, "height": 1200},
     "objects": [{"classTitle": "blue_cone", "geometryType": "rectangle",
                  "points": {"exterior": [[x0, y0], [x1, y1]], "interior": []},
                  "keypoints": [[x, y], [x, y], null, ...]}]}   <- optional, not FSOCO's

classTitle: blue_cone, yellow_cone, orange_cone (small), large_orange_cone; unknown_cone and
anything else becomes an ignore region (neither positive nor negative). "keypoints" (our
extension) lists image pixels in fsd::perception::ConeKeypointModel order: tip, for each
stripe its lower-left, lower-right, upper-left, upper-right corner, then base left, base right
(7 points for a small cone, 11 for a big one); null for a point that is not visible. Without
keypoints an object trains the heatmap, size and offset heads only.

Images are resized to the network input (like cv::dnn::blobFromImage) and kept as BGR bytes.
Needs Pillow for decoding (python3-pil; installed with apt-get if missing).
"""
import json
import os
import subprocess
import sys

import numpy as np

CLASSES = {"blue_cone": 0, "yellow_cone": 1, "orange_cone": 2, "large_orange_cone": 3}
NUM_KEYPOINTS = 11


def _pil():
    try:
        from PIL import Image
    except ImportError:
        subprocess.check_call(["apt-get", "install", "-y", "python3-pil"])
        from PIL import Image
    return Image


def parse_annotation(ann, sx, sy):
    """Supervisely JSON (dict) -> list of objects in RenderedSet's form, scaled by (sx, sy)."""
    objects = []
    for o in ann.get("objects", []):
        if o.get("geometryType", "rectangle") != "rectangle":
            continue
        (x0, y0), (x1, y1) = o["points"]["exterior"][:2]
        x0, x1 = sorted((x0, x1))
        y0, y1 = sorted((y0, y1))
        cls = CLASSES.get(o.get("classTitle"), -1)
        kps = np.full((NUM_KEYPOINTS, 2), np.nan, np.float32)
        for k, p in enumerate((o.get("keypoints") or [])[:NUM_KEYPOINTS]):
            if p is not None:
                kps[k] = (p[0] * sx, p[1] * sy)
        objects.append({"cls": max(cls, 0), "ignore": cls < 0, "range": float("nan"), "kps": kps,
                        "box": np.array([x0 * sx, y0 * sy, x1 * sx, y1 * sy], np.float32)})
    return objects


class FsocoSet:
    """Same interface as train_centernet.RenderedSet: len(), sample(i) -> (HxWx3 BGR, objects)."""

    def __init__(self, directory, width, height):
        self.w, self.h = width, height
        ann_dir, img_dir = os.path.join(directory, "ann"), os.path.join(directory, "img")
        self.items = []
        for name in sorted(os.listdir(ann_dir)):
            if not name.endswith(".json"):
                continue
            image = os.path.join(img_dir, name[:-len(".json")])
            if os.path.exists(image):
                self.items.append((image, os.path.join(ann_dir, name)))
        if not self.items:
            raise ValueError(f"{directory}: no img/<name> with ann/<name>.json pairs")
        self.cache = {}

    def __len__(self):
        return len(self.items)

    def sample(self, i):
        if i not in self.cache:
            Image = _pil()
            image_path, ann_path = self.items[i]
            img = Image.open(image_path).convert("RGB")
            sx, sy = self.w / img.width, self.h / img.height
            rgb = np.asarray(img.resize((self.w, self.h), Image.BILINEAR), dtype=np.uint8)
            with open(ann_path) as f:
                objects = parse_annotation(json.load(f), sx, sy)
            self.cache[i] = (np.ascontiguousarray(rgb[:, :, ::-1]), objects)
        return self.cache[i]


def _selftest():
    """Parses a hand-written annotation and checks classes, scaling, ignore and keypoints."""
    ann = {"size": {"width": 1920, "height": 1200}, "objects": [
        {"classTitle": "blue_cone", "geometryType": "rectangle", "points": {"exterior": [[100, 200], [140, 260]]},
         "keypoints": [[120, 200], [110, 230], None]},
        {"classTitle": "large_orange_cone", "points": {"exterior": [[500, 520], [440, 400]]}},
        {"classTitle": "unknown_cone", "points": {"exterior": [[0, 0], [10, 10]]}}]}
    objs = parse_annotation(ann, 0.5, 0.25)
    assert [o["cls"] for o in objs] == [0, 3, 0] and [o["ignore"] for o in objs] == [False, False, True]
    assert np.allclose(objs[0]["box"], [50, 50, 70, 65]) and np.allclose(objs[1]["box"], [220, 100, 250, 130])
    assert np.allclose(objs[0]["kps"][:2], [[60, 50], [55, 57.5]]) and np.isnan(objs[0]["kps"][2:]).all()
    assert np.isnan(objs[1]["kps"]).all()
    print("fsoco.py self-test passed")


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--selftest":
        _selftest()
    else:
        print(__doc__)
