//! Geometry: triangle meshes, the watertight ray–triangle test and surface interactions.

mod interaction;
mod mesh;
pub mod triangle;

pub use interaction::{offset_ray_origin, sphere_uv, triangle_tangents, SurfaceHit, NOT_INSTANCED, SHADOW_EPSILON};
pub use mesh::{Placement, TriangleMesh};
