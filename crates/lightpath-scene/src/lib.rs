//! Scene loaders for lightpath (in progress).
