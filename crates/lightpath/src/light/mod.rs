//! light (in progress).
