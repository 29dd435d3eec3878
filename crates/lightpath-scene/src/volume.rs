//! Mitsuba's binary grid volume files (`.vol`, the format of its `gridvolume`): the bytes
//! `VOL`, version 3, an int32 encoding (1: float32, the only one Mitsuba 3 reads), int32
//! resolutions x, y, z, an int32 channel count, a bounding box of six float32 (min x, y, z,
//! max x, y, z), then the samples as float32, x fastest, then y, then z, channels
//! interleaved; all little-endian.

use crate::error::{ErrorKind, LoadError, Location, Result};
use glam::Vec3;
use std::path::Path;

/// A grid read from a `.vol` file.
#[derive(Clone, Debug)]
pub struct VolFile {
    /// Samples along x, y, z.
    pub res: [usize; 3],
    /// Values per sample.
    pub channels: usize,
    /// The box the file says the grid covers (min, max).
    pub bbox: (Vec3, Vec3),
    /// The samples.
    pub data: Vec<f32>,
}

const HEADER: usize = 48;

/// Reads the `.vol` file at `path` (named at `loc`).
pub fn read_vol(path: &Path, loc: &Location) -> Result<VolFile> {
    let bytes = std::fs::read(path).map_err(|e| LoadError::io(Some(loc.clone()), path, &e))?;
    parse_vol(&bytes).map_err(|m| {
        LoadError::new(ErrorKind::Parse, Some(loc.clone()), format!("grid volume \"{}\": {m}", path.display()))
    })
}

/// The grid in `bytes`, or what is wrong with them.
fn parse_vol(bytes: &[u8]) -> std::result::Result<VolFile, String> {
    if bytes.len() < HEADER || &bytes[..3] != b"VOL" {
        return Err("not a Mitsuba volume file (it must begin with \"VOL\" and a 48-byte header)".into());
    }
    if bytes[3] != 3 {
        return Err(format!("file format version {} (Mitsuba writes and reads version 3)", bytes[3]));
    }
    let word = |i: usize| <[u8; 4]>::try_from(&bytes[4 + 4 * i..8 + 4 * i]).expect("four bytes");
    let int = |i: usize| i32::from_le_bytes(word(i));
    let float = |i: usize| f32::from_le_bytes(word(i));
    if int(0) != 1 {
        return Err(format!("encoding {} (only 1, float32 values, is supported)", int(0)));
    }
    let dims = [int(1), int(2), int(3), int(4)];
    if dims.iter().any(|&d| d <= 0) {
        return Err(format!("resolution {}×{}×{} with {} channels", dims[0], dims[1], dims[2], dims[3]));
    }
    let [x, y, z, channels] = dims.map(|d| d as usize);
    let values = [x, y, z, channels].iter().try_fold(1usize, |n, &d| n.checked_mul(d));
    let expected = values.and_then(|n| n.checked_mul(4)).and_then(|n| n.checked_add(HEADER));
    if expected != Some(bytes.len()) {
        return Err(format!(
            "{x}×{y}×{z} samples of {channels} channels need {} bytes, the file has {}",
            expected.map_or("more than usize::MAX".into(), |n| n.to_string()),
            bytes.len()
        ));
    }
    let bbox = (Vec3::new(float(5), float(6), float(7)), Vec3::new(float(8), float(9), float(10)));
    let data = bytes[HEADER..].chunks_exact(4).map(|c| f32::from_le_bytes(c.try_into().expect("four bytes"))).collect();
    Ok(VolFile { res: [x, y, z], channels, bbox, data })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A file's bytes: header fields, then values.
    fn vol(version: u8, encoding: i32, dims: [i32; 4], values: &[f32]) -> Vec<u8> {
        let mut b = b"VOL".to_vec();
        b.push(version);
        for v in [encoding].iter().chain(&dims) {
            b.extend(v.to_le_bytes());
        }
        for v in [-1.0f32, 0.0, 2.0, 1.0, 3.0, 4.0].iter().chain(values) {
            b.extend(v.to_le_bytes());
        }
        b
    }

    #[test]
    fn reads_the_header_and_the_samples_in_order() {
        let values: Vec<f32> = (0..12).map(|i| i as f32).collect();
        let g = parse_vol(&vol(3, 1, [2, 3, 2, 1], &values)).unwrap();
        assert_eq!((g.res, g.channels), ([2, 3, 2], 1));
        assert_eq!(g.bbox, (Vec3::new(-1.0, 0.0, 2.0), Vec3::new(1.0, 3.0, 4.0)));
        assert_eq!(g.data, values);
    }

    #[test]
    fn rejects_bad_files_saying_why() {
        let err = |b: &[u8]| parse_vol(b).unwrap_err();
        assert!(err(b"VOX").contains("not a Mitsuba volume"));
        assert!(err(&vol(2, 1, [1, 1, 1, 1], &[0.0])).contains("version 2"));
        assert!(err(&vol(3, 2, [1, 1, 1, 1], &[0.0])).contains("encoding 2"));
        assert!(err(&vol(3, 1, [1, 0, 1, 1], &[])).contains("resolution"));
        // Truncated, and a header claiming more than memory could hold: no allocation.
        assert!(err(&vol(3, 1, [2, 2, 2, 1], &[0.0; 7])).contains("need 80 bytes, the file has 76"));
        assert!(err(&vol(3, 1, [i32::MAX; 4], &[])).contains("need"));
    }
}
