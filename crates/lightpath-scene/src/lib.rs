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
mod error;
pub mod mesh;
mod mitsuba;
mod props;
pub mod spectrum;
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

/// Loads a scene file, choosing the loader by extension (`.xml`: Mitsuba 3). `defines` override
/// the scene's `<default>` parameters, like Mitsuba's `-D name=value`.
pub fn load_scene(path: &Path, defines: &[(String, String)]) -> Result<LoadedScene> {
    match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("xml") => load_mitsuba(path, defines),
        Some(ext) => Err(LoadError::new(
            ErrorKind::Unsupported,
            Some(Location::file(path)),
            format!("unsupported scene file extension \".{ext}\" (supported: .xml)"),
        )),
        None => Err(LoadError::new(
            ErrorKind::Unsupported,
            Some(Location::file(path)),
            "scene file has no extension (supported: .xml)",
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
