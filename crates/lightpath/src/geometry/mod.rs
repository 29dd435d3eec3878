//! Geometry: triangle meshes, the watertight ray–triangle test, round curves and surface
//! interactions.

pub mod curve;
mod interaction;
mod mesh;
pub mod triangle;

pub use interaction::{offset_ray_origin, sphere_uv, triangle_tangents, SurfaceHit, NOT_INSTANCED, SHADOW_EPSILON};
pub use mesh::{Placement, TriangleMesh};
