//! Image outputs. Every file is written to a temporary file in the same folder and renamed
//! into place, so a failed or interrupted write never leaves a truncated image or destroys an
//! existing one.
//!
//! EXR files hold linear float32 `R`, `G`, `B`, optionally `sample_variance.R/G/B` (each
//! pixel-channel's unbiased per-sample variance s², so the pixel's standard error is
//! `√(s²/n)`) and `sample_count` (u32, the samples n that reached the pixel), and the
//! attributes `software` (`lightpath VERSION`), `lightpath:spp`, `lightpath:seed` and
//! `lightpath:biased` (the options used that bias the estimate, such as `clamp-direct 2`,
//! comma-separated; empty text means the image is an unbiased estimate).

use anyhow::{bail, Context, Result};
use lightpath::film::Image;
use std::path::{Path, PathBuf};

/// Output formats, chosen by file extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Exr,
    Png,
    Hdr,
}

impl Format {
    pub fn from_path(path: &Path) -> Result<Format> {
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("exr") => Ok(Format::Exr),
            Some("png") => Ok(Format::Png),
            Some("hdr") => Ok(Format::Hdr),
            _ => bail!("{}: unknown output format (use .exr, .png or .hdr)", path.display()),
        }
    }
}

/// sRGB opto-electronic transfer function (IEC 61966-2-1).
fn srgb_encode(v: f32) -> f32 {
    if v <= 0.0031308 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

fn temp_path(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    path.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

/// Writes `bytes` to `path` through a temporary file and a rename, so an existing file is
/// either replaced whole or left untouched.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = temp_path(path);
    std::fs::write(&tmp, bytes)
        .and_then(|_| std::fs::rename(&tmp, path))
        .with_context(|| format!("writing {}", path.display()))
        .inspect_err(|_| {
            let _ = std::fs::remove_file(&tmp);
        })
}

/// Writes `json` pretty-printed to `path` atomically.
pub fn write_json(path: &Path, json: &serde_json::Value) -> Result<()> {
    write_bytes(path, (serde_json::to_string_pretty(json)? + "\n").as_bytes())
}

/// Channel names of the optional EXR layers, shared with the reader of `lightpath compare`.
pub const SAMPLE_VARIANCE: [&str; 3] = ["sample_variance.R", "sample_variance.G", "sample_variance.B"];
/// Samples per pixel that reached the film.
pub const SAMPLE_COUNT: &str = "sample_count";
/// EXR attribute: samples per pixel asked for (i32).
pub const ATTR_SPP: &str = "lightpath:spp";
/// EXR attribute: the seed (text, since an EXR integer has 32 bits).
pub const ATTR_SEED: &str = "lightpath:seed";
/// EXR attribute: the options that made the estimate biased, comma-separated (empty text when
/// it is unbiased).
pub const ATTR_BIASED: &str = "lightpath:biased";

/// What an EXR output carries besides the mean image.
pub struct ExrExtras<'a> {
    /// Each pixel-channel's unbiased per-sample variance (channels `sample_variance.R/G/B`).
    pub sample_variance: Option<&'a Image>,
    /// Each pixel's finite samples (channel `sample_count`).
    pub sample_count: Option<&'a [u32]>,
    /// Samples per pixel asked for.
    pub spp: u32,
    /// The render's seed.
    pub seed: u64,
    /// Options used that bias the estimate, by name.
    pub biased: &'a [String],
}

/// Writes `image` (and, for EXR, the extra channels and attributes) to `path` atomically.
pub fn write(path: &Path, image: &Image, extras: &ExrExtras, exposure: f32) -> Result<()> {
    let format = Format::from_path(path)?;
    let tmp = temp_path(path);
    let result = match format {
        Format::Exr => write_exr(&tmp, image, extras),
        Format::Png => write_png(&tmp, image, exposure),
        Format::Hdr => write_hdr(&tmp, image),
    };
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(e.context(format!("writing {}", path.display())));
    }
    std::fs::rename(&tmp, path).with_context(|| format!("writing {}", path.display())).inspect_err(|_| {
        let _ = std::fs::remove_file(&tmp);
    })
}

fn write_png(tmp: &Path, image: &Image, exposure: f32) -> Result<()> {
    let scale = exposure.exp2();
    let bytes: Vec<u8> = image
        .data
        .iter()
        .flat_map(|px| px.map(|v| (srgb_encode((v * scale).clamp(0.0, 1.0)) * 255.0 + 0.5) as u8))
        .collect();
    image::save_buffer_with_format(
        tmp,
        &bytes,
        image.width,
        image.height,
        image::ExtendedColorType::Rgb8,
        image::ImageFormat::Png,
    )?;
    Ok(())
}

fn write_hdr(tmp: &Path, image: &Image) -> Result<()> {
    let buf = image::Rgb32FImage::from_fn(image.width, image.height, |x, y| image::Rgb(image.get(x, y)));
    image::DynamicImage::ImageRgb32F(buf).save_with_format(tmp, image::ImageFormat::Hdr)?;
    Ok(())
}

fn write_exr(tmp: &Path, image: &Image, extras: &ExrExtras) -> Result<()> {
    use exr::prelude::{
        AnyChannel, AnyChannels, AttributeValue, Encoding, FlatSamples, Layer, LayerAttributes, Text, WritableImage,
    };
    let channel = |name: &str, img: &Image, c: usize| {
        AnyChannel::new(name, FlatSamples::F32(img.data.iter().map(|p| p[c]).collect()))
    };
    let mut channels = vec![channel("R", image, 0), channel("G", image, 1), channel("B", image, 2)];
    if let Some(var) = extras.sample_variance {
        channels.extend((0..3).map(|c| channel(SAMPLE_VARIANCE[c], var, c)));
    }
    if let Some(counts) = extras.sample_count {
        channels.push(AnyChannel::new(SAMPLE_COUNT, FlatSamples::U32(counts.to_vec())));
    }
    let mut attributes = LayerAttributes {
        software_name: Some(Text::from(concat!("lightpath ", env!("CARGO_PKG_VERSION")))),
        ..LayerAttributes::default()
    };
    // spp beyond 2³¹ − 1, which no render reaches, saturates.
    let spp = AttributeValue::I32(i32::try_from(extras.spp).unwrap_or(i32::MAX));
    // A text list would be natural, but an EXR text vector may not be empty.
    let biased = Text::new_or_none(extras.biased.join(", ")).context("a biased option's name is not EXR text")?;
    attributes.other.insert(Text::from(ATTR_SPP), spp);
    attributes.other.insert(Text::from(ATTR_SEED), AttributeValue::Text(Text::from(extras.seed.to_string().as_str())));
    attributes.other.insert(Text::from(ATTR_BIASED), AttributeValue::Text(biased));
    let layer = Layer::new(
        (image.width as usize, image.height as usize),
        attributes,
        Encoding::SMALL_LOSSLESS,
        AnyChannels::sort(channels.into()),
    );
    exr::image::Image::from_layer(layer).write().to_file(tmp)?;
    Ok(())
}
