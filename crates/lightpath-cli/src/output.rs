//! Image outputs. Every file is written to a temporary file in the same folder and renamed
//! into place, so a failed or interrupted write never leaves a truncated image or destroys an
//! existing one.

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

/// Writes `image` (and, for EXR, the optional variance channels) to `path` atomically.
pub fn write(path: &Path, image: &Image, variance: Option<&Image>, exposure: f32) -> Result<()> {
    let format = Format::from_path(path)?;
    let tmp = temp_path(path);
    let result = match format {
        Format::Exr => write_exr(&tmp, image, variance),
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

fn write_exr(tmp: &Path, image: &Image, variance: Option<&Image>) -> Result<()> {
    use exr::prelude::*;
    let channel = |name: &str, img: &lightpath::film::Image, c: usize| {
        AnyChannel::new(name, FlatSamples::F32(img.data.iter().map(|p| p[c]).collect()))
    };
    let mut channels = vec![channel("R", image, 0), channel("G", image, 1), channel("B", image, 2)];
    if let Some(var) = variance {
        channels.extend([channel("variance.R", var, 0), channel("variance.G", var, 1), channel("variance.B", var, 2)]);
    }
    let layer = Layer::new(
        (image.width as usize, image.height as usize),
        LayerAttributes::default(),
        Encoding::SMALL_LOSSLESS,
        AnyChannels::sort(channels.into()),
    );
    exr::image::Image::from_layer(layer).write().to_file(tmp)?;
    Ok(())
}
