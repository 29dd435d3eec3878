#!/usr/bin/env python3
"""Writes the glTF mesh-compression test fixtures of crates/lightpath-scene/tests/data/compressed/.

    D=crates/lightpath-scene/tests/data/compressed
    python3 scripts/gltf_compressed/make_fixture.py $D
    (cd /tmp && npm install gltf-pipeline@4 gltfpack)
    /tmp/node_modules/.bin/gltf-pipeline -i $D/sphere.gltf -o $D/sphere_draco.glb -d
    /tmp/node_modules/.bin/gltfpack -i $D/sphere.gltf -o $D/sphere_meshopt.glb -c
    /tmp/node_modules/.bin/gltfpack -i $D/sphere.gltf -o $D/sphere_meshopt_filters.glb -cc -vpf
    /tmp/node_modules/.bin/gltfpack -i $D/sphere.gltf -o $D/sphere_meshopt_khr.glb -cc -ce khr

`sphere.gltf` is a UV sphere of radius 1 (16 slices, 8 stacks; the seam at u = 0 and the poles
split, as a texture needs) with normals, texture coordinates, a vertex colour and 16-bit
indices, in an embedded buffer. `sphere_draco.glb` is the same file compressed by
gltf-pipeline with Google's own Draco encoder (the `draco3d` package) at its default
quantization (positions 11 bits, normals 8, texture coordinates 10, colours 8), so that
the loader's Draco path is checked against an encoder it shares nothing with.
`sphere_meshopt.glb` and `sphere_meshopt_filters.glb` are the same mesh through gltfpack 1.3
(meshoptimizer's own tool: EXT_meshopt_compression over KHR_mesh_quantization; the second
with the octahedral and exponential filters, the third in KHR_meshopt_compression's form,
with version 1 of the vertex codec and the colour filter); gltfpack drops the texture coordinates, which
the material does not read.
"""
import base64
import json
import math
import os
import struct
import sys

SLICES, STACKS = 16, 8


def sphere():
    positions, normals, uvs, colors = [], [], [], []
    for j in range(STACKS + 1):
        theta = math.pi * j / STACKS
        for i in range(SLICES + 1):
            phi = 2 * math.pi * i / SLICES
            n = (math.sin(theta) * math.cos(phi), math.cos(theta), -math.sin(theta) * math.sin(phi))
            positions.append(n)
            normals.append(n)
            uvs.append((i / SLICES, j / STACKS))
            colors.append((0.5 + 0.5 * n[0], 0.5 + 0.5 * n[1], 0.5 + 0.5 * n[2]))
    indices = []
    for j in range(STACKS):
        for i in range(SLICES):
            a = j * (SLICES + 1) + i
            b, c, d = a + SLICES + 1, a + 1, a + SLICES + 2
            if j > 0:
                indices += [a, b, c]
            if j < STACKS - 1:
                indices += [c, b, d]
    return positions, normals, uvs, colors, indices


def main():
    out = sys.argv[1]
    positions, normals, uvs, colors, indices = sphere()
    blob = b"".join(struct.pack("<3f", *p) for p in positions)
    views, accessors = [], []

    def add(data, count, kind, component, target, minmax=None):
        while len(blob_parts[0]) % 4:
            blob_parts[0] += b"\0"
        views.append({"buffer": 0, "byteOffset": len(blob_parts[0]), "byteLength": len(data), "target": target})
        blob_parts[0] += data
        acc = {"bufferView": len(views) - 1, "componentType": component, "count": count, "type": kind}
        if minmax:
            acc["min"], acc["max"] = minmax
        accessors.append(acc)
        return len(accessors) - 1

    blob_parts = [b""]
    n = len(positions)
    lo = [min(p[k] for p in positions) for k in range(3)]
    hi = [max(p[k] for p in positions) for k in range(3)]
    pos = add(blob, n, "VEC3", 5126, 34962, (lo, hi))
    nor = add(b"".join(struct.pack("<3f", *v) for v in normals), n, "VEC3", 5126, 34962)
    tex = add(b"".join(struct.pack("<2f", *v) for v in uvs), n, "VEC2", 5126, 34962)
    col = add(b"".join(struct.pack("<3f", *v) for v in colors), n, "VEC3", 5126, 34962)
    idx = add(b"".join(struct.pack("<H", i) for i in indices), len(indices), "SCALAR", 5123, 34963)
    data = blob_parts[0]
    doc = {
        "asset": {"version": "2.0", "generator": "lightpath scripts/draco/make_fixture.py"},
        "scene": 0,
        "scenes": [{"nodes": [0, 1]}],
        "nodes": [
            {"mesh": 0},
            {"camera": 0, "translation": [0, 0, 4]},
        ],
        "cameras": [{"type": "perspective", "perspective": {"yfov": 0.7, "znear": 0.1, "aspectRatio": 1.0}}],
        "meshes": [{"name": "sphere", "primitives": [{
            "attributes": {"POSITION": pos, "NORMAL": nor, "TEXCOORD_0": tex, "COLOR_0": col},
            "indices": idx, "material": 0}]}],
        "materials": [{"name": "white", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1],
                                                                 "metallicFactor": 0, "roughnessFactor": 1}}],
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"byteLength": len(data),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}],
    }
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "sphere.gltf"), "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
