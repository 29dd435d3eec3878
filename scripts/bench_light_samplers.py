#!/usr/bin/env python3
"""Light selection rules side by side: each scene rendered with each `--light-sampler` at the
same spp, in one run, with the independent sampler (so that each pixel's standard error, from
its own samples, is the noise there). Prints samples/s, the mean relative standard error
(mrse) and the inverse efficiency mrse² × seconds, with its ratio to the first rule's: below 1,
the rule reaches a given noise sooner.

    python3 scripts/bench_light_samplers.py [--lightpath target/release/lightpath] [--spp 64]
        [--threads 2] [--repeat 2]
"""
import argparse
import json
import os
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(ROOT, "..", "shared")
SCENES = [
    ("many_area_lights", os.path.join(ROOT, "scripts", "lights", "many_area_lights.xml"), []),
    ("veach_mis (pbrt)", os.path.join(SHARED, "scenes", "veach-mis-pbrt", "scene-v4.pbrt"), ["--width", "640", "--height", "360"]),
    ("cornell (pbrt)", os.path.join(SHARED, "scenes", "cornell-box-pbrt", "scene-v4.pbrt"), ["--width", "256", "--height", "256"]),
    ("cornell (Mitsuba)", os.path.join(SHARED, "references", "cornell", "scene.xml"), ["--width", "256", "--height", "256"]),
]
RULES = ["uniform", "power", "bvh"]


def render(exe, scene, extra, rule, spp, threads, out):
    stats = out + ".json"
    subprocess.run([exe, "render", scene, "--light-sampler", rule, "--sampler", "independent", "--spp", str(spp),
                    "--threads", str(threads), "--quiet", "--out", out, "--stats-json", stats] + extra, check=True)
    s = json.load(open(stats))
    return s["seconds"], s["samples_per_second"], s["mean_relative_std_error"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--lightpath", default=os.path.join(ROOT, "target", "release", "lightpath"))
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=2, help="rounds, rules alternating; the best time counts")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        for name, scene, extra in SCENES:
            if not os.path.exists(scene):
                print(f"{name}: {scene} absent, skipped")
                continue
            best = {}
            for _ in range(a.repeat):
                for rule in RULES:
                    r = render(a.lightpath, scene, extra, rule, a.spp, a.threads, os.path.join(tmp, rule + ".exr"))
                    if rule not in best or r[0] < best[rule][0]:
                        best[rule] = r
            base = best[RULES[0]][2] ** 2 * best[RULES[0]][0]
            print(f"{name}, {a.spp} spp, {a.threads} threads")
            for rule in RULES:
                secs, sps, mrse = best[rule]
                cost = mrse ** 2 * secs
                print(f"  {rule:8} {sps / 1e3:8.0f} ksamples/s  mrse {mrse:.4f}  mrse²×s {cost:.4g}  ({cost / base:.2f}×)")


if __name__ == "__main__":
    main()
