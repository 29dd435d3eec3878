//! Mitsuba's `serialized` meshes: one or more shapes, each a little-endian header (the format
//! id 0x041C and a version, 3 or 4) followed by a zlib stream of flags, (version 4) a
//! NUL-terminated name, the vertex and face counts (u64), the positions, then optional
//! normals, texture coordinates and colours per vertex (f32 or f64 by the flags), then the
//! faces (u32 indices, u64 above 2³² vertices). A table of the shapes' byte offsets (u64 in
//! version 4, u32 in version 3) and their count (u32) ends the file.
//!
//! As in Mitsuba 3, the file's face-normal flag is not read: the scene's `face_normals`
//! decides.

use crate::error::{LoadError, Location, Result};
use flate2::read::ZlibDecoder;
use glam::{Vec2, Vec3};
use lightpath::color::Rgb;
use lightpath::geometry::TriangleMesh;
use std::io::Read;
use std::path::Path;

const FORMAT_ID: u16 = 0x041C;
const HAS_NORMALS: u32 = 0x0001;
const HAS_TEXCOORDS: u32 = 0x0002;
const HAS_COLORS: u32 = 0x0008;
const SINGLE_PRECISION: u32 = 0x1000;
const DOUBLE_PRECISION: u32 = 0x2000;

/// Reads shape `index` of a serialized file's bytes; `file` names it in messages.
pub fn parse_serialized(data: &[u8], index: u32, file: &Path) -> Result<TriangleMesh> {
    let whole = Location::file(file);
    let err = |msg: String| LoadError::parse(whole.clone(), msg);
    let u16_at = |at: usize| data.get(at..at + 2).map(|b| u16::from_le_bytes([b[0], b[1]]));
    let (Some(FORMAT_ID), Some(first_version)) = (u16_at(0), u16_at(2)) else {
        return Err(err("not a Mitsuba serialized mesh (no 0x041C header)".into()));
    };
    let offset = if index == 0 {
        0
    } else {
        // The offsets table: `count` entries before the final u32 count.
        let n = data.len();
        let count = data.get(n.saturating_sub(4)..).map_or(0, |b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]));
        if index >= count {
            return Err(err(format!("shape_index {index} is out of range: the file holds {count} shapes")));
        }
        let width = if first_version >= 4 { 8 } else { 4 };
        let at =
            (count as usize).checked_mul(width).and_then(|t| n.checked_sub(4 + t)).map(|t| t + index as usize * width);
        let entry =
            at.and_then(|a| data.get(a..a + width)).ok_or_else(|| err("the shape offset table is truncated".into()))?;
        let mut b = [0u8; 8];
        b[..width].copy_from_slice(entry);
        usize::try_from(u64::from_le_bytes(b)).map_err(|_| err("a shape offset is out of range".into()))?
    };
    let (Some(FORMAT_ID), Some(version)) = (u16_at(offset), u16_at(offset + 2)) else {
        return Err(err(format!("shape {index} at byte {offset} has no 0x041C header")));
    };
    if !(3..=4).contains(&version) {
        return Err(err(format!("shape {index}: unsupported serialized version {version} (3 or 4)")));
    }
    let mut r = Stream { inner: ZlibDecoder::new(&data[offset + 4..]), index, file };
    let flags = r.u32()?;
    if version == 4 {
        // The shape's name, unused.
        while r.bytes::<1>()?[0] != 0 {}
    }
    let double = match flags & (SINGLE_PRECISION | DOUBLE_PRECISION) {
        SINGLE_PRECISION => false,
        DOUBLE_PRECISION => true,
        _ => return Err(err(format!("shape {index}: the flags 0x{flags:x} give no single or double precision"))),
    };
    let (vertices, faces) = (r.u64()?, r.u64()?);
    if vertices == 0 || faces == 0 || vertices > u32::MAX as u64 || faces > u32::MAX as u64 {
        return Err(err(format!("shape {index}: {vertices} vertices and {faces} faces (each must be 1 to 2³²−1)")));
    }
    let (nv, nf) = (vertices as usize, faces as usize);
    let read_vec3 = |r: &mut Stream| -> Result<Vec<Vec3>> {
        // Counts come from the file: grow as data arrives rather than trusting them up front.
        let mut v = Vec::with_capacity(nv.min(1 << 20));
        for _ in 0..nv {
            v.push(Vec3::new(r.real(double)?, r.real(double)?, r.real(double)?));
        }
        Ok(v)
    };
    let positions = read_vec3(&mut r)?;
    let normals = if flags & HAS_NORMALS != 0 { Some(read_vec3(&mut r)?) } else { None };
    let uvs = if flags & HAS_TEXCOORDS != 0 {
        let mut v = Vec::with_capacity(nv.min(1 << 20));
        for _ in 0..nv {
            v.push(Vec2::new(r.real(double)?, r.real(double)?));
        }
        Some(v)
    } else {
        None
    };
    let vertex_colors = if flags & HAS_COLORS != 0 {
        Some(read_vec3(&mut r)?.into_iter().map(|c| Rgb::new(c.x, c.y, c.z)).collect())
    } else {
        None
    };
    let mut indices = Vec::with_capacity(nf.min(1 << 20));
    for _ in 0..nf {
        let t = [r.u32()?, r.u32()?, r.u32()?];
        if let Some(&i) = t.iter().find(|&&i| i as usize >= nv) {
            return Err(err(format!("shape {index}: face index {i} out of range ({nv} vertices)")));
        }
        indices.push(t);
    }
    // Read to the stream's end, so that zlib's checksum vouches for the data.
    std::io::copy(&mut r.inner, &mut std::io::sink()).map_err(|e| err(format!("shape {index}: corrupt data ({e})")))?;
    Ok(TriangleMesh { positions, normals, uvs, indices, vertex_colors, ..Default::default() })
}

/// The decompressed stream of one shape.
struct Stream<'a> {
    inner: ZlibDecoder<&'a [u8]>,
    index: u32,
    file: &'a Path,
}

impl Stream<'_> {
    fn bytes<const N: usize>(&mut self) -> Result<[u8; N]> {
        let mut b = [0u8; N];
        self.inner.read_exact(&mut b).map_err(|e| {
            LoadError::parse(
                Location::file(self.file),
                format!("shape {}: truncated or corrupt data ({e})", self.index),
            )
        })?;
        Ok(b)
    }
    fn u32(&mut self) -> Result<u32> {
        Ok(u32::from_le_bytes(self.bytes()?))
    }
    fn u64(&mut self) -> Result<u64> {
        Ok(u64::from_le_bytes(self.bytes()?))
    }
    fn real(&mut self, double: bool) -> Result<f32> {
        Ok(if double { f64::from_le_bytes(self.bytes()?) as f32 } else { f32::from_le_bytes(self.bytes()?) })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use flate2::write::ZlibEncoder;
    use std::io::Write;

    /// One shape as Mitsuba writes it (its `Mesh::write` layout), with `version` 3 or 4.
    fn shape(positions: &[[f64; 3]], faces: &[[u32; 3]], normals: bool, double: bool, version: u16) -> Vec<u8> {
        let mut body = Vec::new();
        let flags = if double { DOUBLE_PRECISION } else { SINGLE_PRECISION } | if normals { HAS_NORMALS } else { 0 };
        body.extend(flags.to_le_bytes());
        if version == 4 {
            body.extend(b"mesh\0");
        }
        body.extend((positions.len() as u64).to_le_bytes());
        body.extend((faces.len() as u64).to_le_bytes());
        let real = |x: f64, out: &mut Vec<u8>| {
            if double {
                out.extend(x.to_le_bytes())
            } else {
                out.extend((x as f32).to_le_bytes())
            }
        };
        for p in positions {
            p.iter().for_each(|&x| real(x, &mut body));
        }
        if normals {
            for _ in positions {
                [0.0, 0.0, 2.0].iter().for_each(|&x| real(x, &mut body));
            }
        }
        for f in faces {
            f.iter().for_each(|i| body.extend(i.to_le_bytes()));
        }
        let mut z = ZlibEncoder::new(Vec::new(), flate2::Compression::default());
        z.write_all(&body).unwrap();
        let mut out = FORMAT_ID.to_le_bytes().to_vec();
        out.extend(version.to_le_bytes());
        out.extend(z.finish().unwrap());
        out
    }

    fn file(shapes: &[Vec<u8>], version: u16) -> Vec<u8> {
        let mut out = Vec::new();
        let mut offsets = Vec::new();
        for s in shapes {
            offsets.push(out.len() as u64);
            out.extend(s);
        }
        for o in offsets {
            if version == 4 {
                out.extend(o.to_le_bytes())
            } else {
                out.extend((o as u32).to_le_bytes())
            }
        }
        out.extend((shapes.len() as u32).to_le_bytes());
        out
    }

    const TRI: [[f64; 3]; 3] = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]];
    const QUAD: [[f64; 3]; 4] = [[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [1.0, 1.0, 0.0], [-1.0, 1.0, 0.0]];

    #[test]
    fn shapes_by_index_in_both_versions_and_precisions() {
        let p = Path::new("m.serialized");
        for version in [3, 4] {
            let data = file(
                &[
                    shape(&TRI, &[[0, 1, 2]], false, false, version),
                    shape(&QUAD, &[[0, 1, 2], [0, 2, 3]], true, true, version),
                ],
                version,
            );
            let a = parse_serialized(&data, 0, p).unwrap();
            assert_eq!((a.positions.len(), a.indices.len(), a.normals.is_none()), (3, 1, true));
            assert_eq!(a.positions[1], Vec3::new(2.0, 0.0, 0.0));
            let b = parse_serialized(&data, 1, p).unwrap();
            assert_eq!(
                (b.positions.len(), b.indices, b.normals.as_ref().unwrap()[3]),
                (4, vec![[0, 1, 2], [0, 2, 3]], Vec3::new(0.0, 0.0, 2.0))
            );
            let e = parse_serialized(&data, 2, p).unwrap_err().to_string();
            assert!(e.contains("m.serialized") && e.contains("holds 2 shapes"), "{e}");
        }
    }

    #[test]
    fn corrupt_files_are_errors_naming_the_file() {
        let p = Path::new("bad.serialized");
        let good = file(&[shape(&QUAD, &[[0, 1, 2], [0, 2, 3]], false, false, 4)], 4);
        let mut out_of_range = file(&[shape(&QUAD, &[[0, 1, 7]], false, false, 4)], 4);
        let cases: Vec<(Vec<u8>, &str)> = vec![
            (b"ply\n".to_vec(), "not a Mitsuba serialized mesh"),
            (good[..good.len() / 2].to_vec(), "truncated or corrupt"),
            (std::mem::take(&mut out_of_range), "face index 7 out of range"),
        ];
        for (data, want) in cases {
            let e = parse_serialized(&data, 0, p).unwrap_err().to_string();
            assert!(e.contains("bad.serialized") && e.contains(want), "{e}");
        }
        let mut flipped = good.clone();
        let k = flipped.len() / 3;
        flipped[k] ^= 0xFF;
        assert!(parse_serialized(&flipped, 0, p).is_err(), "a corrupted zlib stream must not load");
    }
}
