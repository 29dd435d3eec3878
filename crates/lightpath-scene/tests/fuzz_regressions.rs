//! Replays inputs of the fuzz targets (fuzz/, not built in CI) through the same code the
//! targets run, so malformed input keeps ending in an error, never a panic. Kept in
//! tests/data/fuzz/TARGET/: a sample of each target's corpus (inputs, named by their SHA-1, that
//! reached new code: broken tokens, truncated headers, bad indices, odd parameters), and any
//! input that ever crashed a target, under `crash-*`, once fixed: so far one, of `measured`
//! (a BSDF sample whose reflectance, finite, overflowed when divided by cos θ). See the fuzz
//! crate's README for the runs.

#[path = "../../../fuzz/src/lib.rs"]
mod fuzz_targets;

use std::path::Path;

fn replay(target: &str, run: fn(&[u8])) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz").join(target);
    let mut inputs: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    inputs.sort();
    let mut failed = Vec::new();
    for input in &inputs {
        let data = std::fs::read(input).unwrap();
        if std::panic::catch_unwind(|| run(&data)).is_err() {
            failed.push(input.file_name().unwrap().to_string_lossy().into_owned());
        }
    }
    assert!(failed.is_empty(), "{target}: these kept crash inputs panic again: {failed:?}");
}

#[test]
fn mitsuba_xml_inputs() {
    replay("mitsuba_xml", fuzz_targets::mitsuba_xml);
}

#[test]
fn pbrt_inputs() {
    replay("pbrt", fuzz_targets::pbrt);
}

#[test]
fn obj_inputs() {
    replay("obj", fuzz_targets::obj);
}

#[test]
fn ply_inputs() {
    replay("ply", fuzz_targets::ply);
}

#[test]
fn measured_inputs() {
    replay("measured", fuzz_targets::measured);
}
