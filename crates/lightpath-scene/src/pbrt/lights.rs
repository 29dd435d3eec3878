//! pbrt-v4's lights (`lights.cpp`, `Light::Create` and `DiffuseAreaLight::Create`): the
//! parameters, pbrt's `power`/`illuminance` normalisations, and its light frames.
//!
//! Emission spectra (`L`, `I`) are read by [`Loader::emission`] (the `spectra` module): pbrt
//! divides every emission spectrum by its luminance ("1 nit"), by the colour space's
//! illuminant's for an `rgb` value, so an rgb emission is the radiance (or intensity) itself
//! and a `blackbody` or other spectrum is its colour at luminance 1. As in pbrt-v4, `power` and
//! `illuminance` normalise that luminance, not the rgb: the colour is a tint, and rgb (1, 1, 1)
//! emits exactly the given power.

use super::{Loader, Params, Token};
use crate::bitmap::RgbImage;
use crate::error::{LoadError, Location, Result};
use glam::{DMat3, DMat4, DVec3, Mat4, Vec2, Vec3};
use lightpath::color::Rgb;
use lightpath::light::{EnvImage, Portal, ProjectedImage, SpotFalloff};
use lightpath::sampling::equal_area_square_to_sphere;
use lightpath::scene::LightDesc;
use lightpath::texture::{BitmapTexture, FilterType, Texture, UvTransform, WrapMode};
use std::f64::consts::PI;
use std::path::Path;
use std::sync::Arc;

/// What `AreaLightSource "diffuse"` gives the shapes that follow it.
#[derive(Clone)]
pub(super) struct AreaEmission {
    radiance: Radiance,
    /// `scale`.
    scale: f64,
    /// `twosided`: both faces emit.
    pub two_sided: bool,
    /// `power` in watts, normalised per shape by its area (per triangle of a mesh, as pbrt-v4
    /// makes one light per triangle).
    pub power: Option<f64>,
    pub loc: Location,
}

#[derive(Clone)]
enum Radiance {
    /// `L`.
    Rgb(Rgb),
    /// `filename`: an image looked up at the surface's uv.
    Image(Arc<RgbImage>),
}

impl AreaEmission {
    /// The radiance of a shape of world-space `area` with this emission: `L · scale · alpha`,
    /// and for `power` Φ, times Φ / (sides · π · area · k), k the image's mean luminance (1
    /// for `L`), pbrt's `DiffuseAreaLight::Create`. pbrt-v4 creates one light per triangle and
    /// normalises each by its own area, so that every triangle of a mesh emits Φ: the shape
    /// loader splits such meshes, and `area` is one triangle's (or an analytic shape's).
    pub fn radiance(&self, area: f64, alpha: f32) -> Result<Texture> {
        let sides = if self.two_sided { 2.0 } else { 1.0 };
        let k_e = match &self.radiance {
            Radiance::Rgb(_) => 1.0,
            Radiance::Image(img) => {
                img.pixels.iter().map(|&[r, g, b]| Rgb::new(r, g, b).luminance() as f64).sum::<f64>()
                    / img.pixels.len() as f64
            }
        };
        let factor = match self.power {
            None => self.scale,
            Some(phi) => {
                let emitted = sides * PI * area * k_e;
                if !(emitted > 0.0 && emitted.is_finite()) {
                    return Err(LoadError::invalid(
                        &self.loc,
                        "\"power\" needs a shape of positive area and an emission that is not black",
                    ));
                }
                self.scale * phi / emitted
            }
        } as f32
            * alpha;
        Ok(match &self.radiance {
            Radiance::Rgb(c) => Texture::Constant(*c * factor),
            Radiance::Image(img) => {
                let data = img.pixels.iter().flat_map(|p| p.map(|v| v * factor)).collect();
                // pbrt reads the image bilinearly at (u, 1 − v), clamped at the edges; with the
                // loader's flipped v that is lightpath's lookup at its own uv.
                let (w, h) = (img.width as u32, img.height as u32);
                let b = BitmapTexture::new(w, h, 3, data, FilterType::Bilinear, WrapMode::Clamp, UvTransform::IDENTITY)
                    .map_err(|e| LoadError::invalid(&self.loc, e.0))?;
                Texture::Bitmap(Arc::new(b))
            }
        })
    }
}

impl Params {
    /// True when the parameter is given (without marking it used).
    fn has(&self, name: &str) -> bool {
        self.list.iter().any(|p| p.name == name)
    }

    /// A point (or vector) parameter, or `default`.
    pub(super) fn point(&self, name: &str, default: DVec3) -> Result<DVec3> {
        match self.numbers(name)? {
            None => Ok(default),
            Some((v, _)) if v.len() == 3 => Ok(DVec3::new(v[0], v[1], v[2])),
            Some((_, loc)) => Err(LoadError::invalid(loc, format!("\"{name}\" must be one point (3 numbers)"))),
        }
    }

    /// pbrt's optional normalisations (`power`, `illuminance`): the value when positive;
    /// absent, pbrt's "unset" −1 and any value ≤ 0 mean none (pbrt ignores those). It must be
    /// finite.
    fn positive_or_none(&self, name: &str) -> Result<Option<f64>> {
        let v = self.float(name, -1.0)?;
        if !v.is_finite() {
            let loc = self.find(name).map(|p| p.loc.clone()).expect("a value was read");
            return Err(LoadError::invalid(&loc, format!("\"{name}\" must be finite")));
        }
        Ok((v > 0.0).then_some(v))
    }
}

/// An image file of an emitter, linear RGB (pbrt's `Image::Read`: 8-bit images are sRGB,
/// float images linear), with pbrt's refusal of infinite and NaN pixels and its clamping of
/// negative ones to 0 (`ClampZero`).
fn emission_image(path: &Path, loc: &Location) -> Result<RgbImage> {
    let mut img = crate::bitmap::load(path, false, loc)?.into_rgb();
    if img.pixels.iter().any(|p| p.iter().any(|v| !v.is_finite())) {
        return Err(LoadError::invalid(
            loc,
            format!("\"{}\" has infinite or NaN pixels and so is not suitable as a light", path.display()),
        ));
    }
    for p in &mut img.pixels {
        *p = p.map(|v| v.max(0.0));
    }
    Ok(img)
}

/// A rotation (or reflection) from a light's transform, which may also scale uniformly
/// (directions are normalised, as pbrt does); a non-uniform scale or a shear would distort the
/// map's directions and its pdf, and is refused.
fn light_rotation(ctm: DMat4, loc: &Location) -> Result<Mat4> {
    let m = DMat3::from_mat4(ctm);
    let det = m.determinant();
    let m = m * (1.0 / det.abs().cbrt());
    let gram = m.transpose() * m;
    if !(det != 0.0 && gram.is_finite() && gram.abs_diff_eq(DMat3::IDENTITY, 1e-6)) {
        return Err(LoadError::invalid(
            loc,
            "the light's transform must be a rotation (with at most a uniform scale) to map its directions",
        ));
    }
    Ok(Mat4::from_mat3(m.as_mat3()))
}

impl Loader {
    /// `AreaLightSource`: only pbrt-v4's `diffuse`.
    pub(super) fn area_light_source(&mut self, ty: &Token, params: &Params, dir: &Path) -> Result<AreaEmission> {
        if ty.text != "diffuse" {
            return Err(LoadError::unsupported(
                &ty.loc,
                format!("AreaLightSource \"{}\" (supported: diffuse)", ty.text),
            ));
        }
        let radiance = match params.string("filename")? {
            Some(_) if params.has("L") => {
                return Err(LoadError::invalid(&ty.loc, "both \"L\" and \"filename\" given to the diffuse area light"))
            }
            Some(name) => {
                let loc = params.find("filename").expect("read above").loc.clone();
                Radiance::Image(Arc::new(emission_image(&dir.join(&name), &loc)?))
            }
            None => Radiance::Rgb(self.emission(params, "L", dir)?),
        };
        Ok(AreaEmission {
            radiance,
            scale: params.float("scale", 1.0)?,
            two_sided: params.bool("twosided", false)?,
            power: params.positive_or_none("power")?,
            loc: ty.loc.clone(),
        })
    }

    /// `LightSource`: `point`, `spot`, `distant`, `infinite`, `projection` and `goniometric`, with the current
    /// transform as the light's frame.
    pub(super) fn light(&mut self, ty: &Token, params: &Params, dir: &Path) -> Result<LightDesc> {
        let ctm = self.start_ctm(&format!("LightSource \"{}\"", ty.text), &ty.loc);
        let scale = params.float("scale", 1.0)?;
        let origin = DVec3::ZERO;
        Ok(match ty.text.as_str() {
            "point" => {
                // pbrt's `power`: Φ / 4π, the intensity of an isotropic source of power Φ.
                let k = params.positive_or_none("power")?.map_or(1.0, |phi| phi / (4.0 * PI));
                LightDesc::Point {
                    position: ctm.transform_point3(params.point("from", origin)?).as_vec3(),
                    intensity: self.emission(params, "I", dir)? * (scale * k) as f32,
                }
            }
            "spot" => self.spot(ty, params, ctm, scale, dir)?,
            "distant" => {
                let from = params.point("from", origin)?;
                let to = params.point("to", DVec3::Z)?;
                // pbrt's `illuminance` E: the irradiance of a patch facing the light, L·E.
                let k = params.positive_or_none("illuminance")?.unwrap_or(1.0);
                // Light travels from `from` to `to`.
                let direction = ctm.transform_vector3(to - from).normalize().as_vec3();
                LightDesc::Directional { direction, irradiance: self.emission(params, "L", dir)? * (scale * k) as f32 }
            }
            "infinite" => self.infinite(ty, params, ctm, scale, dir)?,
            "projection" => self.projection(ty, params, ctm, scale, dir)?,
            "goniometric" => self.goniometric(ty, params, ctm, scale, dir)?,
            other => {
                return Err(LoadError::unsupported(
                    &ty.loc,
                    format!(
                        "LightSource \"{other}\" (supported: point, spot, distant, infinite, projection, goniometric)"
                    ),
                ))
            }
        })
    }

    /// pbrt-v4's `goniometric`: a point light at the frame's origin of intensity `I` ×
    /// `scale` × the diagram `filename` (a square equal-area octahedral map, its RGB averaged
    /// as pbrt does) in the direction of emission, the map's +z along the frame's +y (pbrt
    /// swaps y and z); `power` Φ divides by 4π × the map's mean.
    fn goniometric(&mut self, ty: &Token, params: &Params, ctm: DMat4, scale: f64, dir: &Path) -> Result<LightDesc> {
        let Some(name) = params.string("filename")? else {
            return Err(LoadError::invalid(&ty.loc, "goniometric: needs \"string filename\""));
        };
        let loc = params.find("filename").expect("read above").loc.clone();
        let img = emission_image(&dir.join(&name), &loc)?;
        if img.width != img.height {
            return Err(LoadError::invalid(
                &loc,
                format!("\"{name}\" is {}×{}: a goniometric diagram is a square equal-area map", img.width, img.height),
            ));
        }
        let values: Vec<f32> = img.pixels.iter().map(|p| (p[0] + p[1] + p[2]) / 3.0).collect();
        let mut k = scale;
        if let Some(phi) = params.positive_or_none("power")? {
            let mean = values.iter().map(|&v| v as f64).sum::<f64>() / values.len() as f64;
            if mean.is_nan() || mean <= 0.0 {
                return Err(LoadError::invalid(&ty.loc, "goniometric: \"power\" needs a diagram that is not black"));
            }
            k *= phi / (4.0 * PI * mean);
        }
        let rotation = light_rotation(ctm, &ty.loc)?;
        // The map's frame: pbrt's light frame with y and z swapped.
        let swap = glam::Mat3::from_cols(glam::Vec3::X, glam::Vec3::Z, glam::Vec3::Y);
        let to_local = swap * glam::Mat3::from_mat4(rotation).inverse();
        let diagram = lightpath::light::Goniometric { to_local, size: img.width, values };
        Ok(LightDesc::Goniometric {
            position: ctm.transform_point3(DVec3::ZERO).as_vec3(),
            intensity: self.emission(params, "I", dir)? * k as f32,
            diagram: Arc::new(diagram),
        })
    }

    /// pbrt-v4's `projection`: a pinhole at the light frame's origin looking along +z whose
    /// intensity is `scale` × the image (`filename`, RGB, nearest lookup), over `fov` degrees
    /// (default 90) of the image's shorter side; `power` Φ divides by ∫ luminance·dω, pbrt's
    /// A · mean(Y·cos³θ) over the pixels. pbrt's frame is left-handed, with the image's top
    /// toward +y and its right toward +x; the projector's local +x is the image's left, so
    /// the frame is mirrored in x.
    fn projection(&mut self, ty: &Token, params: &Params, ctm: DMat4, scale: f64, dir: &Path) -> Result<LightDesc> {
        let fov = params.float("fov", 90.0)?;
        if !(fov > 0.0 && fov < 180.0) {
            return Err(LoadError::invalid(&ty.loc, format!("projection: \"fov\" {fov} must lie in (0, 180)")));
        }
        let Some(name) = params.string("filename")? else {
            return Err(LoadError::invalid(&ty.loc, "projection: needs \"string filename\""));
        };
        let loc = params.find("filename").expect("read above").loc.clone();
        let img = emission_image(&dir.join(&name), &loc)?;
        let (w, h) = (img.width, img.height);
        let aspect = w as f64 / h as f64;
        let t = (fov.to_radians() / 2.0).tan();
        let tan_half = if aspect > 1.0 {
            Vec2::new((aspect * t) as f32, t as f32)
        } else {
            Vec2::new(t as f32, (t / aspect) as f32)
        };
        let mut k = scale;
        if let Some(phi) = params.positive_or_none("power")? {
            // Y = the sRGB luminance; pixel centres on the plane z = 1, x toward the right.
            let mut sum = 0.0;
            for (i, p) in img.pixels.iter().enumerate() {
                let (x, y) = (i % w, i / w);
                let sx = (2.0 * (x as f64 + 0.5) / w as f64 - 1.0) * tan_half.x as f64;
                let sy = (2.0 * (y as f64 + 0.5) / h as f64 - 1.0) * tan_half.y as f64;
                let cos3 = (1.0 + sx * sx + sy * sy).powf(-1.5);
                sum += Rgb::new(p[0], p[1], p[2]).luminance() as f64 * cos3;
            }
            let area = 4.0 * tan_half.x as f64 * tan_half.y as f64;
            let integral = area * sum / (w * h) as f64;
            if integral.is_nan() || integral <= 0.0 {
                return Err(LoadError::invalid(&ty.loc, "projection: \"power\" needs an image that is not black"));
            }
            k *= phi / integral;
        }
        let texels = img.pixels.iter().flatten().copied().collect();
        let image = BitmapTexture::new(
            w as u32,
            h as u32,
            3,
            texels,
            FilterType::Nearest,
            WrapMode::Clamp,
            UvTransform::IDENTITY,
        )
        .map_err(|e| LoadError::invalid(&loc, format!("\"{name}\": {e}")))?;
        let to_world = (ctm * DMat4::from_scale(DVec3::new(-1.0, 1.0, 1.0))).as_mat4();
        Ok(LightDesc::Projector {
            to_world,
            image: Texture::Bitmap(Arc::new(image)),
            holds: ProjectedImage::Intensity,
            scale: k as f32,
            tan_half_fov: tan_half,
        })
    }

    /// pbrt-v4's `spot`: from `from` toward `to`, full intensity within `coneangle −
    /// conedeltaangle` of the axis, pbrt's smoothstep falloff to 0 at `coneangle`; `power` Φ
    /// divides by `2π[(1 − cos b) + (cos b − cos c)/2]`, the falloff's solid angle.
    fn spot(&mut self, ty: &Token, params: &Params, ctm: DMat4, scale: f64, dir: &Path) -> Result<LightDesc> {
        let from = params.point("from", DVec3::ZERO)?;
        let to = params.point("to", DVec3::Z)?;
        let cone = params.float("coneangle", 30.0)?;
        let delta = params.float("conedeltaangle", 5.0)?;
        if !(cone > 0.0 && cone <= 180.0 && (0.0..=cone).contains(&delta)) {
            return Err(LoadError::invalid(
                &ty.loc,
                format!("spot: need 0 < coneangle ≤ 180 and 0 ≤ conedeltaangle ≤ coneangle, found {cone} and {delta}"),
            ));
        }
        let axis = to - from;
        if !(axis.length_squared() > 0.0 && axis.is_finite()) {
            return Err(LoadError::invalid(&ty.loc, "spot: \"from\" and \"to\" must differ"));
        }
        let z = axis.normalize();
        let helper = if z.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
        let x = helper.cross(z).normalize();
        let frame = DMat4::from_cols(x.extend(0.0), z.cross(x).extend(0.0), z.extend(0.0), from.extend(1.0));
        let (c, b) = (cone.to_radians(), (cone - delta).to_radians());
        let k = params
            .positive_or_none("power")?
            .map_or(1.0, |phi| phi / (2.0 * PI * ((1.0 - b.cos()) + 0.5 * (b.cos() - c.cos()))));
        Ok(LightDesc::Spot {
            to_world: (ctm * frame).as_mat4(),
            intensity: self.emission(params, "I", dir)? * (scale * k) as f32,
            cutoff_angle: cone as f32,
            beam_width: (cone - delta) as f32,
            falloff: SpotFalloff::SmoothStep,
            texture: None,
        })
    }

    /// pbrt-v4's `infinite`: a constant `L` (or the illuminant's white when neither `L` nor
    /// `filename` is given) or an equal-area octahedral image `filename` (square, as pbrt
    /// requires); `illuminance` E scales the light as pbrt-v4 does, so that scenes written for
    /// pbrt render as bright as pbrt renders them: by E/π for a constant, and for an image by E
    /// over pbrt's measure of the map, `Σ_{z>0} Y(L) cos θ · 2π/N²` over the pixel centres.
    /// (Each pixel's solid angle is 4π/N², so an upward patch under such a map receives 2E,
    /// not the E that pbrt's documentation describes; the image follows pbrt's code.)
    /// An image's `portal` (four world-space points, whatever the CTM, as pbrt reads them) makes
    /// the map seen only through that rectangle ([`lightpath::light::Portal`]); pbrt refuses
    /// one with a constant `L` and ignores one on the default light.
    fn infinite(&mut self, ty: &Token, params: &Params, ctm: DMat4, scale: f64, dir: &Path) -> Result<LightDesc> {
        let portal = match params.numbers("portal")? {
            None => None,
            Some((v, loc)) if v.len() == 12 => {
                let p = |i: usize| Vec3::new(v[3 * i] as f32, v[3 * i + 1] as f32, v[3 * i + 2] as f32);
                let corners = [p(0), p(1), p(2), p(3)];
                Portal::new(corners).map_err(|e| LoadError::invalid(loc, format!("\"portal\": {e}")))?;
                Some((corners, loc.clone()))
            }
            Some((_, loc)) => return Err(LoadError::invalid(loc, "\"portal\" must be four points (12 numbers)")),
        };
        let illuminance = params.positive_or_none("illuminance")?;
        let Some(name) = params.string("filename")? else {
            if let Some((_, loc)) = &portal {
                if params.has("L") {
                    return Err(LoadError::invalid(loc, "a \"portal\" needs an image \"filename\", not \"L\""));
                }
                self.warnings.push(format!("{loc}: \"portal\" on the default infinite light is ignored, as in pbrt"));
            }
            let k = illuminance.map_or(1.0, |e| e / PI);
            return Ok(LightDesc::Constant { radiance: self.emission(params, "L", dir)? * (scale * k) as f32 });
        };
        let loc = params.find("filename").expect("read above").loc.clone();
        if params.has("L") {
            return Err(LoadError::invalid(&ty.loc, "both \"L\" and \"filename\" given to the infinite light"));
        }
        let path = dir.join(&name);
        let img = emission_image(&path, &loc)?;
        if img.width != img.height {
            return Err(LoadError::invalid(
                &loc,
                format!(
                    "\"{}\" is {}×{}: pbrt-v4 environment maps are square equal-area octahedral images (an \
                     equirectangular map must be converted, e.g. with pbrt's `imgtool makeequiarea`)",
                    path.display(),
                    img.width,
                    img.height
                ),
            ));
        }
        let k = match illuminance {
            None => 1.0,
            Some(e) => {
                let n = img.width;
                let mut sum = 0.0f64;
                for (i, &[r, g, b]) in img.pixels.iter().enumerate() {
                    let uv = Vec2::new(((i % n) as f32 + 0.5) / n as f32, ((i / n) as f32 + 0.5) / n as f32);
                    let w = equal_area_square_to_sphere(uv);
                    if w.z > 0.0 {
                        sum += Rgb::new(r, g, b).luminance() as f64 * w.z as f64;
                    }
                }
                let upper = sum * 2.0 * PI / (n * n) as f64;
                if upper <= 0.0 {
                    return Err(LoadError::invalid(&loc, "\"illuminance\": the map's upper hemisphere (+z) is black"));
                }
                e / upper
            }
        };
        let image = EnvImage::new(img.width, img.height, img.pixels).expect("a decoded image has its pixels");
        Ok(LightDesc::EqualAreaEnvmap {
            image: Arc::new(image),
            scale: (scale * k) as f32,
            to_world: light_rotation(ctm, &ty.loc)?,
            portal: portal.map(|(corners, _)| corners),
        })
    }
}
