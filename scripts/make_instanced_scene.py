#!/usr/bin/env python3
"""Writes a Mitsuba 3 scene of many instances of one mesh, for benchmarking the two-level BVH
against its flattened form and against Mitsuba (which reads the same file):

    python3 scripts/make_instanced_scene.py --out /tmp/instanced/scene.xml [--count 100]
        [--mesh ../shared/scenes/stanford-bunny-ply/bun_zipper.ply] [--seed 1]

A `shapegroup` holding the mesh (scaled to about 1.5 units, two-sided diffuse) is placed
--count times on a square grid over a ground plane, each instance turned about the vertical
axis and scaled by a random factor in [0.8, 1.2], under a constant white sky. The mesh is
referenced by absolute path, so the scene file can live anywhere.
"""
import argparse
import math
import os
import random

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True)
    ap.add_argument("--count", type=int, default=100)
    ap.add_argument("--mesh", default=os.path.join(ROOT, "..", "shared", "scenes", "stanford-bunny-ply", "bun_zipper.ply"))
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    side = math.ceil(math.sqrt(a.count))
    extent = 2.0 * side
    instances = []
    for k in range(a.count):
        x, z = (k % side - (side - 1) / 2) * 2.0, (k // side - (side - 1) / 2) * 2.0
        angle, scale = rng.uniform(0, 360), rng.uniform(0.8, 1.2)
        instances.append(f"""    <shape type="instance">
        <ref id="mesh"/>
        <transform name="to_world">
            <scale value="{scale:.4f}"/><rotate y="1" angle="{angle:.3f}"/><translate x="{x:.3f}" z="{z:.3f}"/>
        </transform>
    </shape>""")
    eye = (0.0, 0.55 * extent, -0.85 * extent)
    xml = f"""<scene version="3.0.0">
    <!-- {a.count} instances of {os.path.basename(a.mesh)}; written by scripts/make_instanced_scene.py -->
    <default name="spp" value="16"/>
    <default name="resx" value="256"/>
    <default name="resy" value="256"/>
    <integrator type="path"><integer name="max_depth" value="8"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world"><lookat origin="{eye[0]}, {eye[1]:.3f}, {eye[2]:.3f}" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm"><integer name="width" value="$resx"/><integer name="height" value="$resy"/>
            <rfilter type="box"/></film>
    </sensor>
    <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/><scale value="{extent:.3f}"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf>
    </shape>
    <shape type="shapegroup" id="mesh">
        <shape type="ply">
            <string name="filename" value="{os.path.abspath(a.mesh)}"/>
            <transform name="to_world"><translate x="0.0169" y="-0.0330" z="-0.0015"/><scale value="10"/></transform>
            <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.7"/></bsdf></bsdf>
        </shape>
    </shape>
{chr(10).join(instances)}
</scene>
"""
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out, "w") as f:
        f.write(xml)


if __name__ == "__main__":
    main()
