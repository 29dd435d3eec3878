#!/usr/bin/env python3
"""Side-by-side BVH benchmark: `lightpath bench-trace` against Embree (../shared/tools/embree_bench.c)
on identical meshes and ray files, in one run, printing Mrays/s, build time, memory and ratios, and
checking that the hits agree.

    ../peers/venv/bin/python scripts/bench_trace_vs_embree.py [--case NAME=MESH_OR_SCENE]... [--threads 1 2]
        [--repeat 3] [--work ../bench] [--peers-python ../peers/venv/bin/python]

Needs gcc and Debian's libembree-dev (for embree_bench) and numpy + trimesh in the peers' python
(for ../shared/tools/make_bench.py); ../shared/tools/setup_peers.sh installs both. Cases default to
the Stanford bunny and MetalRoughSpheresNoTextures (1M triangles) from ../shared/scenes. Each case gets
coherent camera rays (1024x1024) and 1M random rays; each renderer runs --repeat passes per
invocation (best counts), alternating lightpath and Embree.

Hits agree when both miss, or both hit with t within 1e-4 relative (plus 1e-6 of the mesh's extent,
a few f32 ulps of its coordinates, for rays starting almost on a triangle); a different triangle at
the same t is a tie (a shared edge or vertex). The rest is counted by who found the closer hit (a
miss counts as infinitely far): lightpath's watertight test hits rays that Embree lets through cracks
between triangles (checked in f64 for sample rays: they pass within 1e-5 of an edge), so only hits
closer in Embree's answer count as lightpath errors, and make the script fail.
"""
import argparse
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(ROOT, "..", "shared")
DEFAULT_CASES = [
    "bunny=" + os.path.join(SHARED, "scenes", "stanford-bunny-ply", "bun_zipper.ply"),
    "spheres=" + os.path.join(SHARED, "scenes", "gltf", "MetalRoughSpheresNoTextures", "glTF-Binary",
                              "MetalRoughSpheresNoTextures.glb"),
]


def run_json(cmd):
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out[out.index("{"):])


def compare_hits(a_path, b_path, extent):
    """(hits closer in a, hits closer in b, ties, rays)."""
    import numpy as np
    a = np.fromfile(a_path, dtype=np.dtype([("t", "<f4"), ("prim", "<u4")]))
    b = np.fromfile(b_path, dtype=a.dtype)
    miss_a, miss_b = a["prim"] == 0xFFFFFFFF, b["prim"] == 0xFFFFFFFF
    both = ~miss_a & ~miss_b
    ta, tb = a["t"][both].astype(np.float64), b["t"][both].astype(np.float64)
    close = np.abs(ta - tb) <= 1e-4 * np.abs(tb) + 1e-6 * extent
    ties = int(np.sum(close & (a["prim"][both] != b["prim"][both])))
    closer_a = int(np.sum(~close & (ta < tb))) + int(np.sum(~miss_a & miss_b))
    closer_b = int(np.sum(~close & (tb < ta))) + int(np.sum(miss_a & ~miss_b))
    return closer_a, closer_b, ties, len(a)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", action="append", help="NAME=MESH_OR_SCENE (repeatable)")
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--work", default=os.path.join(ROOT, "..", "bench"))
    ap.add_argument("--peers-python", default=os.path.join(ROOT, "..", "peers", "venv", "bin", "python"))
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)

    subprocess.run(["cargo", "build", "--release", "-q"], check=True, cwd=ROOT)
    lightpath = os.path.join(ROOT, "target", "release", "lightpath")
    embree = os.path.join(a.work, "embree_bench")
    subprocess.run(["cc", "-O2", "-o", embree, os.path.join(SHARED, "tools", "embree_bench.c"), "-lembree3",
                    "-lpthread"], check=True)

    rows = []
    for case in a.case or DEFAULT_CASES:
        name, src = case.split("=", 1)
        out = os.path.join(a.work, name)
        if not os.path.exists(os.path.join(out, "case.json")):
            subprocess.run([a.peers_python, os.path.join(SHARED, "tools", "make_bench.py"), src, out], check=True)
        mesh = os.path.join(out, "mesh.ply")
        lo, hi = json.load(open(os.path.join(out, "case.json")))["bounds"]
        extent = max(h - l for l, h in zip(lo, hi))
        for rays_name in ["primary", "random"]:
            rays = os.path.join(out, f"rays_{rays_name}.bin")
            for threads in a.threads:
                lp_hits, em_hits = os.path.join(out, "lp_hits.bin"), os.path.join(out, "em_hits.bin")
                lp_json = os.path.join(out, "lp.json")
                common = ["--threads", str(threads), "--repeat", str(a.repeat)]
                subprocess.run([lightpath, "bench-trace", "--mesh", mesh, "--rays", rays, *common, "--hits", lp_hits,
                                "--stats-json", lp_json], check=True, capture_output=True)
                lp = json.load(open(lp_json))
                em = run_json([embree, mesh, rays, *common, "--hits", em_hits])
                rows.append((name, lp["triangles"], rays_name, threads, lp, em, compare_hits(lp_hits, em_hits, extent)))

    print(f"{'case':8} {'rays':8} {'thr':>3} {'lightpath':>10} {'embree':>10} {'ratio':>6}   {'build lp/em':>14}"
          f" {'memory lp/em':>18}  hits")
    for name, tris, rays_name, threads, lp, em, (closer_lp, closer_em, ties, n) in rows:
        print(f"{name:8} {rays_name:8} {threads:3} {lp['mrays_per_s']:8.2f}Mr {em['mrays_per_s']:8.2f}Mr "
              f"{lp['mrays_per_s'] / em['mrays_per_s']:5.2f}x   {lp['build_seconds']:5.2f}/{em['build_seconds']:5.2f}s"
              f" {lp['build_seconds'] / em['build_seconds']:4.2f}x {lp['memory_bytes'] / 2**20:6.1f}/"
              f"{em['memory_bytes'] / 2**20:6.1f}MiB {lp['memory_bytes'] / em['memory_bytes']:4.2f}x  "
              f"of {n}: {ties} ties, {closer_lp} closer in lightpath, {closer_em} closer in Embree ({tris} triangles)")
    if any(r[6][1] for r in rows):
        sys.exit("Embree found closer hits than lightpath")


if __name__ == "__main__":
    main()
