#!/usr/bin/env python3
"""Equal-time error, lightpath against Mitsuba 3 (llvm_ad_rgb, and scalar_rgb with --scalar), on
Mitsuba reference scenes at their own resolution, in one run.

    python3 scripts/bench_equal_time.py [--scenes cornell veach_mis envmap] [--seconds 10]
        [--threads 2] [--scalar] [--repeat N] [--peers-python ../peers/venv/bin/python] [--lightpath BINARY]

Every renderer gets the same time budget: lightpath `render --time S` (it stops on the pass
boundary the budget allows), Mitsuba `../shared/tools/mitsuba_render.py --time S` (passes of 16 spp
until S seconds are spent, after an untimed JIT warm-up; it may overshoot by part of a pass).
lightpath renders twice: with the sampler the scene file names (what `lightpath render scene.xml`
does) and with zsobol, each with its default error-driven allocation of the time and with
--uniform. Its --spp cap (per pixel) is the power of two above 16 times the mean spp a 1-second
probe predicts for S, so that the budget, not the cap, ends the render. relMSE is against the scene's 32k-spp
Mitsuba reference (`../shared/tools/imgcompare.py relmse`). Because the times are not exactly
equal, the table also gives relMSE × seconds (the inverse of efficiency; a 1/N estimator's
relMSE × time is constant), and the ratios of both to Mitsuba llvm_ad_rgb's.
"""
import argparse
import json
import os
import statistics
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(ROOT, "..", "shared")
TOOLS = os.path.join(SHARED, "tools")
ENV = dict(os.environ, DRJIT_LIBLLVM_PATH="/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1")


def lightpath(exe, scene, threads, out, extra):
    stats = out + ".json"
    subprocess.run([exe, "render", scene, "--threads", str(threads), "--out", out, "--stats-json", stats,
                    "--quiet"] + extra, check=True)
    s = json.load(open(stats))
    return s["seconds"], s["mean_spp"]


def mitsuba(py, variant, scene, seconds, threads, out, res):
    r = subprocess.run([py, os.path.join(TOOLS, "mitsuba_render.py"), scene, "--out", out, "--variant", variant,
                        "--spp", "16", "--time", str(seconds), "--resx", str(res[0]), "--resy", str(res[1]),
                        "--threads", str(threads)], check=True, capture_output=True, text=True, env=ENV)
    s = json.loads([l for l in r.stdout.splitlines() if l.startswith("{")][-1])
    return s["seconds"], s["spp"]


def relmse(py, img, ref):
    r = subprocess.run([py, os.path.join(TOOLS, "imgcompare.py"), "relmse", img, ref], check=True,
                       capture_output=True, text=True)
    return float(r.stdout.split()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenes", nargs="+", default=["cornell", "veach_mis", "envmap"])
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--scalar", action="store_true", help="also Mitsuba scalar_rgb")
    ap.add_argument("--repeat", type=int, default=1,
                    help="rounds of all renderers, alternating; the median ratio over rounds is printed too")
    ap.add_argument("--peers-python", default=os.path.join(ROOT, "..", "peers", "venv", "bin", "python"))
    ap.add_argument("--lightpath", help="a lightpath binary to run instead of building this checkout's "
                    "(to measure an earlier revision against the same peers)")
    a = ap.parse_args()
    exe = a.lightpath
    if exe is None:
        subprocess.run(["cargo", "build", "--release", "-q"], check=True, cwd=ROOT)
        exe = os.path.join(ROOT, "target", "release", "lightpath")
    py = a.peers_python
    with tempfile.TemporaryDirectory() as tmp:
        for name in a.scenes:
            folder = os.path.join(SHARED, "references", name)
            scene, ref = os.path.join(folder, "scene.xml"), os.path.join(folder, "ref.exr")
            meta = json.load(open(os.path.join(folder, "ref.json")))
            res = (meta["width"], meta["height"])
            probe = os.path.join(tmp, "probe.exr")
            secs, spp = lightpath(exe, scene, a.threads, probe, ["--spp", "1048576", "--time", "1"])
            # The per-pixel limit: error-driven allocation gives some pixels many times the mean.
            cap = 1 << max(0, int(spp * 16 * a.seconds / secs) - 1).bit_length()
            budget = ["--spp", str(cap), "--time", str(a.seconds)]
            renderers = {
                "lightpath (file's sampler)": lambda out: lightpath(exe, scene, a.threads, out, budget),
                "lightpath --sampler zsobol": lambda out: lightpath(exe, scene, a.threads, out,
                                                                    budget + ["--sampler", "zsobol"]),
                "lightpath --uniform": lambda out: lightpath(exe, scene, a.threads, out, budget + ["--uniform"]),
                "lightpath zsobol --uniform": lambda out: lightpath(exe, scene, a.threads, out,
                                                                    budget + ["--sampler", "zsobol", "--uniform"]),
                "mitsuba llvm_ad_rgb": lambda out: mitsuba(py, "llvm_ad_rgb", scene, a.seconds, a.threads, out, res),
            }
            if a.scalar:
                renderers["mitsuba scalar_rgb"] = lambda out: mitsuba(py, "scalar_rgb", scene, a.seconds, a.threads,
                                                                      out, res)
            ratios = {label: [] for label in renderers}
            print(f"scene {name} {res[0]}x{res[1]}, {a.threads} threads, budget {a.seconds:g} s")
            for round_ in range(a.repeat):
                rows = {}
                for label, render in renderers.items():
                    out = os.path.join(tmp, label.replace(" ", "_").replace("'", "") + ".exr")
                    secs, spp = render(out)
                    rows[label] = (secs, spp, relmse(py, out, ref))
                m_secs, _, m_err = rows["mitsuba llvm_ad_rgb"]
                for label, (secs, spp, err) in rows.items():
                    ratios[label].append(err * secs / (m_err * m_secs))
                    print(f"  [{round_ + 1}] {label:28s} {secs:6.2f} s {spp:8.1f} spp   relMSE {err:.6f} "
                          f"({err / m_err:4.2f}x llvm)   relMSE*s {err * secs:.6f} ({ratios[label][-1]:4.2f}x llvm)")
            if a.repeat > 1:
                for label, r in ratios.items():
                    print(f"  median over {a.repeat} rounds: {label:28s} relMSE*s {statistics.median(r):4.2f}x llvm "
                          f"(rounds {', '.join(f'{x:.2f}' for x in r)})")

if __name__ == "__main__":
    main()
