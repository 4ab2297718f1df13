#!/usr/bin/python3
"""Draws the skeletons `aca perceive` found onto the depth frames it dumped.

Reads DIR/frame_NNN_depth.pgm (16-bit PGM, depth in mm) and the perceive JSON, projects the
joints (Kinect frame, m) with the Kinect v1 intrinsics (57 x 43 deg FOV, principal point at the
image centre, as core/kinect_intrinsics.hpp) and writes DIR/frame_NNN.png.
"""
import argparse
import glob
import json
import math
import os
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

W, H = 640, 480
FX = 0.5 * W / math.tan(math.radians(57.0) / 2)
FY = 0.5 * H / math.tan(math.radians(43.0) / 2)
CX, CY = W / 2 - 0.5, H / 2 - 0.5
NAMES = ["head", "shoulder_center", "r_shoulder", "r_elbow", "r_wrist", "l_shoulder", "l_elbow",
         "l_wrist", "hip_center", "r_hip", "r_knee", "r_foot", "l_hip", "l_knee", "l_foot"]
PARENT = [-1, 0, 1, 2, 3, 1, 5, 6, 1, 8, 9, 10, 8, 12, 13]


def read_pgm(path):
    with open(path, "rb") as f:
        data = f.read()
    header_end = data.index(b"\n") + 1
    return np.frombuffer(data[header_end:], dtype=">u2").reshape(H, W)


def project(p):
    x, y, z = p
    return FX * x / z + CX, FY * y / z + CY


def draw(depth, frame, out_path):
    fig, ax = plt.subplots(figsize=(8, 6))
    shown = np.where(depth > 0, depth, np.nan) / 1000.0
    im = ax.imshow(shown, cmap="viridis", vmin=0.5, vmax=5.0)
    fig.colorbar(im, ax=ax, label="depth (m)")
    title = f"frame {frame['index']}: "
    if frame["learning"]:
        title += "learning the background"
    elif frame["person_detected"]:
        title += "person detected"
        joints = frame["joints"]
        uv = [project(joints[n]["p_kinect_m"]) for n in NAMES]
        conf = [joints[n]["confidence"] for n in NAMES]
        for j, parent in enumerate(PARENT):
            if parent >= 0:
                ax.plot([uv[j][0], uv[parent][0]], [uv[j][1], uv[parent][1]], "-", color="white",
                        lw=2, alpha=0.4 + 0.6 * min(conf[j], conf[parent]))
        for j, (u, v) in enumerate(uv):
            ax.plot(u, v, "o", color="red" if conf[j] >= 0.5 else "orange", ms=6)
    else:
        title += "no person"
    ax.set_title(title)
    ax.set_xlim(0, W)
    ax.set_ylim(H, 0)
    fig.savefig(out_path, dpi=80)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--json", required=True)
    parser.add_argument("--dir", required=True)
    args = parser.parse_args()
    with open(args.json) as f:
        frames = {fr["index"]: fr for fr in json.load(f)["frames"]}
    for path in sorted(glob.glob(os.path.join(args.dir, "frame_*_depth.pgm"))):
        index = int(re.search(r"frame_(\d+)_depth", path).group(1))
        if index in frames:
            draw(read_pgm(path), frames[index], path.replace("_depth.pgm", ".png"))


if __name__ == "__main__":
    main()
