//! Rendering loop (in progress).
