//! What each fuzz target does with its input, shared with the regression test that replays
//! the inputs kept from crashes (crates/lightpath-scene/tests/fuzz_regressions.rs). A scene
//! the parser accepts is also built (BVH, lights, materials) and, when small, rendered for a
//! few samples, so a parse that succeeds but leaves something the renderer cannot handle (a
//! NaN vertex, a degenerate light) is found too. Errors are fine; panics are the findings.

use lightpath::scene::{Scene, SceneDesc};
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

/// Scenes with more triangles than this are only built, not rendered (fuzzing speed).
const RENDER_LIMIT: usize = 10_000;

/// Mitsuba 3 XML: the reader, the plugin loaders and scene building.
pub fn mitsuba_xml(data: &[u8]) {
    let Ok(xml) = std::str::from_utf8(data) else { return };
    if let Ok(loaded) = lightpath_scene::load_mitsuba_str(xml, &std::env::temp_dir(), &[]) {
        exercise(loaded.desc);
    }
}

/// pbrt-v4 scene files: tokenizer, directives, shapes, materials and lights.
pub fn pbrt(data: &[u8]) {
    if let Ok(loaded) = lightpath_scene::pbrt::load_pbrt(&scratch_file("scene.pbrt", data)) {
        exercise(loaded.desc);
    }
}

/// Wavefront OBJ, both as a whole scene (tobj, with MTL) and as a Mitsuba `obj` shape (our
/// own parser).
pub fn obj(data: &[u8]) {
    let path = scratch_file("scene.obj", data);
    if let Ok(loaded) = lightpath_scene::obj_scene::load_obj_scene(&path) {
        exercise(loaded.desc);
    }
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = lightpath_scene::mesh::obj::parse_obj(text, &path, true);
    }
}

/// PLY meshes, ASCII and binary (Mitsuba `ply` shapes and pbrt `plymesh`).
pub fn ply(data: &[u8]) {
    let _ = lightpath_scene::mesh::ply::parse_ply(data, Path::new("fuzz.ply"));
}

/// Measured BSDF files (RGL `.bsdf` tensor files): the reader, the tables' checks, and the
/// model evaluated and sampled over a spread of directions.
pub fn measured(data: &[u8]) {
    let path = scratch_file("fuzz.bsdf", data);
    let Ok(tables) = lightpath_scene::measured::load_measured(&path, &lightpath_scene::Location::file(&path)) else {
        return;
    };
    let bsdf = lightpath::bsdf::Measured::new(std::sync::Arc::new(tables));
    let dir = |i: usize| {
        let (z, phi) = ((i % 7) as f32 / 6.0 * 1.2 - 0.1, i as f32 * 2.399);
        let s = (1.0 - z * z).max(0.0).sqrt();
        lightpath::math::Vec3::new(s * phi.cos(), s * phi.sin(), z)
    };
    for i in 0..64 {
        let (wo, wi) = (dir(i), dir(i * 5 + 3));
        let f = bsdf.eval(wo, wi);
        let p = bsdf.pdf(wo, wi);
        assert!(f.is_finite() && p.is_finite() && p >= 0.0, "f {f:?} pdf {p}");
        let u = lightpath::math::Vec2::new((i % 8) as f32 / 8.0, (i / 8) as f32 / 8.0);
        if let Some(s) = bsdf.sample(wo, u) {
            assert!(s.f.is_finite() && s.pdf > 0.0 && s.pdf.is_finite(), "{s:?}");
        }
    }
}

/// Builds `desc` and renders a 4×4 image at 1 spp.
fn exercise(mut desc: SceneDesc) {
    let triangles: usize = desc.shapes.iter().map(|s| s.mesh.triangle_count()).sum();
    desc.film.width = desc.film.width.min(4);
    desc.film.height = desc.film.height.min(4);
    desc.sampler.spp = 1;
    desc.integrator.max_depth = Some(desc.integrator.max_depth.unwrap_or(8).min(8));
    let Ok(scene) = Scene::new(desc) else { return };
    if triangles <= RENDER_LIMIT {
        let _ = lightpath::render::render(&scene, &|| {}, &AtomicBool::new(false));
    }
}

/// A scratch file of this process, for the parsers that read from a path.
fn scratch_file(name: &str, data: &[u8]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lightpath-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join(name);
    std::fs::write(&path, data).expect("scratch file");
    path
}
