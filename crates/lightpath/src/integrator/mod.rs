//! Light transport: the path tracer.

mod path;
pub mod samples;

pub use path::{PathIntegrator, PathStats};
