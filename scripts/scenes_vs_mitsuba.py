#!/usr/bin/env python3
"""Small scenes against Mitsuba 3: each scene of a set is rendered by Mitsuba (independent
sampler, PASSES passes of SPP samples with different seeds, whose spread gives each pixel's
per-sample variance) and by lightpath (independent sampler, --variance), and every
pixel-channel is z-tested against both standard errors.

    ../peers/venv/bin/python scripts/scenes_vs_mitsuba.py [--set media|surfaces|plugins|pbrt|sensors] [--passes 256] [--spp 64] [--lp-spp 8192] [--scenes NAME ...] [--variant V]

Sets: `media` (scripts/media/, participating media against `volpath`, in `scalar_rgb`), `sensors`
(scripts/sensors/, the measuring sensors, one pixel each),
`surfaces` (scripts/surfaces/, BSDFs, emitters, shapes and textures that the shared
references do not exercise, in `llvm_ad_rgb` like the references: Mitsuba's scalar variants
splat through a 31-step staircase of the reconstruction filter, sampled at each step's inner
end, so their non-box filters are wider than the filter's formula) and `plugins`
(scripts/plugins/, plugins such as the differentiable integrators of `mitsuba.ad`, which need
`llvm_ad_rgb`) and `pbrt` (scripts/pbrt/, pbrt-v4 files, which lightpath renders, each beside
the Mitsuba file that writes the same scene, which Mitsuba renders, in `llvm_ad_rgb`).
Mitsuba 3.9.1's `llvm_ad_rgb` can crash (a segmentation fault) on curve scenes once its kernel
cache holds kernels of an earlier crashed run: remove ~/.drjit and run again, or render the
box-filtered scenes with `--variant scalar_rgb`. Set DRJIT_LIBLLVM_PATH if Dr.Jit cannot find libLLVM.

The heterogeneous scenes' grids (`.vol` files) and the surfaces' images (`.png`), meshes
(`.obj`, `.ply`), curves (`.txt`), environment maps (`.exr`) and measured BSDFs (`.bsdf`) are written by this script, next to copies of the scenes in a temporary
directory (`write_grids`, `write_images`, `write_meshes`, `write_curves`, `write_skies`, `write_measured`).

Needs the peers' venv (Mitsuba 3, numpy, OpenEXR; ../shared/tools/setup_peers.sh) and a
release build of lightpath. A z above 4 in more than a few pixel-channels of the 3840 of each
scene, or an image-mean z above 4, is a disagreement to look into.
"""
import argparse
import glob
import os
import shutil
import struct
import subprocess
import tempfile
import zlib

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


def write_vol(path, values, bbox=(0, 0, 0, 1, 1, 1)):
    """Mitsuba's .vol format: "VOL", version 3, float32 encoding, x/y/z resolution, channels,
    the box, then values x fastest; `values` is indexed [z, y, x, channel]."""
    z, y, x, c = values.shape
    with open(path, "wb") as f:
        f.write(b"VOL" + bytes([3]) + struct.pack("<5i", 1, x, y, z, c) + struct.pack("<6f", *bbox))
        f.write(values.astype("<f4").tobytes())


def write_grids(directory):
    """The grids the heterogeneous scenes read, sampled at cell centres."""
    def centres(n):
        t = (np.arange(n) + 0.5) / n
        return np.meshgrid(t, t, t, indexing="ij")  # [z, y, x]
    z, y, x = centres(24)
    r = np.sqrt((x - 0.5) ** 2 + (y - 0.45) ** 2 + (z - 0.5) ** 2)
    density = np.clip(1 - r / 0.5, 0, 1) * (0.6 + 0.4 * np.sin(9 * x) * np.sin(7 * y) * np.sin(5 * z))
    write_vol(os.path.join(directory, "density.vol"), density[..., None])
    z, y, x = centres(64)
    puffs = np.random.default_rng(1).uniform(0.2, 0.8, (6, 3))
    sparse = sum(np.exp(-((x - c[0]) ** 2 + (y - c[1]) ** 2 + (z - c[2]) ** 2) / (2 * 0.04 ** 2)) for c in puffs)
    sparse += 0.02 * (0.5 + 0.5 * np.sin(20 * x) * np.sin(17 * y))
    write_vol(os.path.join(directory, "sparse.vol"), sparse[..., None])
    z, y, x = centres(12)
    sigma = np.stack([0.3 + x, 0.2 + 0.8 * y * y, 0.1 + 1.2 * (1 - z)], -1) * (0.5 + 0.5 * np.cos(6 * x * y))[..., None]
    write_vol(os.path.join(directory, "sigma_rgb.vol"), sigma)
    z, y, x = centres(10)
    albedo = np.stack([0.95 - 0.5 * x, 0.5 + 0.4 * y, 0.2 + 0.7 * z * x], -1)
    write_vol(os.path.join(directory, "albedo.vol"), albedo, bbox=(-1, -0.6, -0.6, 1, 0.6, 0.6))


def write_png(path, rgb):
    """An 8-bit grey, RGB or RGBA PNG of `rgb` (values in [0, 1], indexed [y, x, channel])."""
    h, w, c = rgb.shape
    raw = b"".join(b"\x00" + row.tobytes() for row in np.round(np.clip(rgb, 0, 1) * 255).astype(np.uint8))
    chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, {1: 0, 3: 2, 4: 6}[c], 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def write_images(directory):
    """The surfaces' textures: a height field of round bumps, the normal map of another, and a
    colour image."""
    t = (np.arange(64) + 0.5) / 64
    y, x = np.meshgrid(t, t, indexing="ij")
    height = 0.5 + 0.5 * np.sin(12 * np.pi * x) * np.sin(8 * np.pi * y)
    write_png(os.path.join(directory, "height.png"), np.repeat(height[..., None], 3, -1))
    h = np.sin(6 * np.pi * x) * np.cos(4 * np.pi * y)
    gx, gy = np.gradient(h, 1 / 64)
    n = np.stack([-0.05 * gx, -0.05 * gy, np.ones_like(h)], -1)
    write_png(os.path.join(directory, "normals.png"), 0.5 + 0.5 * n / np.linalg.norm(n, axis=-1, keepdims=True))
    t = (np.arange(16) + 0.5) / 16
    y, x = np.meshgrid(t, t, indexing="ij")
    write_png(os.path.join(directory, "colours.png"), np.stack([x, y, 0.5 + 0.5 * np.sin(9 * x * y)], -1) * 0.9)
    # One channel (a grey PNG) and an RGBA PNG whose alpha is a disc.
    write_png(os.path.join(directory, "grey.png"), (0.2 + 0.7 * x * (1 - y))[..., None])
    disc = (np.hypot(x - 0.5, y - 0.5) < 0.4).astype(float) * 0.8 + 0.1
    write_png(os.path.join(directory, "cutout.png"), np.stack([0.9 * y, 0.5 + 0.0 * x, 0.9 * x, disc], -1))
    # A float image: an EXR with values above 1.
    header = OpenEXR.Header(16, 16)
    header["channels"] = {c: Imath.Channel(Imath.PixelType(Imath.PixelType.FLOAT)) for c in "RGB"}
    out = OpenEXR.OutputFile(os.path.join(directory, "bright.exr"), header)
    out.writePixels({c: (v * 1.6).astype(np.float32).tobytes() for c, v in zip("RGB", (x, 1 - x, y))})
    out.close()


def write_meshes(directory):
    """A wavy sheet (24 × 16 quads) with smooth normals, texture coordinates and vertex
    colours, as an OBJ file (v/vt/vn) and a binary little-endian PLY file (normals, u/v and
    float colours: Mitsuba reads 8-bit ones as 0–255, unnormalised)."""
    nu, nv = 24, 16
    u, v = np.meshgrid(np.linspace(0, 1, nu + 1), np.linspace(0, 1, nv + 1), indexing="ij")
    p = np.stack([u - 0.5, v - 0.5, 0.08 * np.sin(2 * np.pi * 2 * u) * np.cos(2 * np.pi * 1.5 * v)], -1)
    du = np.gradient(p, axis=0)
    dv = np.gradient(p, axis=1)
    n = np.cross(du, dv)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    colour = np.stack([u, 0.3 + 0.5 * v, 1 - u * v], -1)
    idx = lambda i, j: i * (nv + 1) + j
    faces = [(idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)) for i in range(nu) for j in range(nv)]
    P, N, U, C = p.reshape(-1, 3), n.reshape(-1, 3), np.stack([u, v], -1).reshape(-1, 2), colour.reshape(-1, 3)
    with open(os.path.join(directory, "sheet.obj"), "w") as f:
        f.writelines(f"v {x:.6f} {y:.6f} {z:.6f}\n" for x, y, z in P)
        f.writelines(f"vt {a:.6f} {b:.6f}\n" for a, b in U)
        f.writelines(f"vn {x:.6f} {y:.6f} {z:.6f}\n" for x, y, z in N)
        f.writelines("f " + " ".join(f"{k + 1}/{k + 1}/{k + 1}" for k in q) + "\n" for q in faces)
    header = (f"ply\nformat binary_little_endian 1.0\nelement vertex {len(P)}\n"
              "property float x\nproperty float y\nproperty float z\n"
              "property float nx\nproperty float ny\nproperty float nz\n"
              "property float u\nproperty float v\n"
              "property float red\nproperty float green\nproperty float blue\n"
              f"element face {2 * len(faces)}\nproperty list uchar int vertex_indices\nend_header\n")
    with open(os.path.join(directory, "sheet.ply"), "wb") as f:
        f.write(header.encode())
        for k in range(len(P)):
            f.write(struct.pack("<11f", *P[k], *N[k], *U[k], *C[k]))
        for a, b, c, d in faces:
            f.write(struct.pack("<B3i", 3, a, b, c) + struct.pack("<B3i", 3, a, c, d))


def write_exr(path, rgb):
    """A float RGB EXR of `rgb` (indexed [y, x, channel])."""
    h, w, _ = rgb.shape
    header = OpenEXR.Header(w, h)
    header["channels"] = {c: Imath.Channel(Imath.PixelType(Imath.PixelType.FLOAT)) for c in "RGB"}
    f = OpenEXR.OutputFile(path, header)
    f.writePixels({c: rgb[..., i].astype(np.float32).tobytes() for i, c in enumerate("RGB")})
    f.close()


def sky(d):
    """An environment's radiance by direction (world space, y up): a lobe toward +x, up and
    front, over gradients along all three axes, so that a turned or mirrored map shows."""
    s = np.array([1.0, 0.6, 0.4]) / np.linalg.norm([1.0, 0.6, 0.4])
    lobe = np.clip(d @ s, 0, None) ** 8
    return np.stack([0.3 + 2.5 * lobe + 0.2 * d[..., 2], 0.4 + 0.3 * d[..., 1] + lobe, 0.5 + 0.4 * d[..., 0]], -1)


def write_skies(directory):
    """The same environment twice: Mitsuba's latitude-longitude map (u = atan2(x, −z)/2π mod 1,
    v = acos(y)/π, y up, as Mitsuba 3's `envmap` looks it up) and pbrt-v4's equal-area octahedral
    map (Clarberg's square-to-sphere map, z up; scripts/pbrt/envmap.pbrt turns it by
    Rotate −90 about x), each sampled at its pixel centres."""
    h = 1024
    v, u = np.meshgrid((np.arange(h) + 0.5) / h, (np.arange(2 * h) + 0.5) / (2 * h), indexing="ij")
    theta, phi = np.pi * v, 2 * np.pi * u
    d = np.stack([np.sin(theta) * np.sin(phi), np.cos(theta), -np.sin(theta) * np.cos(phi)], -1)
    write_exr(os.path.join(directory, "sky_latlong.exr"), sky(d))
    n = 1024
    y, x = np.meshgrid((np.arange(n) + 0.5) / n, (np.arange(n) + 0.5) / n, indexing="ij")
    a, b = 2 * x - 1, 2 * y - 1
    dist = 1 - (np.abs(a) + np.abs(b))
    r = 1 - np.abs(dist)
    phi = np.where(r == 0, 1, (np.abs(b) - np.abs(a)) / np.where(r == 0, 1, r) + 1) * np.pi / 4
    z = np.copysign(1 - r * r, dist)
    k = r * np.sqrt(np.clip(2 - r * r, 0, None))
    light = np.stack([np.copysign(np.cos(phi), a) * k, np.copysign(np.sin(phi), b) * k, z], -1)
    # Rotate −90° about x: (x, y, z) → (x, z, −y) carries the map's z to +y.
    world = np.stack([light[..., 0], light[..., 2], -light[..., 1]], -1)
    write_exr(os.path.join(directory, "sky_equalarea.exr"), sky(world))


def write_curves(directory):
    """Mitsuba curve files (`x y z radius` per line, an empty line between curves): bent
    B-spline strands of varying radius, thick fibres, and a polyline of straight pieces."""
    rng = np.random.default_rng(3)
    with open(os.path.join(directory, "strands.txt"), "w") as f:
        for k in range(7):
            x0 = -0.9 + 0.3 * k
            for i in range(7):
                t = i / 6
                x = x0 + 0.25 * np.sin(3 * t + k) + 0.05 * rng.standard_normal()
                y = -0.8 + 1.6 * t
                z = 0.3 * np.cos(4 * t + 0.5 * k)
                f.write(f"{x:.6f} {y:.6f} {z:.6f} {0.035 + 0.025 * np.sin(5 * t + k) ** 2:.6f}\n")
            f.write("\n")
    # Thick fibres for the hair BSDF, several pixels across: its azimuthal lobes in view.
    with open(os.path.join(directory, "fibres.txt"), "w") as f:
        for k in range(4):
            for i in range(6):
                t = i / 5
                f.write(f"{-0.75 + 0.5 * k + 0.2 * np.sin(2.5 * t + k):.6f} {-0.9 + 1.8 * t:.6f} "
                        f"{0.25 * np.sin(3 * t + 2 * k):.6f} {0.1 + 0.03 * np.cos(4 * t + k):.6f}\n")
            f.write("\n")
    with open(os.path.join(directory, "wire.txt"), "w") as f:
        for i in range(9):
            t = i / 8
            f.write(f"{-1 + 2 * t:.6f} {0.55 * np.sin(7 * t):.6f} {0.4 - 0.3 * t:.6f} {0.05 + 0.03 * t:.6f}\n")
    write_pbrt_curves(directory)


def write_pbrt_curves(directory):
    """The curves of scripts/pbrt/curves.pbrt and hair.pbrt as Mitsuba B-spline files: cubic
    B-splines of constant width as they are (radius width/2), the quadratic Bézier (width0 to
    width1) elevated to a cubic and written as the uniform B-spline of the same curve and
    radius."""
    import re
    text = open(os.path.join(ROOT, "scripts", "pbrt", "curves.pbrt")).read()
    shapes = re.findall(r'Shape "curve"(.*?)"point3 P" \[([^\]]*)\]', text, re.S)
    # A cubic Bézier's control points (rows) as a uniform B-spline's.
    to_bspline = np.array([[6, -7, 2, 0], [0, 2, -1, 0], [0, -1, 2, 0], [0, 2, -7, 6]], float)
    with open(os.path.join(directory, "pbrt_strands.txt"), "w") as strands, \
            open(os.path.join(directory, "pbrt_bezier.txt"), "w") as bezier:
        for params, points in shapes:
            p = np.array(points.split(), float).reshape(-1, 3)
            if '"bspline"' in params:
                w = float(re.search(r'"float width" ([0-9.]+)', params).group(1))
                strands.writelines(f"{x} {y} {z} {w / 2}\n" for x, y, z in p)
                strands.write("\n")
            else:
                w0, w1 = (float(re.search(rf'"float {n}" ([0-9.]+)', params).group(1)) for n in ("width0", "width1"))
                q0, q1, q2 = p
                cubic = np.array([q0, q0 + 2 / 3 * (q1 - q0), q2 + 2 / 3 * (q1 - q2), q2])
                radii = np.array([w0 + (w1 - w0) * k / 3 for k in range(4)]) / 2
                for c, r in zip(to_bspline @ cubic, to_bspline @ radii):
                    bezier.write(f"{c[0]} {c[1]} {c[2]} {r}\n")
    # scripts/pbrt/hair.pbrt: one B-spline of constant width per material, a file each.
    text = open(os.path.join(ROOT, "scripts", "pbrt", "hair.pbrt")).read()
    for k, (params, points) in enumerate(re.findall(r'Shape "curve"(.*?)"point3 P" \[([^\]]*)\]', text, re.S)):
        w = float(re.search(r'"float width" ([0-9.]+)', params).group(1))
        with open(os.path.join(directory, f"pbrt_hair_{k}.txt"), "w") as f:
            f.writelines(f"{x} {y} {z} {w / 2}\n" for x, y, z in np.array(points.split(), float).reshape(-1, 3))


def ggx_measured(path, ax, ay, phis, thetas, n=32):
    """A measured-BSDF file (RGL's format, written by Mitsuba's own tensor_io) tabulating GGX
    of roughness (ax, ay): D, σ and the visible normals exactly, for viewing directions at
    `phis` × `thetas` (isotropic when one azimuth, whose half vectors are then relative to the
    view's), and a smooth made-up RGB reflectance over sample space with its luminance."""
    from mitsuba.python import tensor_io
    u = np.linspace(0.0, 1.0, n)
    ux, uy = np.meshgrid(u, u)
    th, ph = ux ** 2 * np.pi / 2, (2 * uy - 1) * np.pi
    iso = len(phis) == 1

    def ndf(m):
        return 1.0 / (np.pi * ax * ay * (m[0] ** 2 / ax ** 2 + m[1] ** 2 / ay ** 2 + m[2] ** 2) ** 2)

    def sigma(w):
        a2 = (w[0] ** 2 * ax ** 2 + w[1] ** 2 * ay ** 2) / np.maximum(w[2], 1e-9) ** 2
        return np.where(w[2] > 0, w[2] * (1 + (np.sqrt(1 + a2) - 1) / 2), 0.0)

    def direction(t, p):
        return np.stack([np.cos(p) * np.sin(t), np.sin(p) * np.sin(t), np.cos(t)])

    vndf, rgb = [], []
    for po in phis:
        for to in thetas:
            wo = direction(to, po)
            m = direction(th, ph + (po if iso else 0.0))
            vndf.append(ndf(m) * np.maximum(0, np.tensordot(wo, m, 1)) / sigma(wo) * 2 * np.pi ** 2 * ux * np.sin(th))
            rgb.append([0.7 * (1 - 0.4 * ux) * (0.8 + 0.2 * np.cos(to)), 0.4 + 0.3 * uy * ux + 0.1 * np.cos(po),
                        0.2 + 0.15 * np.sin(3 * ux + to)])
    shape = (len(phis), len(thetas), n, n)
    rgb = np.array(rgb, dtype=np.float32).reshape(shape[:2] + (3, n, n))
    luminance = 0.2126 * rgb[:, :, 0] + 0.7152 * rgb[:, :, 1] + 0.0722 * rgb[:, :, 2] + 0.01
    f32 = lambda a: np.ascontiguousarray(a, dtype=np.float32)
    tensor_io.write(path, description="synthetic GGX", jacobian=np.array([1], dtype=np.uint8),
                    theta_i=f32(thetas), phi_i=f32(phis), ndf=f32(ndf(direction(th, ph))),
                    sigma=f32(sigma(direction(th, ph))), vndf=f32(np.array(vndf).reshape(shape)),
                    luminance=f32(luminance), rgb=f32(rgb))


def write_measured(directory):
    thetas = (np.linspace(0, 0.95, 8) ** 2 * np.pi / 2)
    ggx_measured(os.path.join(directory, "measured_iso.bsdf"), 0.3, 0.3, [0.0], thetas)
    ggx_measured(os.path.join(directory, "measured_aniso.bsdf"), 0.15, 0.5, np.linspace(-np.pi, np.pi, 9), thetas)
    # Half the azimuths (Mitsuba's reduction 2): GGX is symmetric under a turn by π.
    ggx_measured(os.path.join(directory, "measured_half.bsdf"), 0.5, 0.2, np.linspace(-np.pi, 0, 5), thetas)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--set", choices=["media", "surfaces", "plugins", "pbrt", "sensors"], default="media")
    ap.add_argument("--passes", type=int, default=256)
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--lp-spp", type=int, default=8192)
    ap.add_argument("--scenes", nargs="*", help="scene names (without .xml) to run; default all")
    ap.add_argument("--lightpath", default=os.path.join(ROOT, "target", "release", "lightpath"))
    ap.add_argument("--save", metavar="DIR", help="write each scene's means and z-values there (NAME.npz)")
    ap.add_argument("--variant", help="Mitsuba variant (default scalar_rgb for media, else llvm_ad_rgb; "
                    "scalar_rgb is right for box-filtered scenes, where llvm_ad_rgb crashes)")
    args = ap.parse_args()
    mi.set_variant(args.variant or ("scalar_rgb" if args.set == "media" else "llvm_ad_rgb"))
    scenes = tempfile.mkdtemp()
    write_grids(scenes)
    write_images(scenes)
    write_meshes(scenes)
    write_curves(scenes)
    write_skies(scenes)
    write_measured(scenes)
    for source in sorted(glob.glob(os.path.join(ROOT, "scripts", args.set, "*.xml"))):
        if args.scenes and os.path.basename(source)[:-4] not in args.scenes:
            continue
        path = shutil.copy(source, scenes)
        scene = mi.load_file(path)
        # A pbrt-v4 form beside the Mitsuba file is what lightpath renders.
        pbrt = source[:-4] + ".pbrt"
        lp_path = shutil.copy(pbrt, scenes) if os.path.exists(pbrt) else path
        passes = np.stack([np.array(mi.render(scene, spp=args.spp, seed=i))[..., :3] for i in range(args.passes)])
        m_mean, m_var = passes.mean(0), passes.var(0, ddof=1) * args.spp
        m_n = args.passes * args.spp
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "lp.exr")
            subprocess.run([args.lightpath, "render", lp_path, "--spp", str(args.lp_spp), "--sampler", "independent",
                            "--variance", "-o", out], check=True, capture_output=True)
            l_mean, l_var = read_exr(out)
        se = np.sqrt(m_var / m_n + l_var / args.lp_spp)
        # Pixels both see as constant (the environment) have no variance: allow rounding.
        z = np.abs(l_mean - m_mean) / np.maximum(se, 1e-5 + 1e-4 * np.abs(m_mean))
        if args.save:
            os.makedirs(args.save, exist_ok=True)
            np.savez(os.path.join(args.save, os.path.basename(source)[:-4]), lightpath=l_mean, mitsuba=m_mean,
                     z=(l_mean - m_mean) / np.maximum(se, 1e-5 + 1e-4 * np.abs(m_mean)))
        diff = (l_mean - m_mean).mean((0, 1))
        se_mean = np.sqrt((se ** 2).sum((0, 1))) / (se.shape[0] * se.shape[1])
        print(f"{os.path.basename(lp_path)}: image mean lightpath {l_mean.mean((0, 1))}, Mitsuba {m_mean.mean((0, 1))}, "
              f"z {diff / se_mean}; pixel-channels with |z| > 4: {(z > 4).sum()} of {z.size}, max |z| {z.max():.2f}")
    shutil.rmtree(scenes)


if __name__ == "__main__":
    main()
