//! film (in progress).
