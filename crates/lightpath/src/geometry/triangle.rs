//! Watertight ray–triangle intersection (placeholder).
