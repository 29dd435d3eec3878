//! Geometry: triangle meshes, the watertight ray–triangle test and surface interactions.

mod mesh;
pub mod triangle;

pub use mesh::TriangleMesh;
