//! integrator (in progress).
