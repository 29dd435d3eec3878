//! Every glTF, OBJ and pbrt-v4 scene in `../shared/scenes` loads and renders at 64×64, 4 spp, with no NaN and
//! no error; a scene with instances renders as its flattened form. Skips with a message when
//! ../shared is absent.

mod common;

use common::*;
use std::path::PathBuf;

fn gltf_files(scenes: &std::path::Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    let mut dirs = vec![scenes.to_path_buf()];
    while let Some(d) = dirs.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                dirs.push(p);
            } else if matches!(p.extension().and_then(|x| x.to_str()), Some("gltf" | "glb" | "obj" | "pbrt")) {
                files.push(p);
            }
        }
    }
    files.sort();
    files
}

#[test]
fn every_shared_scene_file_renders_without_nan() {
    let Some(shared) = shared_dir() else {
        eprintln!("skipping: ../shared is absent");
        return;
    };
    let files = gltf_files(&shared.join("scenes"));
    assert!(files.len() >= 31, "found only {} glTF, OBJ and pbrt files", files.len());
    let mut instanced = 0;
    for path in &files {
        let mut desc =
            lightpath_scene::load_scene(path, &[]).unwrap_or_else(|e| panic!("{}: {e}", path.display())).desc;
        (desc.film.width, desc.film.height, desc.sampler.spp) = (64, 64, 4);
        let flat = (!desc.instances.is_empty()).then(|| desc.clone().flattened());
        let (film, stats) = render_desc(desc);
        assert_eq!(stats.nan_samples, 0, "{}", path.display());
        let mean: f64 =
            film.pixels.iter().map(|p| p.mean().iter().sum::<f64>()).sum::<f64>() / film.pixels.len() as f64;
        assert!(mean.is_finite() && mean > 0.0, "{}: mean {mean}", path.display());
        // The same seed follows the same paths through the copies, so pixels agree to
        // rounding, barring the few paths an ulp sends another way.
        if let Some(flat) = flat {
            instanced += 1;
            let (flat_film, _) = render_desc(flat);
            let same = film
                .pixels
                .iter()
                .zip(&flat_film.pixels)
                .filter(|(a, b)| {
                    let (a, b) = (a.mean().iter().sum::<f64>(), b.mean().iter().sum::<f64>());
                    (a - b).abs() <= 1e-4 * a.max(b).max(1e-3)
                })
                .count();
            assert!(same * 100 >= film.pixels.len() * 98, "{}: {same} pixels agree", path.display());
        }
    }
    assert!(instanced >= 2, "only {instanced} of the shared scenes have instances");
}
