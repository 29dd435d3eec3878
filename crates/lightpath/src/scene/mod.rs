//! Scenes: the description loaders produce, and the validated, renderable scene.

mod desc;

pub use desc::*;
