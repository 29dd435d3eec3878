//! Scene loaders for lightpath: Mitsuba 3 XML scenes (with OBJ and PLY meshes) read into a
//! [`SceneDesc`](lightpath::scene::SceneDesc), so the same file renders in Mitsuba 3 and in
//! lightpath.
//!
//! ```no_run
//! let scene = lightpath_scene::load_scene(
//!     std::path::Path::new("scene.xml"),
//!     &[("spp".to_string(), "16".to_string())],
//! )?;
//! for w in &scene.warnings { eprintln!("warning: {w}"); }
//! # Ok::<(), lightpath_scene::LoadError>(())
//! ```
//!
//! Errors are one line, `file:line:column: message`; see [`LoadError`].
#![warn(missing_docs)]
#![forbid(unsafe_code)]

mod bitmap;
pub use bitmap::{load_environment, load_rgb};
mod error;
pub mod gltf;
pub mod measured;
pub mod mesh;
mod mitsuba;
pub mod nanovdb;
pub mod obj_scene;
pub mod pbrt;
mod props;
pub mod spectrum;
mod spheres;
mod volume;
mod xml;

pub use error::{ErrorKind, LoadError, Location, Result};

use lightpath::scene::SceneDesc;
use std::path::Path;

/// A loaded scene and the non-fatal problems met while loading it.
#[derive(Clone, Debug)]
pub struct LoadedScene {
    /// The scene.
    pub desc: SceneDesc,
    /// Warnings (clamped colours, unused defines, ignored extra sensors, …).
    pub warnings: Vec<String>,
}

/// Loads a scene file, choosing the loader by extension (`.xml`: Mitsuba 3; `.gltf`, `.glb`:
/// glTF 2.0; `.obj`: Wavefront OBJ with its MTL materials). `defines` override the scene's `<default>` parameters, like Mitsuba's
/// `-D name=value`.
pub fn load_scene(path: &Path, defines: &[(String, String)]) -> Result<LoadedScene> {
    load_scene_with(path, &LoadOptions { defines, ..LoadOptions::default() })
}

/// What a scene file is loaded with besides its own contents.
#[derive(Clone, Copy, Debug, Default)]
pub struct LoadOptions<'a> {
    /// `NAME=VALUE` pairs setting a Mitsuba scene's `<default>` parameters.
    pub defines: &'a [(String, String)],
    /// The camera to render, by its index in the file (glTF); `None`: the first one.
    pub camera: Option<usize>,
    /// The `KHR_materials_variants` variant to render, by name (glTF); `None`: each
    /// primitive's own material.
    pub variant: Option<&'a str>,
}

/// [`load_scene`] with all options.
pub fn load_scene_with(path: &Path, options: &LoadOptions) -> Result<LoadedScene> {
    const SUPPORTED: &str = ".xml (Mitsuba 3), .gltf and .glb (glTF 2.0), .obj (Wavefront, with MTL), .pbrt (pbrt-v4)";
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let misplaced = |message: &str| Err(LoadError::new(ErrorKind::Invalid, Some(Location::file(path)), message));
    match ext.as_deref() {
        Some("xml" | "obj" | "pbrt") if options.variant.is_some() => {
            misplaced("--variant picks a glTF file's KHR_materials_variants variant")
        }
        Some("xml") if options.camera.is_some() => {
            misplaced("--camera picks a glTF camera; a Mitsuba scene renders its own sensor")
        }
        Some("xml") => load_mitsuba(path, options.defines),
        Some("gltf" | "glb") if !options.defines.is_empty() => {
            misplaced("-D NAME=VALUE sets Mitsuba scene parameters; a glTF file has none")
        }
        Some("gltf" | "glb") => gltf::load_gltf(path, options.camera, options.variant),
        Some("obj") if !options.defines.is_empty() || options.camera.is_some() => {
            misplaced("-D and --camera do not apply to an OBJ file (it has no parameters and no camera)")
        }
        Some("obj") => obj_scene::load_obj_scene(path),
        Some("pbrt") if !options.defines.is_empty() || options.camera.is_some() => {
            misplaced("-D and --camera do not apply to a pbrt file")
        }
        Some("pbrt") => pbrt::load_pbrt(path),
        Some(ext) => Err(LoadError::new(
            ErrorKind::Unsupported,
            Some(Location::file(path)),
            format!("unsupported scene file extension \".{ext}\" (supported: {SUPPORTED})"),
        )),
        None => Err(LoadError::new(
            ErrorKind::Unsupported,
            Some(Location::file(path)),
            format!("scene file has no extension (supported: {SUPPORTED})"),
        )),
    }
}

/// Loads a Mitsuba 3 XML scene file.
pub fn load_mitsuba(path: &Path, defines: &[(String, String)]) -> Result<LoadedScene> {
    let text = std::fs::read_to_string(path).map_err(|e| LoadError::io(Some(Location::file(path)), path, &e))?;
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let dir = if dir.as_os_str().is_empty() { std::path::PathBuf::from(".") } else { dir };
    load_impl(&text, path, &dir, defines)
}

/// Loads a Mitsuba 3 XML scene from a string (messages name it `<string>`); relative file names
/// resolve against `base_dir`.
pub fn load_mitsuba_str(xml: &str, base_dir: &Path, defines: &[(String, String)]) -> Result<LoadedScene> {
    load_impl(xml, Path::new("<string>"), base_dir, defines)
}

fn load_impl(text: &str, file: &Path, dir: &Path, defines: &[(String, String)]) -> Result<LoadedScene> {
    let tree = xml::parse_tree(text, file, dir, defines)?;
    let loader = mitsuba::Loader::new(dir.to_path_buf(), tree.paths.clone());
    let (desc, mut warnings) = loader.load(&tree)?;
    let mut all = tree.warnings.clone();
    all.append(&mut warnings);
    Ok(LoadedScene { desc, warnings: all })
}
