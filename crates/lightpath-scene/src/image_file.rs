//! Reading linear-RGB images for image-based emitters: OpenEXR (through the `exr` crate),
//! Radiance RGBE `.hdr` and PNG (through the `image` crate).
//!
//! As in Mitsuba's `Bitmap`, floating-point formats are taken as linear values, and 8/16-bit
//! PNGs as sRGB-encoded, converted to linear with the sRGB transfer curve (IEC 61966-2-1).
//! Single-channel images (EXR `Y`, grey PNG) are replicated to RGB; alpha is ignored.

use std::path::Path;

/// A decoded image: width, height and RGB pixels row by row from the top.
pub(crate) struct RgbImage {
    pub width: usize,
    pub height: usize,
    pub pixels: Vec<[f32; 3]>,
}

/// Decodes the image at `path`, choosing the format by extension; the error says why.
pub(crate) fn read_rgb_image(path: &Path) -> Result<RgbImage, String> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("exr") => read_exr(path),
        Some("hdr") | Some("rgbe") => {
            let img = image::open(path).map_err(|e| e.to_string())?.into_rgb32f();
            Ok(from_rgb32f(img, false))
        }
        Some("png") => {
            let img = image::open(path).map_err(|e| e.to_string())?.into_rgb32f();
            Ok(from_rgb32f(img, true))
        }
        Some(other) => Err(format!("unsupported image format \".{other}\" (supported: .exr, .hdr, .png)")),
        None => Err("image file has no extension (supported: .exr, .hdr, .png)".into()),
    }
}

fn srgb_to_linear(v: f32) -> f32 {
    if v <= 0.04045 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

fn from_rgb32f(img: image::Rgb32FImage, srgb: bool) -> RgbImage {
    let (width, height) = (img.width() as usize, img.height() as usize);
    let pixels = img
        .pixels()
        .map(|p| if srgb { p.0.map(srgb_to_linear) } else { p.0 })
        .collect();
    RgbImage { width, height, pixels }
}

fn read_exr(path: &Path) -> Result<RgbImage, String> {
    let img = exr::prelude::read_first_flat_layer_from_file(path).map_err(|e| e.to_string())?;
    let layer = img.layer_data;
    let (width, height) = (layer.size.x(), layer.size.y());
    let channels = &layer.channel_data.list;
    // Channel names may carry a layer prefix ("diffuse.R"): match on the last component.
    let find = |name: &str| {
        channels.iter().find(|c| {
            let n = c.name.to_string();
            n.rsplit('.').next().is_some_and(|last| last.eq_ignore_ascii_case(name))
        })
    };
    let planes: Vec<Vec<f32>> = match (find("R"), find("G"), find("B"), find("Y")) {
        (Some(r), Some(g), Some(b), _) => [r, g, b].iter().map(|c| c.sample_data.values_as_f32().collect()).collect(),
        (_, _, _, Some(y)) => {
            let v: Vec<f32> = y.sample_data.values_as_f32().collect();
            vec![v.clone(), v.clone(), v]
        }
        _ => {
            let names: Vec<String> = channels.iter().map(|c| c.name.to_string()).collect();
            return Err(format!("no R, G, B (or Y) channels (found: {})", names.join(", ")));
        }
    };
    if planes.iter().any(|p| p.len() != width * height) {
        return Err("channel sizes do not match the image size".into());
    }
    let pixels = (0..width * height).map(|i| [planes[0][i], planes[1][i], planes[2][i]]).collect();
    Ok(RgbImage { width, height, pixels })
}
