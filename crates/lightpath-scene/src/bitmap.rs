//! Image files for textures, environment maps and image comparisons: PNG, JPEG, WebP, TGA and
//! Radiance HDR through the `image` crate, OpenEXR through `exr`, PFM (portable float map)
//! read here, decoded to linear floats.
//!
//! - Integer images (8- and 16-bit PNG, JPEG, TGA) are decoded with an [`Encoding`]: Mitsuba
//!   linearises them with the sRGB curve unless `raw` is set (normal maps and other non-colour
//!   data); pbrt-v4 names the encoding per texture (`sRGB`, `linear`, `gamma γ`).
//! - Float images (EXR, HDR, PFM) are linear and are never converted.
//! - Grey images keep one channel; RGB(A) images keep three, and an alpha channel that is not
//!   everywhere 1 is kept apart (pbrt's float textures read it).
//! - Images of more than [`MAX_TEXELS`] texels are refused before they are decoded.

use crate::error::{ErrorKind, LoadError, Location, Result};
use lightpath::texture::{srgb_to_linear, MAX_TEXELS};
use std::path::Path;

/// A decoded image: width, height, channels (1 or 3) and row-major linear values, first row
/// (the top of the image) first; the alpha channel when the image has one that is not all 1.
pub(crate) struct Decoded {
    pub width: u32,
    pub height: u32,
    pub channels: usize,
    pub data: Vec<f32>,
    pub alpha: Option<Vec<f32>>,
}

/// How the values of an integer image encode linear intensities.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Encoding {
    /// The sRGB transfer curve (IEC 61966-2-1).
    Srgb,
    /// Values are linear.
    Linear,
    /// A power law: linear = encoded^γ (pbrt-v4's `gamma γ`).
    Gamma(f32),
}

impl Encoding {
    fn to_linear(self, v: f32) -> f32 {
        match self {
            Encoding::Srgb => srgb_to_linear(v),
            Encoding::Linear => v,
            Encoding::Gamma(g) => v.powf(g),
        }
    }
}

/// `Some(alpha)` unless every value is 1.
fn keep_alpha(alpha: Vec<f32>) -> Option<Vec<f32>> {
    alpha.iter().any(|&a| a != 1.0).then_some(alpha)
}

/// A decoded image as RGB triples (grey replicated).
pub(crate) struct RgbImage {
    pub width: usize,
    pub height: usize,
    pub pixels: Vec<[f32; 3]>,
}

impl Decoded {
    /// The image as RGB triples, a grey channel replicated to all three.
    pub fn into_rgb(self) -> RgbImage {
        let pixels = match self.channels {
            1 => self.data.iter().map(|&v| [v; 3]).collect(),
            _ => self.data.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
        };
        RgbImage { width: self.width as usize, height: self.height as usize, pixels }
    }
}

/// An equirectangular environment map (`envmap`, `--env`): decoded by Mitsuba's bitmap rules
/// (float images linear, 8/16-bit ones sRGB-encoded), at least 2×3 pixels, every value finite
/// and non-negative. `loc` is where the file was named, for messages.
pub fn load_environment(path: &Path, loc: &Location) -> Result<lightpath::light::EnvImage> {
    let img = load(path, false, loc)?.into_rgb();
    if img.width < 2 || img.height < 3 {
        return Err(LoadError::invalid(
            loc,
            format!(
                "environment map \"{}\": the resolution must be at least 2×3 pixels, found {}×{}",
                path.display(),
                img.width,
                img.height
            ),
        ));
    }
    if let Some(px) = img.pixels.iter().find(|c| c.iter().any(|v| !v.is_finite() || *v < 0.0)) {
        return Err(LoadError::invalid(
            loc,
            format!("environment map \"{}\" has a negative or non-finite pixel {px:?}", path.display()),
        ));
    }
    Ok(lightpath::light::EnvImage::new(img.width, img.height, img.pixels).expect("size checked above"))
}

/// An image file as linear RGB by the rules above (grey replicated), for comparing images
/// (`lightpath compare`). `loc` is where the file was named, for messages.
pub fn load_rgb(path: &Path, loc: &Location) -> Result<lightpath::film::Image> {
    let img = load(path, false, loc)?.into_rgb();
    Ok(lightpath::film::Image { width: img.width as u32, height: img.height as u32, data: img.pixels })
}

/// The file could not be read.
fn err(loc: &Location, path: &Path, what: impl std::fmt::Display) -> LoadError {
    LoadError::new(ErrorKind::Io, Some(loc.clone()), format!("cannot load image \"{}\": {what}", path.display()))
}

/// The file was read but is not a valid image.
fn corrupt(loc: &Location, path: &Path, what: impl std::fmt::Display) -> LoadError {
    LoadError::new(ErrorKind::Parse, Some(loc.clone()), format!("cannot decode image \"{}\": {what}", path.display()))
}

/// An OpenEXR error: reading failures are I/O faults, anything else a malformed file.
fn exr_err(loc: &Location, path: &Path, e: exr::error::Error) -> LoadError {
    match e {
        exr::error::Error::Io(io) => err(loc, path, io),
        other => corrupt(loc, path, other),
    }
}

fn check_size(loc: &Location, path: &Path, w: u64, h: u64) -> Result<()> {
    if w * h > MAX_TEXELS {
        return Err(LoadError::new(
            ErrorKind::Unsupported,
            Some(loc.clone()),
            format!("image \"{}\" {}", path.display(), too_many_texels(w, h)),
        ));
    }
    Ok(())
}

fn too_many_texels(w: u64, h: u64) -> String {
    format!("has {w}×{h} texels, more than the supported {MAX_TEXELS}")
}

/// Decodes an encoded image held in memory (a glTF buffer view or data URI), its format
/// guessed from its bytes (PNG, JPEG, WebP, TGA), refusing one of more than [`MAX_TEXELS`]
/// texels before decoding it.
pub(crate) fn decode_memory(bytes: &[u8]) -> std::result::Result<image::DynamicImage, String> {
    let open = || image::ImageReader::new(std::io::Cursor::new(bytes)).with_guessed_format().map_err(|e| e.to_string());
    let (w, h) = open()?.into_dimensions().map_err(|e| e.to_string())?;
    if w as u64 * h as u64 > MAX_TEXELS {
        return Err(too_many_texels(w as u64, h as u64));
    }
    let mut reader = open()?;
    reader.no_limits();
    reader.decode().map_err(|e| e.to_string())
}

/// Loads `path` by Mitsuba's rules (integer images sRGB unless `raw`); `loc` is the `filename`
/// parameter, for messages.
pub(crate) fn load(path: &Path, raw: bool, loc: &Location) -> Result<Decoded> {
    load_encoded(path, if raw { Encoding::Linear } else { Encoding::Srgb }, loc)
}

/// Loads `path`, decoding integer images with `encoding`.
pub(crate) fn load_encoded(path: &Path, encoding: Encoding, loc: &Location) -> Result<Decoded> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("exr") => load_exr(path, loc),
        Some("pfm") => load_pfm(path, loc),
        _ => load_other(path, encoding, loc),
    }
}

fn load_exr(path: &Path, loc: &Location) -> Result<Decoded> {
    use exr::prelude::*;
    let meta = exr::meta::MetaData::read_from_file(path, false).map_err(|e| exr_err(loc, path, e))?;
    let header = meta.headers.first().ok_or_else(|| corrupt(loc, path, "no layers"))?;
    let size = header.layer_size;
    check_size(loc, path, size.width() as u64, size.height() as u64)?;
    let image = read_first_rgba_layer_from_file(
        path,
        |res, _| (res.width(), vec![0.0f32; res.width() * res.height() * 3], vec![1.0f32; res.width() * res.height()]),
        |(w, px, alpha): &mut (usize, Vec<f32>, Vec<f32>), pos, (r, g, b, a): (f32, f32, f32, f32)| {
            let i = pos.y() * *w + pos.x();
            px[3 * i..3 * i + 3].copy_from_slice(&[r, g, b]);
            alpha[i] = a;
        },
    )
    .map_err(|e| exr_err(loc, path, e))?;
    let res = image.layer_data.size;
    let (_, data, alpha) = image.layer_data.channel_data.pixels;
    Ok(Decoded { width: res.width() as u32, height: res.height() as u32, channels: 3, data, alpha: keep_alpha(alpha) })
}

/// A portable float map: a text header `PF` (RGB) or `Pf` (grey), the width and height, and a
/// scale whose sign gives the byte order (negative: little-endian) and whose magnitude
/// multiplies the values (as pbrt-v4 reads it); then 32-bit floats, rows from the bottom up.
fn load_pfm(path: &Path, loc: &Location) -> Result<Decoded> {
    let bytes = std::fs::read(path).map_err(|e| err(loc, path, e))?;
    // The header is four whitespace-separated words; one whitespace byte ends it.
    let (mut words, mut pos) = (Vec::new(), 0);
    while words.len() < 4 {
        while bytes.get(pos).is_some_and(u8::is_ascii_whitespace) {
            pos += 1;
        }
        let start = pos;
        while bytes.get(pos).is_some_and(|b| !b.is_ascii_whitespace()) {
            pos += 1;
        }
        if start == pos {
            return Err(corrupt(loc, path, "truncated PFM header"));
        }
        words.push(String::from_utf8_lossy(&bytes[start..pos]).into_owned());
    }
    pos += 1;
    let channels = match words[0].as_str() {
        "PF" => 3,
        "Pf" => 1,
        other => return Err(corrupt(loc, path, format!("not a PFM file (header \"{other}\")"))),
    };
    let number = |s: &str| s.parse::<f64>().ok().filter(|v| v.is_finite());
    let (Some(w), Some(h), Some(scale)) = (number(&words[1]), number(&words[2]), number(&words[3])) else {
        return Err(corrupt(loc, path, "malformed PFM header"));
    };
    if w < 1.0 || h < 1.0 || w.fract() != 0.0 || h.fract() != 0.0 || scale == 0.0 {
        return Err(corrupt(loc, path, format!("invalid PFM size {w}×{h} or scale {scale}")));
    }
    check_size(loc, path, w as u64, h as u64)?;
    let (w, h) = (w as usize, h as usize);
    let n = w * h * channels;
    let body = bytes.get(pos..pos + 4 * n).ok_or_else(|| corrupt(loc, path, "truncated PFM data"))?;
    let read = |c: &[u8]| {
        let b = [c[0], c[1], c[2], c[3]];
        if scale < 0.0 {
            f32::from_le_bytes(b)
        } else {
            f32::from_be_bytes(b)
        }
    };
    let values: Vec<f32> = body.chunks_exact(4).map(|c| read(c) * scale.abs() as f32).collect();
    // Bottom row first in the file; top row first here.
    let row = w * channels;
    let data = (0..h).rev().flat_map(|y| values[y * row..(y + 1) * row].iter().copied()).collect();
    Ok(Decoded { width: w as u32, height: h as u32, channels, data, alpha: None })
}

fn load_other(path: &Path, encoding: Encoding, loc: &Location) -> Result<Decoded> {
    let open = || {
        image::ImageReader::open(path)
            .map_err(|e| err(loc, path, e))?
            .with_guessed_format()
            .map_err(|e| err(loc, path, e))
    };
    let (w, h) = open()?.into_dimensions().map_err(|e| corrupt(loc, path, e))?;
    check_size(loc, path, w as u64, h as u64)?;
    let mut reader = open()?;
    reader.no_limits();
    let img = reader.decode().map_err(|e| corrupt(loc, path, e))?;
    let color = img.color();
    let float = matches!(color, image::ColorType::Rgb32F | image::ColorType::Rgba32F);
    let grey = !color.has_color();
    let (channels, mut data) = if grey { (1, img.to_luma32f().into_raw()) } else { (3, img.to_rgb32f().into_raw()) };
    let mut alpha =
        color.has_alpha().then(|| img.to_rgba32f().into_raw().chunks_exact(4).map(|p| p[3]).collect::<Vec<_>>());
    if !float && encoding != Encoding::Linear {
        // pbrt-v4 decodes every channel of an integer image, alpha included.
        for v in data.iter_mut().chain(alpha.iter_mut().flatten()) {
            *v = encoding.to_linear(*v);
        }
    }
    Ok(Decoded { width: img.width(), height: img.height(), channels, data, alpha: alpha.and_then(keep_alpha) })
}
