//! `lightpath bench-trace` end to end: hits and statistics in embree_bench's formats, and
//! clear errors for malformed input.

use std::path::Path;
use std::process::{Command, Output};

fn lightpath(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lightpath")).current_dir(dir).args(args).output().expect("run lightpath")
}

/// A unit square in z = 0 as two triangles (ascii PLY, one quad fan-triangulated into faces
/// 0 and 1) and a triangle at z = −1 behind it.
const MESH: &str = "ply\nformat ascii 1.0\nelement vertex 7\nproperty float x\nproperty float y\nproperty float z\n\
element face 2\nproperty list uchar int vertex_indices\nend_header\n\
0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 -1\n4 0 -1\n0 4 -1\n4 0 1 2 3\n3 4 5 6\n";

fn ray_bytes(rays: &[[f32; 8]]) -> Vec<u8> {
    rays.iter().flatten().flat_map(|v| v.to_le_bytes()).collect()
}

fn read_hits(path: &Path) -> Vec<(f32, u32)> {
    let b = std::fs::read(path).unwrap();
    b.chunks_exact(8)
        .map(|c| (f32::from_le_bytes(c[0..4].try_into().unwrap()), u32::from_le_bytes(c[4..8].try_into().unwrap())))
        .collect()
}

#[test]
fn reports_hits_and_stats_like_embree_bench() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("mesh.ply"), MESH).unwrap();
    let inf = f32::INFINITY;
    let rays = [
        [0.75, 0.25, 2.0, 0.0, 0.0, -1.0, 0.0, inf], // the quad's first triangle (0, 1, 2), at t = 2
        [0.25, 0.75, 2.0, 0.0, 0.0, -1.0, 0.0, inf], // its second (0, 2, 3)
        [2.0, 0.5, 2.0, 0.0, 0.0, -1.0, 0.0, inf],   // past the quad: the back triangle at t = 3
        [0.75, 0.25, 2.0, 0.0, 0.0, -1.0, 2.5, inf], // starts past the quad: the back triangle
        [0.75, 0.25, 2.0, 0.0, 0.0, -1.0, 0.0, 1.5], // ends before the quad: a miss
        [9.0, 9.0, 2.0, 0.0, 0.0, -1.0, 0.0, inf],   // misses everything
    ];
    std::fs::write(dir.path().join("rays.bin"), ray_bytes(&rays)).unwrap();
    let args = ["bench-trace", "--mesh", "mesh.ply", "--rays", "rays.bin", "--threads", "2", "--repeat", "2"];
    let out = lightpath(dir.path(), &[&args[..], &["--hits", "hits.bin", "--stats-json", "s.json"]].concat());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let hits = read_hits(&dir.path().join("hits.bin"));
    assert_eq!(hits, vec![(2.0, 0), (2.0, 1), (3.0, 2), (3.0, 2), (inf, u32::MAX), (inf, u32::MAX)]);

    let stats: serde_json::Value = serde_json::from_slice(&std::fs::read(dir.path().join("s.json")).unwrap()).unwrap();
    for key in ["build_seconds", "trace_seconds", "mrays_per_s", "memory_bytes"] {
        assert!(stats[key].as_f64().unwrap() > 0.0, "{key}: {}", stats[key]);
    }
    assert_eq!(
        (stats["rays"].as_u64(), stats["hits"].as_u64(), stats["threads"].as_u64()),
        (Some(6), Some(4), Some(2))
    );

    // Occlusion queries report a blocked ray as t = 0, triangle 0.
    let out = lightpath(dir.path(), &[&args[..], &["--occluded", "--hits", "occ.bin"]].concat());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let occ = read_hits(&dir.path().join("occ.bin"));
    assert_eq!(occ.iter().map(|h| h.1 == 0).collect::<Vec<_>>(), [true, true, true, true, false, false]);
}

#[test]
fn malformed_inputs_are_named() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("mesh.ply"), MESH).unwrap();
    std::fs::write(dir.path().join("short.bin"), [0u8; 31]).unwrap();
    std::fs::write(dir.path().join("nan.bin"), ray_bytes(&[[f32::NAN, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0]])).unwrap();
    for (rays, expect) in
        [("short.bin", "not a whole number"), ("nan.bin", "ray 0 is malformed"), ("absent.bin", "absent.bin")]
    {
        let out = lightpath(dir.path(), &["bench-trace", "--mesh", "mesh.ply", "--rays", rays]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && err.starts_with("error: ") && err.contains(expect), "{rays}: {err}");
    }
    let out = lightpath(dir.path(), &["bench-trace", "--mesh", "nope.ply", "--rays", "short.bin"]);
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("nope.ply"));
}
