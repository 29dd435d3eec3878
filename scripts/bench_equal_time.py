#!/usr/bin/env python3
"""Samples per second and equal-time error, lightpath against Mitsuba 3 (scalar_rgb, llvm_ad_rgb), on
Mitsuba reference scenes at their own resolution, in one run.

    python3 scripts/bench_equal_time.py [--scenes veach_mis envmap] [--seconds 10] [--threads 2]
        [--peers-python ../peers/venv/bin/python]

For each scene and renderer: a short render measures samples per second; then each renderer renders
with the spp that fills --seconds at that rate, and the image's relMSE against the scene's 32k-spp
Mitsuba reference (`../shared/tools/imgcompare.py relmse`) is printed with the ratios.
"""
import argparse
import json
import os
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(ROOT, "..", "shared")
TOOLS = os.path.join(SHARED, "tools")
ENV = dict(os.environ, DRJIT_LIBLLVM_PATH="/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1")


def lightpath(exe, scene, spp, threads, out):
    stats = out + ".json"
    subprocess.run([exe, "render", scene, "--spp", str(spp), "--threads", str(threads), "--out", out,
                    "--stats-json", stats, "--quiet"], check=True)
    return json.load(open(stats))["samples_per_second"]


def mitsuba(py, variant, scene, spp, threads, out, res):
    r = subprocess.run([py, os.path.join(TOOLS, "mitsuba_render.py"), scene, "--out", out, "--variant", variant,
                        "--spp", str(spp), "--resx", str(res[0]), "--resy", str(res[1]), "--threads", str(threads)],
                       check=True, capture_output=True, text=True, env=ENV)
    return json.loads([l for l in r.stdout.splitlines() if l.startswith("{")][-1])["samples_per_second"]


def relmse(py, img, ref):
    r = subprocess.run([py, os.path.join(TOOLS, "imgcompare.py"), "relmse", img, ref], check=True,
                       capture_output=True, text=True)
    return float(r.stdout.split()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenes", nargs="+", default=["veach_mis", "envmap"])
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--peers-python", default=os.path.join(ROOT, "..", "peers", "venv", "bin", "python"))
    a = ap.parse_args()
    subprocess.run(["cargo", "build", "--release", "-q"], check=True, cwd=ROOT)
    exe = os.path.join(ROOT, "target", "release", "lightpath")
    py = a.peers_python
    with tempfile.TemporaryDirectory() as tmp:
        for name in a.scenes:
            folder = os.path.join(SHARED, "references", name)
            scene, ref = os.path.join(folder, "scene.xml"), os.path.join(folder, "ref.exr")
            meta = json.load(open(os.path.join(folder, "ref.json")))
            res = (meta["width"], meta["height"])
            pixels = res[0] * res[1]
            renderers = {
                "lightpath": lambda spp, out: lightpath(exe, scene, spp, a.threads, out),
                "mitsuba scalar_rgb": lambda spp, out: mitsuba(py, "scalar_rgb", scene, spp, a.threads, out, res),
                "mitsuba llvm_ad_rgb": lambda spp, out: mitsuba(py, "llvm_ad_rgb", scene, spp, a.threads, out, res),
            }
            rows = {}
            for label, render in renderers.items():
                out = os.path.join(tmp, label.replace(" ", "_") + ".exr")
                # The rate from a render of about a second (at least 16 spp; the JIT warms up in it).
                rate = render(16, out)
                rate = max(rate, render(max(16, int(rate / pixels)), out))
                spp = max(1, int(rate * a.seconds / pixels))
                render(spp, out)
                rows[label] = (rate, spp, relmse(py, out, ref))
            print(f"scene {name} {res[0]}x{res[1]}, {a.threads} threads, equal time {a.seconds:g} s")
            lp_rate, _, lp_err = rows["lightpath"]
            for label, (rate, spp, err) in rows.items():
                print(f"  {label:22s} {rate / 1e6:7.3f} Msamples/s ({lp_rate / rate:4.2f}x)   {spp:6d} spp   "
                      f"relMSE {err:.5f} (lightpath / this {lp_err / err:4.2f})")


if __name__ == "__main__":
    main()
