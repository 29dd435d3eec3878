//! NanoVDB files and pbrt-v4's `nanovdb` medium. The files in `tests/data/nanovdb/` were
//! written by the official NanoVDB library (`scripts/nanovdb/make_fixtures.cpp`), which also
//! recorded the values its own trilinear sampler reads at world points: the reader is checked
//! against the library, not against itself.

mod common;

use common::{fail_pbrt, load_pbrt, temp_dir};
use glam::{DMat4, Vec3};
use lightpath::medium::MediumBoundary;
use lightpath_scene::nanovdb::read_grids;
use lightpath_scene::Location;
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/nanovdb").join(name)
}

/// The library's record per grid: its tree's node counts, world box and sampled values.
struct Expected {
    leaves: usize,
    world_box: [f64; 6],
    values: Vec<([f32; 3], f32)>,
}

fn expected() -> Vec<(String, Expected)> {
    let text = std::fs::read_to_string(data("sparse_values.txt")).unwrap();
    let mut grids: Vec<(String, Expected)> = Vec::new();
    for line in text.lines() {
        let w: Vec<&str> = line.split_whitespace().collect();
        match w[0] {
            "grid" => grids
                .push((w[1].into(), Expected { leaves: w[3].parse().unwrap(), world_box: [0.0; 6], values: vec![] })),
            "world_bbox" => {
                let e = &mut grids.last_mut().unwrap().1;
                for (b, v) in e.world_box.iter_mut().zip(&w[1..]) {
                    *b = v.parse().unwrap();
                }
            }
            _ => {
                let v: Vec<f32> = w.iter().map(|x| x.parse().unwrap()).collect();
                grids.last_mut().unwrap().1.values.push(([v[0], v[1], v[2]], v[3]));
            }
        }
    }
    grids
}

/// Both grids of a ZIP-compressed file (a sparse density with leaves in all eight octants, a
/// tile of a lower node and one of an upper node under a rotated, scaled and translated map;
/// a temperature grid) read back as NanoVDB's sampler reads them: the same leaves, world box
/// and values at 1500 points each, to f32 rounding of the index coordinates.
#[test]
fn grids_read_as_the_library_reads_them() {
    let loc = Location::file(data("sparse_zip.nvdb"));
    let grids =
        read_grids(&data("sparse_zip.nvdb"), &["density", "temperature", "velocity"], DMat4::IDENTITY, &loc).unwrap();
    assert!(grids[2].is_none(), "no grid of that name");
    for ((name, want), got) in expected().iter().zip(&grids) {
        let got = got.as_ref().unwrap_or_else(|| panic!("grid {name} missing"));
        assert_eq!(got.grid.leaf_count(), want.leaves, "{name}");
        let b = [got.world_box.0.to_array(), got.world_box.1.to_array()].concat();
        assert_eq!(b, want.world_box, "{name}");
        let peak = want.values.iter().fold(0f32, |m, v| m.max(v.1));
        let (mut worst, mut nonzero) = (0f32, 0);
        for (p, v) in &want.values {
            let mine = got.grid.eval(Vec3::from(*p));
            worst = worst.max((mine - v).abs());
            nonzero += usize::from(*v > 0.0);
        }
        // The values' slope is at most about the peak per voxel; f32 index coordinates are
        // good to ~1e-5 voxels here.
        assert!(worst <= 1e-4 * peak, "{name}: off by {worst} (peak {peak})");
        eprintln!("{name}: largest difference {worst} (peak {peak}), {nonzero} points with values");
        assert!(nonzero >= 100, "{name}: only {nonzero} points inside the grid's values");
    }
}

/// The uncompressed file: values at voxel centres are the generator's.
#[test]
fn uncompressed_grids_and_placement() {
    let loc = Location::file(data("small.nvdb"));
    let place = DMat4::from_translation(glam::DVec3::new(10.0, 0.0, 0.0));
    let g = read_grids(&data("small.nvdb"), &["density"], place, &loc).unwrap().pop().flatten().unwrap();
    // Voxel (i, j, k) at 0.1·(i, j, k) + (0.5, 0.25, 0), moved by 10 along x.
    let at = |i: f32, j: f32, k: f32| g.grid.eval(Vec3::new(10.5 + 0.1 * i, 0.25 + 0.1 * j, 0.1 * k));
    for (i, j, k) in [(3, 4, 2), (6, 6, 3), (4, 5, 2)] {
        let want = (1 + (i - 2) + 2 * (j - 3) + 3 * (k - 1)) as f32 * 0.5;
        assert!((at(i as f32, j as f32, k as f32) - want).abs() < 1e-4, "voxel {i} {j} {k}");
    }
    assert!(at(2.0, 3.0, 1.0).abs() < 1e-6 && at(9.0, 9.0, 9.0) == 0.0);
}

/// Files that are not what they claim: errors naming the file, never panics.
#[test]
fn bad_files_are_errors() {
    let loc = Location::file("scene.pbrt");
    let read = |p: &Path| read_grids(p, &["density"], DMat4::IDENTITY, &loc);
    let e = read(&data("double.nvdb")).unwrap_err().to_string();
    assert!(e.contains("double.nvdb") && e.contains("not 32-bit floats"), "{e}");
    let e = read(&data("missing.nvdb")).unwrap_err().to_string();
    assert!(e.contains("missing.nvdb"), "{e}");
    let dir = temp_dir("nvdb-bad");
    let bytes = std::fs::read(data("small.nvdb")).unwrap();
    for cut in [0usize, 10, 100, 300, 1000, 5000, bytes.len() - 100] {
        let p = dir.join(format!("cut{cut}.nvdb"));
        std::fs::write(&p, &bytes[..cut.max(1)]).unwrap();
        let e = read(&p).unwrap_err().to_string();
        assert!(e.contains(&format!("cut{cut}.nvdb")), "{e}");
    }
    // Bytes overwritten all over the file: an error or a grid, never a panic.
    let mut s = 12345u64;
    for round in 0..200 {
        let mut b = bytes.clone();
        for _ in 0..1 + round % 5 {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let at = (s >> 33) as usize % 9000;
            b[at] = (s >> 20) as u8;
        }
        let p = dir.join("noise.nvdb");
        std::fs::write(&p, &b).unwrap();
        let _ = read(&p);
    }
    let zip = std::fs::read(data("sparse_zip.nvdb")).unwrap();
    let p = dir.join("zip.nvdb");
    std::fs::write(&p, &zip[..zip.len() / 2]).unwrap();
    assert!(read(&p).is_err());
}

fn nanovdb_scene(params: &str) -> String {
    format!(
        r#"Scale 2 2 2
MakeNamedMedium "smoke" "string type" "nanovdb" "string filename" "{}" "rgb sigma_a" [0.5 1 2] "rgb sigma_s" [1 1 1] "float scale" 3 {params}
Identity
WorldBegin
LightSource "point"
MediumInterface "smoke" ""
Material "interface"
Shape "sphere" "float radius" 50"#,
        data("small.nvdb").display()
    )
}

/// pbrt-v4's `nanovdb` medium: σ_a and σ_s times `scale` times the density grid, in the
/// coordinate system at `MakeNamedMedium`, inside the grid's world box.
#[test]
fn pbrt_nanovdb_medium() {
    let (d, warnings) = load_pbrt("nvdb", &nanovdb_scene(""));
    assert!(warnings.is_empty(), "{warnings:?}");
    let MediumBoundary::Interface { inside: Some(m), .. } = &d.shapes[0].media else {
        panic!("{:?}", d.shapes[0].media)
    };
    let grid = m.density.as_ref().expect("heterogeneous");
    // Voxel (4, 5, 2): 0.1·(4, 5, 2) + (0.5, 0.25, 0), scaled by 2; density 0.5·(1 + 2 + 4 + 3).
    let p = Vec3::new(0.9, 0.75, 0.2) * 2.0;
    let (a, s) = grid.coefficients(m.sigma_a, m.sigma_s, p);
    let d = 5.0 * 3.0;
    assert!((a.r - 0.5 * d).abs() < 1e-3 && (a.b - 2.0 * d).abs() < 1e-3 && (s.g - d).abs() < 1e-3, "{a:?} {s:?}");
    assert_eq!(grid.coefficients(m.sigma_a, m.sigma_s, Vec3::new(0.9, 0.75, 0.2)).0.r, 0.0, "outside the box");
    assert!(grid.temperature_radiance(p).is_black());

    let e = fail_pbrt("nvdb-none", r#"MakeNamedMedium "m" "string type" "nanovdb""#).to_string();
    assert!(e.contains("needs \"string filename\"") && e.contains(":1:"), "{e}");
    let e = fail_pbrt("nvdb-name", &nanovdb_scene(r#""string gridname" "smoke""#)).to_string();
    assert!(e.contains("no float grid named \"smoke\"") && e.contains(":2:"), "{e}");
}

/// The temperature grid: where (T − offset)·scale exceeds 100 K, the medium emits `Lescale`
/// times pbrt's peak-normalised blackbody. Its colour has the chromaticity of the Planckian
/// locus (CIE 1931 xy at 6500 K: (0.3135, 0.3237); at 3000 K: (0.4369, 0.4041); Wyszecki and
/// Stiles), its luminance grows with `Lescale`, and below the cut-off it is black.
#[test]
fn pbrt_nanovdb_temperature_emits_blackbody_light() {
    let zip = data("sparse_zip.nvdb");
    // The temperature grid's centre (voxel 0) holds 4500 K; its map is the fixture's.
    let (_, grids) = {
        let loc = Location::file(&zip);
        ((), read_grids(&zip, &["temperature"], DMat4::IDENTITY, &loc).unwrap())
    };
    let centre_value = grids[0].as_ref().unwrap().grid.eval(Vec3::new(0.3, -0.2, 0.5));
    assert!((centre_value - 4500.0).abs() < 0.1, "{centre_value}");
    let scene = |kelvin: f32, lescale: f32| {
        format!(
            r#"MakeNamedMedium "fire" "string type" "nanovdb" "string filename" "{}" "float temperaturescale" {} "float Lescale" {lescale}
WorldBegin
LightSource "point"
MediumInterface "fire" ""
Material "interface"
Shape "sphere" "float radius" 50"#,
            zip.display(),
            kelvin / 4500.0
        )
    };
    let xy = |c: lightpath::color::Rgb| {
        // linear sRGB → XYZ (D65).
        let (r, g, b) = (c.r as f64, c.g as f64, c.b as f64);
        let x = 0.4124 * r + 0.3576 * g + 0.1805 * b;
        let y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
        let z = 0.0193 * r + 0.1192 * g + 0.9505 * b;
        ([x / (x + y + z), y / (x + y + z)], y)
    };
    let mut luminance = Vec::new();
    for (kelvin, locus, lescale) in
        [(6500.0, [0.3135, 0.3237], 1.0), (3000.0, [0.4369, 0.4041], 1.0), (3000.0, [0.4369, 0.4041], 2.0)]
    {
        let (d, warnings) = load_pbrt("nvdb-fire", &scene(kelvin, lescale));
        assert!(warnings.is_empty(), "{warnings:?}");
        let MediumBoundary::Interface { inside: Some(m), .. } = &d.shapes[0].media else { panic!() };
        let le = m.density.as_ref().unwrap().temperature_radiance(Vec3::new(0.3, -0.2, 0.5));
        let (c, y) = xy(le);
        assert!(
            (c[0] - locus[0]).abs() < 2e-3 && (c[1] - locus[1]).abs() < 2e-3,
            "{kelvin} K: xy {c:?}, not {locus:?}"
        );
        luminance.push(y);
    }
    assert!(luminance[0] > luminance[1] && (luminance[2] / luminance[1] - 2.0).abs() < 1e-4, "{luminance:?}");
    // Far from the centre the temperature is 0 K: no light.
    let (d, _) = load_pbrt("nvdb-cold", &scene(6500.0, 1.0));
    let MediumBoundary::Interface { inside: Some(m), .. } = &d.shapes[0].media else { panic!() };
    assert!(m.density.as_ref().unwrap().temperature_radiance(Vec3::new(5.0, 0.0, 0.0)).is_black());
}

/// Negative values (written by the library: the fixture's temperature grid less 1000 K, its
/// background too): the grid holds them less the lowest, which `lowest` reports, so that the
/// file's values are read back exactly as the library's sampler reads the unshifted grid, less
/// 1000.
#[test]
fn negative_values_are_read_through_a_shift() {
    let path = data("negative.nvdb");
    let loc = Location::file(&path);
    let grids = read_grids(&path, &["temperature", "negative", "density"], DMat4::IDENTITY, &loc).unwrap();
    let [Some(cold), Some(negative), Some(density)] = &grids[..] else { panic!("a grid missing") };
    assert_eq!((cold.lowest, negative.lowest, density.lowest), (-1000.0, -0.25, 0.0));
    let (_, want) = expected().into_iter().find(|(name, _)| name == "temperature").unwrap();
    let worst = want.values.iter().map(|(p, v)| (cold.grid.eval(Vec3::from(*p)) + cold.lowest - (v - 1000.0)).abs());
    let worst = worst.fold(0f32, f32::max);
    assert!(worst <= 0.5, "off by {worst} K of 4500");
}

/// pbrt reads a temperature grid through its offset, negative values and all: a grid less
/// 1000 K with `temperatureoffset` −1000 emits what the unshifted grid does with none. A
/// density grid with negative values is an error naming the file and the grid.
#[test]
fn pbrt_reads_negative_temperatures_through_the_offset() {
    let scene = |file: &str, params: &str| {
        format!(
            r#"MakeNamedMedium "fire" "string type" "nanovdb" "string filename" "{}" "float temperaturescale" 1.2 {params}
WorldBegin
LightSource "point"
MediumInterface "fire" ""
Material "interface"
Shape "sphere" "float radius" 50"#,
            data(file).display()
        )
    };
    let emission = |text: &str| {
        let (d, warnings) = load_pbrt("nvdb-temperature", text);
        assert!(warnings.is_empty(), "{warnings:?}");
        let MediumBoundary::Interface { inside: Some(m), .. } = &d.shapes[0].media else { panic!() };
        let grid = m.density.clone().expect("heterogeneous");
        // The fixture's map: the centre voxel at (0.3, −0.2, 0.5), 0.05 a voxel; the last
        // point is 14 voxels out, beyond the grid's 12.
        [(0.0, 0.0, 0.0), (0.1, 0.05, -0.1), (0.3, 0.2, 0.1), (0.5, 0.4, 0.3)]
            .map(|(x, y, z)| grid.temperature_radiance(Vec3::new(0.3 + x, -0.2 + y, 0.5 + z)))
    };
    let (warm, cold) = (
        emission(&scene("sparse_zip.nvdb", "")),
        emission(&scene("negative.nvdb", r#""float temperatureoffset" -1000"#)),
    );
    for (w, c) in warm.iter().zip(&cold) {
        assert!(!w.is_black() || c.is_black(), "{w:?} against {c:?}");
        let close = |a: f32, b: f32| (a - b).abs() <= 1e-3 * a.abs().max(b.abs()).max(1e-6);
        assert!(close(w.r, c.r) && close(w.g, c.g) && close(w.b, c.b), "{w:?} against {c:?}");
    }
    assert!(!warm[0].is_black() && warm[3].is_black(), "{warm:?}");
    let e = fail_pbrt("nvdb-negative", &scene("negative.nvdb", r#""string gridname" "negative""#)).to_string();
    assert!(e.contains("negative.nvdb") && e.contains("\"negative\" holds negative densities"), "{e}");
}
