//! Light transport: the path tracer.

mod path;

pub use path::{PathIntegrator, PathStats};
