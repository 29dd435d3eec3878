#!/usr/bin/env python3
"""Side-by-side render benchmark: lightpath against Mitsuba 3 (scalar_rgb, llvm_ad_rgb) on the
same Mitsuba XML scene, in one run, printing samples per second and ratios.

    python3 scripts/bench_vs_mitsuba.py [--scene ../shared/references/cornell/scene.xml]
        [--spp 64] [--res 512] [--max-depth 16] [--threads 2] [--repeat 3]
        [--peers-python ../peers/venv/bin/python] [--flattened]

Mitsuba comes from `../shared/tools/setup_peers.sh VENV` (the peers' venv python is passed with
--peers-python). Each renderer runs --repeat times, alternating, and the best run counts.
The scene's max_depth is set through a temporary copy with the <default> values substituted,
so both renderers read the identical file. With --flattened, lightpath also runs with
--flatten-instances (each instance copied into world space under one BVH), and the summary
gives both lightpath runs' BVH build time and acceleration memory.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TOOLS = os.path.join(ROOT, "..", "shared", "tools")


def run_json(cmd, env=None):
    out = subprocess.run(cmd, check=True, capture_output=True, text=True, env=env)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", default=os.path.join(ROOT, "..", "shared", "references", "cornell", "scene.xml"))
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--res", type=int, default=512)
    ap.add_argument("--max-depth", type=int, default=16)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--peers-python", default=os.path.join(ROOT, "..", "peers", "venv", "bin", "python"))
    ap.add_argument("--flattened", action="store_true", help="also run lightpath with --flatten-instances")
    a = ap.parse_args()

    subprocess.run(["cargo", "build", "--release", "-q"], check=True, cwd=ROOT)
    exe = os.path.join(ROOT, "target", "release", "lightpath")
    # A copy of the scene beside the original (so relative mesh paths still resolve) with the
    # requested max_depth, read by both renderers.
    src = open(a.scene).read()
    text = re.sub(r'(<integer name="max_depth" value=")[^"]*(")', rf"\g<1>{a.max_depth}\g<2>", src)
    fd, scene = tempfile.mkstemp(suffix=".xml", dir=os.path.dirname(os.path.abspath(a.scene)))
    os.write(fd, text.encode())
    os.close(fd)
    env = dict(os.environ, DRJIT_LIBLLVM_PATH="/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1")
    lightpath_runs = {"lightpath": []}
    if a.flattened:
        lightpath_runs["lightpath flattened"] = ["--flatten-instances"]
    results = {k: [] for k in lightpath_runs}
    results.update({"mitsuba scalar_rgb": [], "mitsuba llvm_ad_rgb": []})
    accel = {}
    try:
        with tempfile.TemporaryDirectory() as tmp:
            for _ in range(a.repeat):
                stats = os.path.join(tmp, "stats.json")
                for name, extra in lightpath_runs.items():
                    subprocess.run([exe, "render", scene, "--spp", str(a.spp), "--width", str(a.res), "--height",
                                    str(a.res), "--threads", str(a.threads), "--out", os.path.join(tmp, "lp.exr"),
                                    "--stats-json", stats, "--quiet"] + extra, check=True)
                    st = json.load(open(stats))
                    results[name].append(st["samples_per_second"])
                    build = min(st["build_seconds"], accel.get(name, (1e30, 0))[0])
                    accel[name] = (build, st["accel_memory_bytes"])
                for variant in ["scalar_rgb", "llvm_ad_rgb"]:
                    out = run_json([a.peers_python, os.path.join(TOOLS, "mitsuba_render.py"), scene, "--out",
                                    os.path.join(tmp, "m.exr"), "--variant", variant, "--spp", str(a.spp), "--resx",
                                    str(a.res), "--resy", str(a.res), "--threads", str(a.threads)], env=env)
                    # The JSON line can follow a warning's colour codes on the same line.
                    line = [l[l.index('{"'):] for l in out.stdout.splitlines() if '{"' in l][-1]
                    results["mitsuba " + variant].append(json.loads(line)["samples_per_second"])
    finally:
        os.remove(scene)
    best = {k: max(v) for k, v in results.items()}
    print(f"scene {os.path.basename(os.path.dirname(os.path.abspath(a.scene)))} {a.res}x{a.res}, {a.spp} spp, "
          f"max_depth {a.max_depth}, {a.threads} threads, best of {a.repeat}")
    for k, v in best.items():
        print(f"  {k:22s} {v / 1e6:8.3f} Msamples/s   lightpath / this = {best['lightpath'] / v:6.2f}x")
    for k, (build, memory) in accel.items():
        print(f"  {k:22s} BVH build {build:7.3f} s, {memory / 2**20:9.1f} MiB")
    json.dump({"best_samples_per_second": best, "runs": results, "accel": accel}, sys.stdout)
    print()


if __name__ == "__main__":
    main()
