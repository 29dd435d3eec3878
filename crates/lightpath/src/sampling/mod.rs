//! Sampling math (placeholder: replaced by the sampling work).
