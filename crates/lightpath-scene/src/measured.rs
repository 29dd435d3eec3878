//! Measured BSDF files (`.bsdf`, the RGL material database): Mitsuba's tensor exchange format
//! holding the tables of Dupuy & Jakob 2018 (see `lightpath::bsdf::MeasuredData`).
//!
//! The format: the 12 bytes `tensor_file\0`, version 1.0 (two bytes), a little-endian u32
//! field count, then per field its name (u16 length and UTF-8 bytes), its rank (u16), its
//! element type (u8: 1 = u8, 10 = f32, among others), the u64 offset of its data in the file
//! and its u64 extents; the data follow, little-endian, the last axis fastest.
//!
//! RGB files carry the reflectance as `rgb`; spectral ones as `spectra` over `wavelengths`
//! (nm), which are projected here to linear sRGB per table entry, as a reflectance under D65
//! (the projection is linear, so it commutes with the renderer's interpolation of the
//! table). pbrt-v4 reads only spectral files and Mitsuba each kind only in its own kind of
//! variant; lightpath, which renders in RGB, takes both.

use crate::error::{ErrorKind, LoadError, Location, Result};
use crate::spectrum::reflectance_to_srgb;
use lightpath::bsdf::{MeasuredArray, MeasuredData, MeasuredTables};
use std::collections::HashMap;
use std::path::Path;

/// One field of a tensor file: its element type code, extents and raw little-endian bytes.
struct Field {
    dtype: u8,
    shape: Vec<usize>,
    bytes: Vec<u8>,
}

/// The bytes per element of each type code of the format (u8, i8, u16, i16, u32, i32, u64,
/// i64, f16, f32, f64).
fn element_size(dtype: u8) -> Option<usize> {
    Some(match dtype {
        1 | 2 => 1,
        3 | 4 | 9 => 2,
        5 | 6 | 10 => 4,
        7 | 8 | 11 => 8,
        _ => return None,
    })
}

/// Parses a tensor file's header and fields; `err` builds an error naming the file.
fn parse_tensor_file(bytes: &[u8], err: &dyn Fn(String) -> LoadError) -> Result<HashMap<String, Field>> {
    let mut at = 0usize;
    let mut take = |n: usize| -> Result<&[u8]> {
        let s = at.checked_add(n).and_then(|end| bytes.get(at..end)).ok_or_else(|| err("truncated header".into()))?;
        at += n;
        Ok(s)
    };
    if take(12)? != b"tensor_file\0" {
        return Err(err("not a tensor file (its header is not \"tensor_file\")".into()));
    }
    let version = take(2)?;
    if version != [1, 0] {
        return Err(err(format!("tensor file version {}.{} (supported: 1.0)", version[0], version[1])));
    }
    let u16_at = |b: &[u8]| u16::from_le_bytes([b[0], b[1]]) as usize;
    let u64_at = |b: &[u8]| u64::from_le_bytes(b.try_into().unwrap());
    let count = u32::from_le_bytes(take(4)?.try_into().unwrap()) as usize;
    let mut fields = HashMap::new();
    for _ in 0..count {
        let len = u16_at(take(2)?);
        let name = String::from_utf8(take(len)?.to_vec()).map_err(|_| err("a field name is not UTF-8".into()))?;
        let rank = u16_at(take(2)?);
        let dtype = take(1)?[0];
        let offset = u64_at(take(8)?);
        let mut shape = Vec::with_capacity(rank);
        for _ in 0..rank {
            shape.push(
                usize::try_from(u64_at(take(8)?)).map_err(|_| err(format!("field \"{name}\": extent too large")))?,
            );
        }
        let size = element_size(dtype).ok_or_else(|| err(format!("field \"{name}\": unknown element type {dtype}")))?;
        let end = shape
            .iter()
            .try_fold(size, |n, &e| n.checked_mul(e))
            .and_then(|n| usize::try_from(offset).ok()?.checked_add(n).map(|end| (n, end)));
        let data = end
            .and_then(|(_, end)| bytes.get(usize::try_from(offset).ok()?..end))
            .ok_or_else(|| err(format!("field \"{name}\" of shape {shape:?} runs past the end of the file")))?;
        fields.insert(name, Field { dtype, shape, bytes: data.to_vec() });
    }
    Ok(fields)
}

/// Reads a measured BSDF file. Errors name the file and what is wrong with it.
pub fn load_measured(path: &Path, loc: &Location) -> Result<MeasuredData> {
    let bytes = std::fs::read(path).map_err(|e| LoadError::io(Some(loc.clone()), path, &e))?;
    let file = Location::file(path);
    let err = |m: String| LoadError::invalid(&file, format!("measured BSDF: {m}"));
    let mut fields = parse_tensor_file(&bytes, &err)?;
    let spectral = fields.contains_key("wavelengths");
    let mut take = |name: &str, dtype: u8| -> Result<Field> {
        let f = fields.remove(name).ok_or_else(|| err(format!("no field \"{name}\"")))?;
        if f.dtype != dtype {
            let want = if dtype == 10 { "float32" } else { "uint8" };
            return Err(err(format!("field \"{name}\" is not {want} (element type {})", f.dtype)));
        }
        Ok(f)
    };
    let floats =
        |f: Field| -> Vec<f32> { f.bytes.chunks_exact(4).map(|b| f32::from_le_bytes(b.try_into().unwrap())).collect() };
    let array = |f: Field| MeasuredArray { shape: f.shape.clone(), data: floats(f) };
    let vector = |name: &str, f: Field| -> Result<Vec<f32>> {
        if f.shape.len() != 1 {
            return Err(err(format!("field \"{name}\" has shape {:?}; expected one axis", f.shape)));
        }
        Ok(floats(f))
    };
    let description = String::from_utf8_lossy(&take("description", 1)?.bytes).into_owned();
    let jacobian = take("jacobian", 1)?;
    if jacobian.bytes.len() != 1 {
        return Err(err(format!("field \"jacobian\" has shape {:?}; expected [1]", jacobian.shape)));
    }
    let theta_i = vector("theta_i", take("theta_i", 10)?)?;
    let phi_i = vector("phi_i", take("phi_i", 10)?)?;
    let rgb = if spectral {
        let wavelengths = vector("wavelengths", take("wavelengths", 10)?)?;
        project_spectra(array(take("spectra", 10)?), &wavelengths).map_err(err)?
    } else {
        array(take("rgb", 10)?)
    };
    let tables = MeasuredTables {
        description,
        theta_i,
        phi_i,
        ndf: array(take("ndf", 10)?),
        sigma: array(take("sigma", 10)?),
        vndf: array(take("vndf", 10)?),
        luminance: array(take("luminance", 10)?),
        rgb,
        jacobian: jacobian.bytes[0] != 0,
    };
    MeasuredData::new(tables).map_err(err)
}

/// A `[φ, θ, λ, y, x]` table of spectra as `[φ, θ, 3, y, x]` linear sRGB. The spectrum between
/// the listed wavelengths is linear and beyond them constant, as the renderers interpolate it;
/// negative values count as 0, as in pbrt-v4.
fn project_spectra(spectra: MeasuredArray, wavelengths: &[f32]) -> std::result::Result<MeasuredArray, String> {
    let n_lambda = wavelengths.len();
    // Every extent positive: a zero one would make the product, hence the data, empty
    // whatever the others claim.
    let count = spectra.shape.iter().try_fold(1usize, |n, &e| n.checked_mul(e).filter(|_| e > 0));
    if spectra.shape.len() != 5 || spectra.shape[2] != n_lambda || count != Some(spectra.data.len()) {
        return Err(format!("\"spectra\" has shape {:?}; expected [φ, θ, {n_lambda}, n, n]", spectra.shape));
    }
    if n_lambda == 0 || wavelengths.iter().any(|w| !w.is_finite()) || wavelengths.windows(2).any(|w| w[0] >= w[1]) {
        return Err("\"wavelengths\" must be finite and strictly ascending".into());
    }
    // The colour of each wavelength's hat function: the projection of any table entry is the
    // sum of these weighted by its values.
    let wl: Vec<f64> = wavelengths.iter().map(|&w| w as f64).collect();
    let weights: Vec<[f64; 3]> = (0..n_lambda).map(|k| reflectance_to_srgb(|w| hat(&wl, k, w))).collect();
    let plane = spectra.shape[3] * spectra.shape[4];
    let views = spectra.shape[0] * spectra.shape[1];
    let mut rgb = vec![0.0f32; views * 3 * plane];
    for v in 0..views {
        for c in 0..3 {
            let out = &mut rgb[(v * 3 + c) * plane..(v * 3 + c + 1) * plane];
            for (k, w) in weights.iter().enumerate() {
                let src = &spectra.data[(v * n_lambda + k) * plane..(v * n_lambda + k + 1) * plane];
                for (o, s) in out.iter_mut().zip(src) {
                    *o += (s.max(0.0) as f64 * w[c]) as f32;
                }
            }
        }
    }
    let mut shape = spectra.shape;
    shape[2] = 3;
    Ok(MeasuredArray { shape, data: rgb })
}

/// The interpolation weight of entry `k` of the wavelengths `wl` at `w`: linear between
/// neighbours, the end entries held beyond the ends.
fn hat(wl: &[f64], k: usize, w: f64) -> f64 {
    let n = wl.len();
    if n == 1 {
        return 1.0;
    }
    let w = w.clamp(wl[0], wl[n - 1]);
    let j = wl.partition_point(|&x| x < w).clamp(1, n - 1);
    let t = (w - wl[j - 1]) / (wl[j] - wl[j - 1]);
    if k == j - 1 {
        1.0 - t
    } else if k == j {
        t
    } else {
        0.0
    }
}

/// Builds an error for a `measured` plugin whose file is missing.
pub(crate) fn missing_file(loc: &Location, name: &str) -> LoadError {
    LoadError::new(ErrorKind::Io, Some(loc.clone()), format!("measured BSDF file \"{name}\" not found"))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Writes a tensor file with the given fields (name, type code, shape, little-endian
    /// bytes), as Mitsuba's `tensor_io.write` lays it out.
    pub(crate) fn write_tensor_file(path: &Path, fields: &[(&str, u8, Vec<usize>, Vec<u8>)]) {
        let mut header = b"tensor_file\0".to_vec();
        header.extend([1, 0]);
        header.extend((fields.len() as u32).to_le_bytes());
        let header_len = header.len()
            + fields.iter().map(|(name, _, shape, _)| 2 + name.len() + 2 + 1 + 8 + 8 * shape.len()).sum::<usize>();
        let mut offset = header_len;
        let mut body: Vec<u8> = Vec::new();
        for (name, dtype, shape, bytes) in fields {
            header.extend((name.len() as u16).to_le_bytes());
            header.extend(name.as_bytes());
            header.extend((shape.len() as u16).to_le_bytes());
            header.push(*dtype);
            header.extend((offset as u64).to_le_bytes());
            for &e in shape {
                header.extend((e as u64).to_le_bytes());
            }
            body.extend(bytes);
            offset += bytes.len();
        }
        header.extend(body);
        std::fs::write(path, header).unwrap();
    }

    pub(crate) fn f32_bytes(v: &[f32]) -> Vec<u8> {
        v.iter().flat_map(|x| x.to_le_bytes()).collect()
    }

    /// A small valid isotropic RGB file: constant tables, so that every entry is known.
    pub(crate) fn small_rgb_fields(rgb: [f32; 3]) -> Vec<(&'static str, u8, Vec<usize>, Vec<u8>)> {
        let n = 4;
        let plane = vec![1.0f32; n * n];
        let colour: Vec<f32> = (0..2).flat_map(|_| rgb.iter().flat_map(|&c| vec![c; n * n])).collect();
        vec![
            ("description", 1, vec![5], b"small".to_vec()),
            ("jacobian", 1, vec![1], vec![1]),
            ("theta_i", 10, vec![2], f32_bytes(&[0.0, 1.2])),
            ("phi_i", 10, vec![1], f32_bytes(&[0.0])),
            ("ndf", 10, vec![n, n], f32_bytes(&plane)),
            ("sigma", 10, vec![n, n], f32_bytes(&plane)),
            ("vndf", 10, vec![1, 2, n, n], f32_bytes(&[plane.clone(), plane.clone()].concat())),
            ("luminance", 10, vec![1, 2, n, n], f32_bytes(&[plane.clone(), plane.clone()].concat())),
            ("rgb", 10, vec![1, 2, 3, n, n], f32_bytes(&colour)),
        ]
    }

    fn dir() -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("lightpath-measured-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn reads_an_rgb_file() {
        let path = dir().join("rgb.bsdf");
        write_tensor_file(&path, &small_rgb_fields([0.5, 0.25, 0.125]));
        let data = load_measured(&path, &Location::file(&path)).unwrap();
        assert_eq!(data.description(), "small");
    }

    /// A spectral file's reflectance becomes the sRGB of its spectra: a flat spectrum of 0.5
    /// is grey 0.5 under D65, and the same file written as RGB evaluates alike.
    #[test]
    fn projects_spectral_files_to_srgb() {
        let n = 4;
        let wavelengths: Vec<f32> = (0..=16).map(|i| 360.0 + 40.0 * i as f32).collect();
        let mut fields = small_rgb_fields([0.5, 0.5, 0.5]);
        fields.retain(|f| f.0 != "rgb");
        let flat = vec![0.5f32; 2 * wavelengths.len() * n * n];
        fields.push(("wavelengths", 10, vec![wavelengths.len()], f32_bytes(&wavelengths)));
        fields.push(("spectra", 10, vec![1, 2, wavelengths.len(), n, n], f32_bytes(&flat)));
        let spectral = dir().join("spectral.bsdf");
        write_tensor_file(&spectral, &fields);
        let rgb = dir().join("grey.bsdf");
        write_tensor_file(&rgb, &small_rgb_fields([0.5, 0.5, 0.5]));
        let a = lightpath::bsdf::Measured::new(std::sync::Arc::new(
            load_measured(&spectral, &Location::file(&spectral)).unwrap(),
        ));
        let b =
            lightpath::bsdf::Measured::new(std::sync::Arc::new(load_measured(&rgb, &Location::file(&rgb)).unwrap()));
        let (wo, wi) = (
            lightpath::math::Vec3::new(0.3, 0.1, 0.9).normalize(),
            lightpath::math::Vec3::new(-0.2, 0.3, 0.8).normalize(),
        );
        let (fa, fb) = (a.eval(wo, wi), b.eval(wo, wi));
        for c in 0..3 {
            assert!((fa[c] / fb[c] - 1.0).abs() < 2e-3, "{fa:?} vs {fb:?}");
        }
    }

    /// Broken files are refused with the file's name and the fault.
    #[test]
    fn rejects_broken_files() {
        let d = dir();
        let cases: Vec<(&str, Box<dyn Fn(&Path)>, &str)> = vec![
            (
                "notatensor.bsdf",
                Box::new(|p: &Path| std::fs::write(p, b"hello world, not a tensor").unwrap()),
                "not a tensor file",
            ),
            (
                "truncated.bsdf",
                Box::new(|p: &Path| std::fs::write(p, b"tensor_file\0\x01\x00\x05").unwrap()),
                "truncated",
            ),
            (
                "missing.bsdf",
                Box::new(|p: &Path| {
                    let mut f = small_rgb_fields([1.0; 3]);
                    f.retain(|f| f.0 != "vndf");
                    write_tensor_file(p, &f)
                }),
                "no field \"vndf\"",
            ),
            (
                "shape.bsdf",
                Box::new(|p: &Path| {
                    let mut f = small_rgb_fields([1.0; 3]);
                    f[6].2 = vec![1, 3, 4, 4];
                    write_tensor_file(p, &f)
                }),
                "\"vndf\"",
            ),
        ];
        for (name, write, expect) in cases {
            let path = d.join(name);
            write(&path);
            let e = load_measured(&path, &Location::file(&path)).unwrap_err().to_string();
            assert!(e.contains(name) && e.contains(expect), "{e}");
        }
        // Spectra with an empty axis beside a huge one: no data, and no 2⁴⁰-step loop.
        let path = d.join("empty_axis.bsdf");
        let mut f = small_rgb_fields([1.0; 3]);
        f.retain(|f| f.0 != "rgb");
        f.push(("wavelengths", 10, vec![2], f32_bytes(&[400.0, 700.0])));
        f.push(("spectra", 10, vec![1 << 40, 1, 2, 0, 4], Vec::new()));
        write_tensor_file(&path, &f);
        let e = load_measured(&path, &Location::file(&path)).unwrap_err().to_string();
        assert!(e.contains("\"spectra\" has shape"), "{e}");
        // A field whose extents claim more data than the file has.
        let path = d.join("huge.bsdf");
        let mut f = small_rgb_fields([1.0; 3]);
        f[4].2 = vec![1 << 30, 1 << 30];
        write_tensor_file(&path, &f);
        let e = load_measured(&path, &Location::file(&path)).unwrap_err().to_string();
        assert!(e.contains("runs past the end"), "{e}");
    }

    /// Mitsuba's `measured` reads the file next to the scene and is one-sided; a missing
    /// file is an error at the parameter's line naming the file.
    #[test]
    fn mitsuba_measured() {
        let d = dir().join("mitsuba");
        std::fs::create_dir_all(&d).unwrap();
        write_tensor_file(&d.join("paint.bsdf"), &small_rgb_fields([0.5, 0.25, 0.125]));
        let xml = |file: &str| {
            format!(
                r#"<scene version="3.0.0">
<sensor type="perspective"/>
<shape type="sphere">
    <bsdf type="measured">
        <string name="filename" value="{file}"/>
    </bsdf>
</shape>
</scene>"#
            )
        };
        let desc = crate::load_mitsuba_str(&xml("paint.bsdf"), &d, &[]).unwrap_or_else(|e| panic!("{e}")).desc;
        let m = &desc.shapes[0].material;
        assert!(matches!(m.front, lightpath::scene::BsdfDesc::Measured(_)) && m.back.is_none(), "{m:?}");
        let e = crate::load_mitsuba_str(&xml("absent.bsdf"), &d, &[]).unwrap_err().to_string();
        assert!(e.contains("absent.bsdf") && e.contains(":5:"), "{e}");
    }

    /// pbrt-v4's `measured` acts on both sides, and materials naming one file share its
    /// tables.
    #[test]
    fn pbrt_measured() {
        let d = dir().join("pbrt");
        std::fs::create_dir_all(&d).unwrap();
        write_tensor_file(&d.join("paint.bsdf"), &small_rgb_fields([0.5, 0.25, 0.125]));
        let scene = d.join("scene.pbrt");
        std::fs::write(
            &scene,
            r#"Camera "perspective"
WorldBegin
AttributeBegin
  Material "measured" "string filename" "paint.bsdf"
  Shape "sphere"
AttributeEnd
MakeNamedMaterial "again" "string type" "measured" "string filename" "paint.bsdf"
NamedMaterial "again"
Shape "sphere"
"#,
        )
        .unwrap();
        let desc = crate::load_scene(&scene, &[]).unwrap_or_else(|e| panic!("{e}")).desc;
        let tables = |i: usize| match (&desc.shapes[i].material.front, &desc.shapes[i].material.back) {
            (lightpath::scene::BsdfDesc::Measured(a), Some(lightpath::scene::BsdfDesc::Measured(_))) => a.clone(),
            other => panic!("{other:?}"),
        };
        assert!(std::sync::Arc::ptr_eq(&tables(0), &tables(1)));
        std::fs::write(&scene, "WorldBegin\nMaterial \"measured\" \"string filename\" \"absent.bsdf\"\n").unwrap();
        let e = crate::load_scene(&scene, &[]).unwrap_err().to_string();
        assert!(e.contains("absent.bsdf") && e.contains("scene.pbrt:2"), "{e}");
    }
}
