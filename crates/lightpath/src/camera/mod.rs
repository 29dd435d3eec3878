//! camera (in progress).
