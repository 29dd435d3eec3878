#!/usr/bin/env python3
"""Participating media against Mitsuba 3's `volpath`: each scene in scripts/media/ is rendered
by Mitsuba (scalar_rgb, independent sampler, PASSES passes of SPP samples with different
seeds, whose spread gives each pixel's per-sample variance) and by lightpath (independent
sampler, --variance), and every pixel-channel is z-tested against both standard errors.

    ../peers/venv/bin/python scripts/media_vs_mitsuba.py [--passes 256] [--spp 64] [--lp-spp 8192]

Needs the peers' venv (Mitsuba 3, numpy, OpenEXR; ../shared/tools/setup_peers.sh) and a
release build of lightpath. A z above 4 in more than a few pixel-channels of the 3840 of each
scene, or an image-mean z above 4, is a disagreement to look into.
"""
import argparse
import glob
import os
import subprocess
import tempfile

import Imath
import mitsuba as mi
import numpy as np
import OpenEXR

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def read_exr(path):
    f = OpenEXR.InputFile(path)
    dw = f.header()["dataWindow"]
    w, h = dw.max.x + 1, dw.max.y + 1
    ch = lambda n: np.frombuffer(f.channel(n, Imath.PixelType(Imath.PixelType.FLOAT)), np.float32).reshape(h, w)
    mean = np.stack([ch(c) for c in "RGB"], -1)
    var = np.stack([ch("sample_variance." + c) for c in "RGB"], -1)
    return mean, var


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--passes", type=int, default=256)
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--lp-spp", type=int, default=8192)
    ap.add_argument("--lightpath", default=os.path.join(ROOT, "target", "release", "lightpath"))
    args = ap.parse_args()
    mi.set_variant("scalar_rgb")
    for path in sorted(glob.glob(os.path.join(ROOT, "scripts", "media", "*.xml"))):
        scene = mi.load_file(path)
        passes = np.stack([np.array(mi.render(scene, spp=args.spp, seed=i))[..., :3] for i in range(args.passes)])
        m_mean, m_var = passes.mean(0), passes.var(0, ddof=1) * args.spp
        m_n = args.passes * args.spp
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "lp.exr")
            subprocess.run([args.lightpath, "render", path, "--spp", str(args.lp_spp), "--sampler", "independent",
                            "--variance", "-o", out], check=True, capture_output=True)
            l_mean, l_var = read_exr(out)
        se = np.sqrt(m_var / m_n + l_var / args.lp_spp)
        # Pixels both see as constant (the environment) have no variance: allow rounding.
        z = np.abs(l_mean - m_mean) / np.maximum(se, 1e-5 + 1e-4 * np.abs(m_mean))
        diff = (l_mean - m_mean).mean((0, 1))
        se_mean = np.sqrt((se ** 2).sum((0, 1))) / (se.shape[0] * se.shape[1])
        print(f"{os.path.basename(path)}: image mean lightpath {l_mean.mean((0, 1))}, Mitsuba {m_mean.mean((0, 1))}, "
              f"z {diff / se_mean}; pixel-channels with |z| > 4: {(z > 4).sum()} of {z.size}, max |z| {z.max():.2f}")


if __name__ == "__main__":
    main()
