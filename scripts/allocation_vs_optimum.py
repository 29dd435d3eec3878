#!/usr/bin/env python3
"""How close a render's sample allocation comes to the optimum, on a Mitsuba reference scene.

    ../peers/venv/bin/python scripts/allocation_vs_optimum.py SCENE RENDER.exr

RENDER.exr is a lightpath render of ../shared/references/SCENE/scene.xml with `--sample-count`
(for example `--sampler independent --mean-spp 256 --spp 16384 --sample-count`). With v the
reference's per-sample relative variance per pixel (ref_var / (ref² + 0.01), averaged over
channels), a pixel given n samples contributes v/n to the expected relMSE. The script prints
that expectation for the render's counts, and the optimum n ∝ √v (at the same mean count) for
4×4 blocks, 2×2 blocks and single pixels, each relative to a uniform allocation.
"""
import os
import sys

import Imath
import numpy as np
import OpenEXR

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "..", "shared", "tools"))
from imgcompare import read_rgb  # noqa: E402


def sample_counts(path):
    f = OpenEXR.InputFile(path)
    window = f.header()["dataWindow"]
    w, h = window.max.x - window.min.x + 1, window.max.y - window.min.y + 1
    channel = next(c for c in f.header()["channels"] if "count" in c)
    raw = f.channel(channel, Imath.PixelType(Imath.PixelType.UINT))
    return np.frombuffer(raw, dtype=np.uint32).reshape(h, w).astype(float)


def optimum(v, block):
    """(mean √v)² / mean v over blocks of block × block pixels: the optimum's relMSE over uniform's."""
    h, w = (v.shape[0] // block) * block, (v.shape[1] // block) * block
    vb = v[:h, :w].reshape(h // block, block, w // block, block).mean(axis=(1, 3))
    return np.sqrt(vb).mean() ** 2 / vb.mean()


def main():
    scene, render = sys.argv[1], sys.argv[2]
    folder = os.path.join(ROOT, "..", "shared", "references", scene)
    ref, var = read_rgb(os.path.join(folder, "ref.exr")), read_rgb(os.path.join(folder, "ref_var.exr"))
    v = (var / (ref**2 + 1e-2)).mean(axis=2)
    n = sample_counts(render)
    uniform = v.mean() / n.mean()
    print(f"{scene}: mean {n.mean():.1f} spp; expected relMSE over uniform's: this allocation "
          f"{(v / n).mean() / uniform:.3f}, optimum for 4x4 blocks {optimum(v, 4):.3f}, "
          f"2x2 blocks {optimum(v, 2):.3f}, pixels {optimum(v, 1):.3f}")


if __name__ == "__main__":
    main()
