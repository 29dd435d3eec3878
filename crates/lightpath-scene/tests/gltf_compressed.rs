//! glTF's mesh compression extensions against files compressed by the extensions' own
//! encoders (`scripts/gltf_compressed/make_fixture.py` tells how each was made from
//! `sphere.gltf`): `KHR_draco_mesh_compression` by gltf-pipeline (Google's `draco3d`) and
//! `EXT_meshopt_compression` by gltfpack (meshoptimizer's own tool), each at its default
//! quantization. The decoded primitive must be the uncompressed one up to that quantization.

mod common;

use common::temp_dir;
use glam::{Vec2, Vec3};
use lightpath::geometry::TriangleMesh;
use lightpath_scene::{load_scene, ErrorKind};
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/compressed").join(name)
}

fn mesh(path: &Path) -> TriangleMesh {
    let loaded = load_scene(path, &[]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(loaded.desc.shapes.len(), 1);
    loaded.desc.shapes.into_iter().next().unwrap().mesh
}

/// Half a quantization step: the most a value rounded to a grid of `2^bits − 1` steps over
/// `range` moves (Draco's attribute quantization), with a little room for f32 rounding.
fn half_step(range: f32, bits: u32) -> f32 {
    0.5 * range / ((1u32 << bits) - 1) as f32 * 1.001 + 1e-6
}

/// How far a decoded mesh may be from the source: per position, normal, uv and colour
/// component (the normal's as a vector length).
struct Tolerance {
    position: f32,
    normal: f32,
    uv: Option<f32>,
    color: f32,
}

/// Every triangle of `decoded` is a triangle of `plain` with its corners in the same cyclic
/// order (compressors renumber vertices and faces but keep orientations), and each corner's
/// attributes are the source's within `tol`.
fn assert_same_mesh(plain: &TriangleMesh, decoded: &TriangleMesh, tol: &Tolerance) {
    assert_eq!(decoded.indices.len(), plain.indices.len());
    let (pn, dn) = (plain.normals.as_ref().unwrap(), decoded.normals.as_ref().unwrap());
    let (pc, dc) = (plain.vertex_colors.as_ref().unwrap(), decoded.vertex_colors.as_ref().unwrap());
    let close3 = |a: Vec3, b: Vec3, tol: f32| (a - b).abs().max_element() <= tol;
    let mut matched = vec![false; plain.indices.len()];
    for t in &decoded.indices {
        let corners = t.map(|i| decoded.positions[i as usize]);
        let found = plain.indices.iter().enumerate().find_map(|(k, s)| {
            (0..3).find_map(|r| {
                let s = [s[r], s[(r + 1) % 3], s[(r + 2) % 3]];
                (!matched[k] && (0..3).all(|c| close3(corners[c], plain.positions[s[c] as usize], tol.position)))
                    .then_some((k, s))
            })
        });
        let Some((k, s)) = found else { panic!("decoded triangle {corners:?} is not in the source mesh") };
        matched[k] = true;
        for c in 0..3 {
            let (d, p) = (t[c] as usize, s[c] as usize);
            assert!((dn[d] - pn[p]).length() <= tol.normal, "normal {} against {}", dn[d], pn[p]);
            if let Some(uv_tol) = tol.uv {
                let (dt, pt) = (decoded.uvs.as_ref().unwrap(), plain.uvs.as_ref().unwrap());
                assert!((dt[d] - pt[p]).abs().max_element() <= uv_tol, "uv {} against {}", dt[d], pt[p]);
            }
            let (a, b) = (dc[d], pc[p]);
            assert!(
                close3(Vec3::new(a.r, a.g, a.b), Vec3::new(b.r, b.g, b.b), tol.color),
                "colour {a:?} against {b:?}"
            );
        }
    }
    assert!(matched.iter().all(|&m| m));
}

/// The most an octahedrally encoded unit vector of `bits` per coordinate moves: each of the
/// two coordinates in [−1, 1] rounded to a grid of 2/(2^bits − 1), so off by at most √2
/// half-steps; the map to the sphere, n = p/|p| with |∂p| ≤ √2 and |p| ≥ 1/√3 on the
/// octahedron, stretches that by at most √6.
fn octahedral(bits: u32) -> f32 {
    2f32.sqrt() * half_step(2.0, bits) * 6f32.sqrt()
}

#[test]
fn draco_primitives_decode_to_the_uncompressed_mesh() {
    let plain = mesh(&data("sphere.gltf"));
    let draco = mesh(&data("sphere_draco.glb"));
    // gltf-pipeline's defaults: positions 11 bits over the bounds' largest extent (2), texture
    // coordinates 10 bits over theirs (1), generic attributes (the colour) 8 bits over 1,
    // normals 8 bits in octahedral coordinates.
    let tol = Tolerance {
        position: half_step(2.0, 11),
        normal: octahedral(8),
        uv: Some(half_step(1.0, 10)),
        color: half_step(1.0, 8),
    };
    assert_same_mesh(&plain, &draco, &tol);
    // The uv seam survives compression: vertices at the same place with different uvs.
    let seam = draco
        .positions
        .iter()
        .zip(draco.uvs.as_ref().unwrap())
        .filter(|(p, _)| (**p - Vec3::new(1.0, 0.0, 0.0)).length() < 1e-3)
        .map(|(_, &uv)| uv)
        .collect::<Vec<Vec2>>();
    assert!(seam.len() == 2 && (seam[0].x - seam[1].x).abs() > 0.99, "{seam:?}");
}

/// gltfpack drops the texture coordinates (the material reads no texture) and stores the
/// rest quantized (`KHR_mesh_quantization`): positions as 14-bit integers over the bounds'
/// largest extent (2), or with `-vpf` as floats of a 14-bit mantissa under the exponential
/// filter (the same step for the unit sphere), normals as 8-bit signed integers (with `-cc`
/// through the octahedral filter at 8 bits first), colours as 8-bit unsigned ones (with
/// `-ce khr`, `KHR_meshopt_compression`'s form, the vertex codec's version 1 and colours
/// through the YCoCg `COLOR` filter).
#[test]
fn meshopt_views_decode_to_the_uncompressed_mesh() {
    let plain = mesh(&data("sphere.gltf"));
    let snorm8 = 3f32.sqrt() * 0.5 / 127.0 + 1e-6;
    // The colour filter stores Co = ⌊(R − B)/2⌋ and Cg = ⌊(G − T)/2⌋ (T = B + Co) and decodes
    // R = Y + Co − Cg, G = Y + Cg: a truncation costs R and G up to one step of 8 bits, on top
    // of the half step of their quantization.
    let ycocg = 3.0 * half_step(1.0, 8);
    for (file, normal, color) in [
        ("sphere_meshopt.glb", snorm8, half_step(1.0, 8)),
        ("sphere_meshopt_filters.glb", snorm8 + octahedral(8), half_step(1.0, 8)),
        ("sphere_meshopt_khr.glb", snorm8 + octahedral(8), ycocg),
    ] {
        let decoded = mesh(&data(file));
        assert!(decoded.uvs.is_none(), "{file}");
        let tol = Tolerance { position: half_step(2.0, 14), normal, uv: None, color };
        assert_same_mesh(&plain, &decoded, &tol);
    }
}

/// The glb's JSON chunk and binary chunk.
fn glb_chunks(bytes: &[u8]) -> (serde_json::Value, Vec<u8>) {
    let json_len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    let json = serde_json::from_slice(&bytes[20..20 + json_len]).unwrap();
    let bin = bytes[20 + json_len + 8..].to_vec();
    (json, bin)
}

/// Writes a .gltf of `json` with `bin` as its buffer file.
fn write_gltf(tag: &str, mut json: serde_json::Value, bin: &[u8]) -> PathBuf {
    let dir = temp_dir(tag);
    std::fs::write(dir.join("sphere.bin"), bin).unwrap();
    json["buffers"][0]["uri"] = "sphere.bin".into();
    let path = dir.join("sphere.gltf");
    std::fs::write(&path, serde_json::to_string(&json).unwrap()).unwrap();
    path
}

#[test]
fn corrupt_draco_data_is_an_error_naming_the_file() {
    let (json, bin) = glb_chunks(&std::fs::read(data("sphere_draco.glb")).unwrap());
    let index = json["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["bufferView"]
        .as_u64()
        .unwrap() as usize;
    let view = &json["bufferViews"][index];
    let (offset, length) =
        (view["byteOffset"].as_u64().unwrap_or(0) as usize, view["byteLength"].as_u64().unwrap() as usize);
    // The untouched copy loads: the tests below change only what they say.
    assert_eq!(mesh(&write_gltf("draco-intact", json.clone(), &bin)).indices.len(), 224);
    // Its header overwritten: not a Draco stream.
    let mut bad = bin.clone();
    bad[offset..offset + 8].copy_from_slice(b"NOTDRACO");
    let e = load_scene(&write_gltf("draco-header", json.clone(), &bad), &[]).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Invalid, "{e}");
    assert!(e.to_string().contains("sphere.gltf") && e.to_string().contains("does not decode"), "{e}");
    // Cut short: the view ends a third of the way in.
    let mut short = json.clone();
    short["bufferViews"][index]["byteLength"] = (length / 3).into();
    let e = load_scene(&write_gltf("draco-short", short, &bin), &[]).unwrap_err();
    assert!(e.to_string().contains("sphere.gltf") && e.to_string().contains("KHR_draco_mesh_compression"), "{e}");
    // Bytes flipped through the stream: an error or a mesh, never a panic or an index past the
    // vertices (the loader checks every index).
    for k in (offset + 8..offset + length).step_by(7) {
        let mut flipped = bin.clone();
        flipped[k] ^= 0x5a;
        if let Ok(loaded) = load_scene(&write_gltf("draco-flip", json.clone(), &flipped), &[]) {
            for s in &loaded.desc.shapes {
                assert!(s.mesh.indices.iter().flatten().all(|&i| (i as usize) < s.mesh.positions.len()));
            }
        }
    }
    // An attribute id the stream does not have.
    let mut wrong_id = json.clone();
    wrong_id["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["attributes"]["NORMAL"] =
        9.into();
    let e = load_scene(&write_gltf("draco-id", wrong_id, &bin), &[]).unwrap_err();
    assert!(e.to_string().contains("no attribute 9"), "{e}");
    // Draco holds triangle lists; a strip that claims it is an error.
    let mut strip = json;
    strip["meshes"][0]["primitives"][0]["mode"] = 5.into();
    let e = load_scene(&write_gltf("draco-strip", strip, &bin), &[]).unwrap_err();
    assert!(e.to_string().contains("TriangleStrip"), "{e}");
}

#[test]
fn corrupt_meshopt_data_is_an_error_naming_the_file() {
    let (json, bin) = glb_chunks(&std::fs::read(data("sphere_meshopt_filters.glb")).unwrap());
    assert_eq!(mesh(&write_gltf("meshopt-intact", json.clone(), &bin)).indices.len(), 224);
    // The vertex codec's header byte overwritten in every stream.
    let mut bad = bin.clone();
    for view in json["bufferViews"].as_array().unwrap() {
        let ext = &view["extensions"]["EXT_meshopt_compression"];
        bad[ext["byteOffset"].as_u64().unwrap_or(0) as usize] = 0xff;
    }
    let e = load_scene(&write_gltf("meshopt-header", json.clone(), &bad), &[]).unwrap_err();
    assert!(e.to_string().contains("sphere.gltf") && e.to_string().contains("does not decode"), "{e}");
    // A stream cut short, and a fallback buffer of absurd size.
    let mut short = json.clone();
    short["bufferViews"][0]["extensions"]["EXT_meshopt_compression"]["byteLength"] = 10.into();
    let e = load_scene(&write_gltf("meshopt-short", short, &bin), &[]).unwrap_err();
    assert!(e.to_string().contains("bufferView 0"), "{e}");
    let mut huge = json.clone();
    huge["buffers"][1]["byteLength"] = (1u64 << 40).into();
    let e = load_scene(&write_gltf("meshopt-huge", huge, &bin), &[]).unwrap_err();
    assert!(e.to_string().contains("fallback buffer 1"), "{e}");
    // The vertex codec's version 1 is the KHR form's: under the EXT name it is refused.
    let (khr, khr_bin) = glb_chunks(&std::fs::read(data("sphere_meshopt_khr.glb")).unwrap());
    let as_ext: serde_json::Value =
        serde_json::from_str(&khr.to_string().replace("KHR_meshopt_compression", "EXT_meshopt_compression")).unwrap();
    let e = load_scene(&write_gltf("meshopt-v1-as-ext", as_ext, &khr_bin), &[]).unwrap_err();
    assert!(e.to_string().contains("EXT_meshopt_compression") && e.to_string().contains("does not decode"), "{e}");
    // Bytes flipped through the streams: an error or a mesh, never a panic or an index past
    // the vertices.
    for k in (0..bin.len()).step_by(5) {
        let mut flipped = bin.clone();
        flipped[k] ^= 0x5a;
        if let Ok(loaded) = load_scene(&write_gltf("meshopt-flip", json.clone(), &flipped), &[]) {
            for s in &loaded.desc.shapes {
                assert!(s.mesh.indices.iter().flatten().all(|&i| (i as usize) < s.mesh.positions.len()));
            }
        }
    }
}

/// An accessor without a buffer view holds zeros (glTF 2.0 §5.1.1); the `gltf` crate's own
/// validation refuses it, the loader does not.
#[test]
fn accessors_without_data_are_zeros() {
    let mut doc: serde_json::Value = serde_json::from_slice(&std::fs::read(data("sphere.gltf")).unwrap()).unwrap();
    let uv = doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"].as_u64().unwrap() as usize;
    doc["accessors"][uv].as_object_mut().unwrap().remove("bufferView");
    let dir = temp_dir("gltf-viewless");
    let path = dir.join("sphere.gltf");
    std::fs::write(&path, serde_json::to_string(&doc).unwrap()).unwrap();
    let m = mesh(&path);
    assert!(m.uvs.unwrap().iter().all(|&uv| uv == Vec2::ZERO));
    assert_eq!(m.positions.len(), 153);
}
