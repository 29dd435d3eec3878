//! Bounding volume hierarchy (placeholder: replaced by the BVH work).
