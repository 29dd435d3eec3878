//! Measured reflectance in the adaptive parameterization of Dupuy & Jakob 2018 ("An Adaptive
//! Parameterization for Efficient Material Acquisition and Rendering"): the RGL material
//! database's `.bsdf` files, which pbrt-v4 and Mitsuba 3 both render as `measured`.
//!
//! A file tabulates, for a grid of viewing directions ωo = (θo, φo):
//! - `ndf`: the microfacet distribution D over coordinates u_m of the half vector m, with
//!   θ = u²·π/2 and φ = (2u − 1)·π, which crowd the samples near the normal;
//! - `sigma`: the projected microfacet area σ(ωo) = ∫ D(m) ⟨ωo·m⟩ dm, over the same coordinates;
//! - `vndf`: the distribution of visible normals D(m)⟨ωo·m⟩/σ(ωo) in u_m, per ωo;
//! - `luminance`: the reflected luminance over the *sample space* s of that warp, per ωo;
//! - the reflectance itself over s, per ωo and channel (`rgb`) or wavelength (`spectra`).
//!
//! With the warp R: s ↦ u_m of the `vndf` table, f(ωo, ωi)·cos θi = S(R⁻¹(u_m))·D(u_m)/(4σ(ωo))
//! (the last factor only when the file's `jacobian` flag is set). Sampling draws s from the
//! luminance, maps it through R to a half vector and reflects ωo about it; its density in ωi
//! is p_lum(s)·p_vndf(u_m) / (4 (ωo·m) · 2π² u sin θm), the last factor being dω_m/du_m. The
//! tables are interpolated across the ωo grid with `Bilinear2D`, exactly as the two
//! renderers do, since the file's values are only meaningful under that mapping.
//!
//! ωo is the direction towards the viewer, as in Mitsuba's `measured` and pbrt-v4's sampling
//! routine (pbrt's `f` and `PDF` index the tables by the light's direction instead, which
//! disagrees with its own samples except for reciprocal data). Anisotropic files may store
//! a half or a quarter of the azimuths (the "reduction" of Mitsuba): directions are mirrored
//! into the stored range and samples mirrored back.

use super::principled::reflect;
use super::{BsdfFlags, BsdfSample};
use crate::color::Rgb;
use crate::math::{Vec2, Vec3};
use crate::sampling::Bilinear2D;
use std::f32::consts::PI;
use std::sync::Arc;

/// One array of a measured file: its shape, outermost axis first, and its values.
#[derive(Clone, Debug, PartialEq)]
pub struct MeasuredArray {
    /// The extent of each axis.
    pub shape: Vec<usize>,
    /// The values, the last axis fastest.
    pub data: Vec<f32>,
}

/// The arrays of a measured BSDF file, as a loader read them (reflectance already in linear
/// sRGB: a spectral file's spectra projected by the loader).
#[derive(Clone, Debug)]
pub struct MeasuredTables {
    /// The file's own description of the material.
    pub description: String,
    /// The elevations θo of the viewing-direction grid, radians.
    pub theta_i: Vec<f32>,
    /// The azimuths φo of the viewing-direction grid, radians (one or two for isotropic data).
    pub phi_i: Vec<f32>,
    /// D over u_m: [φ, θ].
    pub ndf: MeasuredArray,
    /// σ over u_o: [φ, θ].
    pub sigma: MeasuredArray,
    /// Visible normals per viewing direction: [φo, θo, φ, θ].
    pub vndf: MeasuredArray,
    /// Reflected luminance over sample space per viewing direction: [φo, θo, y, x].
    pub luminance: MeasuredArray,
    /// Reflectance per viewing direction and channel: [φo, θo, 3, y, x].
    pub rgb: MeasuredArray,
    /// Whether the reflectance is to be scaled by D/(4σ).
    pub jacobian: bool,
}

/// A measured BSDF's tables, ready for evaluation: shared by every hit of the material.
#[derive(Clone, PartialEq)]
pub struct MeasuredData {
    description: String,
    ndf: Bilinear2D,
    sigma: Bilinear2D,
    vndf: Bilinear2D,
    luminance: Bilinear2D,
    rgb: Bilinear2D,
    isotropic: bool,
    jacobian: bool,
    /// For anisotropic data: how many copies of the stored azimuth range make the circle
    /// (1, 2 or 4); 0 for isotropic data.
    reduction: u32,
}

impl std::fmt::Debug for MeasuredData {
    /// The description only: the tables run to megabytes.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MeasuredData")
            .field("description", &self.description)
            .field("isotropic", &self.isotropic)
            .finish()
    }
}

impl MeasuredData {
    /// Checks the arrays' shapes against each other (as pbrt-v4 and Mitsuba do) and builds the
    /// interpolants. The error says which array is wrong.
    pub fn new(t: MeasuredTables) -> Result<MeasuredData, String> {
        let (n_phi, n_theta) = (t.phi_i.len(), t.theta_i.len());
        let shape = |name: &str, a: &MeasuredArray, rank: usize, lead: &[usize]| -> Result<(), String> {
            if a.shape.len() != rank || a.shape[..lead.len()] != *lead || a.shape.iter().any(|&n| n == 0) {
                return Err(format!("\"{name}\" has shape {:?}; expected {rank} axes starting {lead:?}", a.shape));
            }
            if a.shape.iter().try_fold(1usize, |n, &e| n.checked_mul(e)) != Some(a.data.len()) {
                return Err(format!("\"{name}\": {} values for shape {:?}", a.data.len(), a.shape));
            }
            Ok(())
        };
        if n_phi == 0 || n_theta == 0 {
            return Err("\"theta_i\" and \"phi_i\" must not be empty".into());
        }
        shape("ndf", &t.ndf, 2, &[])?;
        shape("sigma", &t.sigma, 2, &[])?;
        shape("vndf", &t.vndf, 4, &[n_phi, n_theta])?;
        shape("luminance", &t.luminance, 4, &[n_phi, n_theta])?;
        let n = t.luminance.shape[2];
        if t.luminance.shape[3] != n {
            return Err(format!("\"luminance\" has shape {:?}: its sample grid must be square", t.luminance.shape));
        }
        shape("rgb", &t.rgb, 5, &[n_phi, n_theta, 3, n, n])?;
        let isotropic = n_phi <= 2;
        let reduction = if isotropic {
            0
        } else {
            let r = (2.0 * PI / (t.phi_i[n_phi - 1] - t.phi_i[0])).round();
            if ![1.0, 2.0, 4.0].contains(&r) {
                return Err(format!(
                    "\"phi_i\" spans {:?}: not the circle, a half or a quarter of it",
                    [t.phi_i[0], t.phi_i[n_phi - 1]]
                ));
            }
            r as u32
        };
        let named = |name: &'static str| move |e: String| format!("\"{name}\": {e}");
        let view = vec![t.phi_i.clone(), t.theta_i.clone()];
        let grid2 = |a: MeasuredArray, params: Vec<Vec<f32>>, sampling: bool| {
            let [h, w] = [a.shape[a.shape.len() - 2], a.shape[a.shape.len() - 1]];
            Bilinear2D::new(a.data, w, h, params, sampling)
        };
        Ok(MeasuredData {
            description: t.description,
            ndf: grid2(t.ndf, vec![], false).map_err(named("ndf"))?,
            sigma: grid2(t.sigma, vec![], false).map_err(named("sigma"))?,
            vndf: grid2(t.vndf, view.clone(), true).map_err(named("vndf"))?,
            luminance: grid2(t.luminance, view.clone(), true).map_err(named("luminance"))?,
            rgb: grid2(t.rgb, vec![t.phi_i, t.theta_i, vec![0.0, 1.0, 2.0]], false).map_err(named("rgb"))?,
            isotropic,
            jacobian: t.jacobian,
            reduction,
        })
    }

    /// The file's description.
    pub fn description(&self) -> &str {
        &self.description
    }
}

/// θ of a unit vector, accurate near the pole: 2·asin(|w − z|/2) (Mitsuba's `elevation`).
fn elevation(w: Vec3) -> f32 {
    let d = Vec3::new(w.x, w.y, w.z - 1.0).length();
    2.0 * (0.5 * d).min(1.0).asin()
}
fn theta_to_u(theta: f32) -> f32 {
    (theta * (2.0 / PI)).max(0.0).sqrt()
}
fn phi_to_u(phi: f32) -> f32 {
    (phi + PI) * (0.5 / PI)
}
/// The inverses of the two maps above.
fn u_to_theta(u: f32) -> f32 {
    u * u * (PI / 2.0)
}
fn u_to_phi(u: f32) -> f32 {
    (2.0 * u - 1.0) * PI
}
/// `a` with the sign opposite to that of `b` applied (`b` = ±0 counts by its sign bit).
fn mul_sign_neg(a: f32, b: f32) -> f32 {
    if b.is_sign_negative() {
        a
    } else {
        -a
    }
}

/// A measured BSDF at a surface point: reflection only, one-sided.
#[derive(Clone, Debug)]
pub struct Measured {
    data: Arc<MeasuredData>,
}

/// The viewing direction's coordinates and the mirroring that brought it into the stored
/// azimuth range.
struct View {
    wo: Vec3,
    theta: f32,
    phi: f32,
    /// Signs for x and y: `mul_sign_neg(·, s)` maps into the stored range and back.
    sx: f32,
    sy: f32,
}

impl Measured {
    /// The material of `data`.
    pub fn new(data: Arc<MeasuredData>) -> Measured {
        Measured { data }
    }

    /// The lobe kind: glossy reflection.
    pub fn flags(&self) -> BsdfFlags {
        BsdfFlags::REFLECTION | BsdfFlags::GLOSSY
    }

    fn view(&self, wo: Vec3) -> View {
        let (mut sx, mut sy) = (-1.0, -1.0);
        let mut wo = wo;
        if self.data.reduction >= 2 {
            sy = wo.y;
            sx = if self.data.reduction == 4 { wo.x } else { sy };
            wo = Vec3::new(mul_sign_neg(wo.x, sx), mul_sign_neg(wo.y, sy), wo.z);
        }
        View { wo, theta: elevation(wo), phi: wo.y.atan2(wo.x), sx, sy }
    }

    /// The half-vector coordinates u_m of the pair, and m, for the (mirrored) view.
    fn half_vector(&self, v: &View, wi: Vec3) -> (Vec2, Vec3) {
        let wi = Vec3::new(mul_sign_neg(wi.x, v.sx), mul_sign_neg(wi.y, v.sy), wi.z);
        let m = (v.wo + wi).normalize();
        let phi_m = m.y.atan2(m.x);
        let uy = phi_to_u(if self.data.isotropic { phi_m - v.phi } else { phi_m });
        (Vec2::new(theta_to_u(elevation(m)), uy - uy.floor()), m)
    }

    /// f·cos θi at sample-space point `s` with half vector `u_m`.
    fn reflectance(&self, v: &View, s: Vec2, u_m: Vec2) -> Rgb {
        let d = &self.data;
        let c = |k: f32| d.rgb.eval(s, &[v.phi, v.theta, k]);
        let rgb = Rgb::new(c(0.0), c(1.0), c(2.0));
        if !d.jacobian {
            return rgb;
        }
        let u_o = Vec2::new(theta_to_u(v.theta), phi_to_u(v.phi));
        rgb * (d.ndf.eval(u_m, &[]) / (4.0 * d.sigma.eval(u_o, &[])))
    }

    /// dω_i/du_m: 4 (ωo·m) for the reflection times 2π² u sin θm for the coordinates, floored
    /// as the two renderers floor it.
    fn jacobian(u_m: Vec2, m: Vec3, wo: Vec3) -> f32 {
        let sin_m = (m.x * m.x + m.y * m.y).sqrt();
        (2.0 * PI * PI * u_m.x * sin_m).max(1e-6) * 4.0 * wo.dot(m)
    }

    /// f(wo, wi), without the cosine.
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Rgb::BLACK;
        }
        let v = self.view(wo);
        let (u_m, _) = self.half_vector(&v, wi);
        let (s, _) = self.data.vndf.invert(u_m, &[v.phi, v.theta]);
        let f = self.reflectance(&v, s, u_m) / wi.z;
        // A file whose σ or visible normals vanish where they should not (a zero row of the
        // warp makes s 0/0) gives no light rather than a NaN.
        if f.is_finite() {
            f
        } else {
            Rgb::BLACK
        }
    }

    /// The density with which `sample` draws `wi`.
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        let v = self.view(wo);
        let (u_m, m) = self.half_vector(&v, wi);
        let params = [v.phi, v.theta];
        let (s, vndf_pdf) = self.data.vndf.invert(u_m, &params);
        let pdf = vndf_pdf * self.data.luminance.eval(s, &params) / Self::jacobian(u_m, m, v.wo);
        if pdf.is_finite() {
            pdf.max(0.0)
        } else {
            0.0
        }
    }

    /// Draws s from the luminance, a half vector from it through the visible-normal warp, and
    /// reflects `wo` about it.
    pub fn sample(&self, wo: Vec3, u: Vec2) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let v = self.view(wo);
        let params = [v.phi, v.theta];
        // The two renderers feed the square's coordinates in this order.
        let (s, lum_pdf) = self.data.luminance.sample(Vec2::new(u.y, u.x), &params);
        let (u_m, vndf_pdf) = self.data.vndf.sample(s, &params);
        let theta_m = u_to_theta(u_m.x);
        let phi_m = u_to_phi(u_m.y) + if self.data.isotropic { v.phi } else { 0.0 };
        let (sin_t, cos_t) = theta_m.sin_cos();
        let (sin_p, cos_p) = phi_m.sin_cos();
        let m = Vec3::new(cos_p * sin_t, sin_p * sin_t, cos_t);
        let pdf = vndf_pdf * lum_pdf / Self::jacobian(u_m, m, v.wo);
        let wi = reflect(v.wo, m);
        let f = self.reflectance(&v, s, u_m);
        let wi = Vec3::new(mul_sign_neg(wi.x, v.sx), mul_sign_neg(wi.y, v.sy), wi.z).normalize();
        let f = f / wi.z;
        if wi.z <= 0.0 || !(pdf > 0.0 && pdf.is_finite() && f.is_finite()) {
            return None;
        }
        Some(BsdfSample { wi, f, pdf, flags: self.flags(), eta: 1.0 })
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::super::microfacet::{Microfacet, MicrofacetKind};
    use super::super::testutil;
    use super::*;

    /// The tables of a synthetic measured material made from an analytic model, as the paper
    /// builds them from measurements: GGX with roughness `alpha` (isotropic, Smith masking)
    /// and a constant Fresnel factor per channel, on `n × n` grids over `n_theta` viewing
    /// elevations. The reflectance table is filled through the warp the BSDF itself
    /// inverts, so evaluation reproduces the model only if sampling, inversion and the
    /// coordinate maps agree with each other and with the file's conventions.
    pub(crate) fn ggx_tables(alpha: f32, fresnel: Rgb, n: usize, n_theta: usize) -> MeasuredTables {
        let mf = Microfacet::new(MicrofacetKind::Ggx, alpha, alpha);
        let u_to_dir = |u: Vec2| {
            let (t, p) = (u_to_theta(u.x), u_to_phi(u.y));
            Vec3::new(p.cos() * t.sin(), p.sin() * t.sin(), t.cos())
        };
        let grid = |i: usize| i as f32 / (n - 1) as f32;
        let cells = |f: &dyn Fn(Vec2) -> f32| -> Vec<f32> {
            (0..n * n).map(|k| f(Vec2::new(grid(k % n), grid(k / n)))).collect()
        };
        // σ(ω) = cos θ / G1(ω) for Smith masking.
        let sigma_of = |w: Vec3| if w.z > 0.0 { w.z / mf.g1(w, w) } else { 0.0 };
        // Viewing elevations up to 81°, as measurements stop short of grazing.
        let theta_i: Vec<f32> = (0..n_theta).map(|i| u_to_theta(0.95 * i as f32 / (n_theta - 1) as f32)).collect();
        let ndf = cells(&|u| mf.d(u_to_dir(u)));
        let sigma = cells(&|u| sigma_of(u_to_dir(u)));
        let mut vndf = Vec::new();
        let mut luminance = Vec::new();
        let mut rgb = Vec::new();
        for &theta in &theta_i {
            let wo = Vec3::new(theta.sin(), 0.0, theta.cos());
            // The visible normals' density in u_m (φ relative to φo = 0).
            let vis = cells(&|u| {
                let m = u_to_dir(u);
                let jac = 2.0 * PI * PI * u.x * (m.x * m.x + m.y * m.y).sqrt();
                mf.d(m) * wo.dot(m).max(0.0) / sigma_of(wo) * jac
            });
            let warp = Bilinear2D::new(vis.clone(), n, n, vec![], true).unwrap();
            // f·cos θi·4σ/D over sample space = F · G2/G1(ωo), zero where ωi is below.
            let refl = |s: Vec2| {
                let m = u_to_dir(warp.sample(s, &[]).0);
                let wi = reflect(wo, m);
                if wi.z <= 0.0 {
                    return 0.0;
                }
                mf.g1(wi, m) * mf.g1(wo, m) / mf.g1(wo, m).max(1e-6)
            };
            let g = cells(&|s| refl(s.clamp(Vec2::splat(1e-4), Vec2::splat(1.0 - 1e-4))));
            vndf.extend(vis);
            luminance.extend(g.iter().map(|v| v + 0.01));
            for c in 0..3 {
                rgb.extend(g.iter().map(|v| v * fresnel[c]));
            }
        }
        let arr = |shape: Vec<usize>, data: Vec<f32>| MeasuredArray { shape, data };
        MeasuredTables {
            description: "synthetic GGX".into(),
            theta_i,
            phi_i: vec![0.0],
            ndf: arr(vec![n, n], ndf),
            sigma: arr(vec![n, n], sigma),
            vndf: arr(vec![1, n_theta, n, n], vndf),
            luminance: arr(vec![1, n_theta, n, n], luminance),
            rgb: arr(vec![1, n_theta, 3, n, n], rgb),
            jacobian: true,
        }
    }

    fn ggx_measured() -> Measured {
        Measured::new(Arc::new(MeasuredData::new(ggx_tables(0.4, Rgb::new(0.9, 0.6, 0.3), 48, 12)).unwrap()))
    }

    /// The worst relative error of a synthetic material tabulated on `n²` grids over
    /// `n_theta` elevations against the analytic model, for directions up to 70° from the
    /// normal where the lobe is not negligible.
    fn worst_error(n: usize, n_theta: usize) -> f32 {
        let fresnel = Rgb::new(0.9, 0.6, 0.3);
        let bsdf = Measured::new(Arc::new(MeasuredData::new(ggx_tables(0.4, fresnel, n, n_theta)).unwrap()));
        let mf = Microfacet::new(MicrofacetKind::Ggx, 0.4, 0.4);
        let mut rng = crate::sampler::Pcg32::new(21, 4);
        let dir = |rng: &mut crate::sampler::Pcg32| {
            let z: f32 = 0.35 + 0.65 * rng.next_f32();
            let p = 2.0 * PI * rng.next_f32();
            let s = (1.0 - z * z).sqrt();
            Vec3::new(s * p.cos(), s * p.sin(), z)
        };
        let mut worst = 0.0f32;
        for _ in 0..4000 {
            let (wo, wi) = (dir(&mut rng), dir(&mut rng));
            let m = (wo + wi).normalize();
            let analytic = mf.d(m) * mf.g(wo, wi, m) / (4.0 * wo.z * wi.z);
            if analytic < 0.05 {
                continue;
            }
            let f = bsdf.eval(wo, wi);
            for c in 0..3 {
                worst = worst.max((f[c] / (analytic * fresnel[c]) - 1.0).abs());
            }
        }
        worst
    }

    /// The synthetic material evaluates to the analytic model it was tabulated from, and
    /// converges to it as the grids are refined: a swapped axis, a wrong coordinate map or
    /// a warp that `invert` does not undo would leave an error that finer tables keep.
    #[test]
    fn converges_to_the_tabulated_model() {
        let (coarse, fine) = (worst_error(16, 5), worst_error(48, 12));
        eprintln!("worst relative error: {coarse} (16², 5 elevations), {fine} (48², 12)");
        assert!(fine < 0.03 && fine < 0.5 * coarse, "{coarse} → {fine}");
    }

    #[test]
    fn sample_matches_eval_and_pdf() {
        let bsdf = ggx_measured();
        testutil::check_consistency(
            |wo, _, u| bsdf.sample(wo, u),
            |wo, wi| bsdf.eval(wo, wi),
            |wo, wi| bsdf.pdf(wo, wi),
        );
    }

    #[test]
    fn sample_chi2() {
        let bsdf = ggx_measured();
        let wos = testutil::grazing_wos();
        for (i, wo) in wos.iter().enumerate() {
            testutil::assert_sample_matches_pdf(
                &format!("measured_{i}"),
                wos.len(),
                *wo,
                |wo, _, u| bsdf.sample(wo, u),
                |wo, wi| bsdf.pdf(wo, wi),
            );
        }
    }

    /// A file storing half the azimuths (reduction 2) holds the viewing directions with
    /// y ≤ 0; one with y > 0 is turned by π about the normal, with the light, and samples are
    /// turned back: a pair and its turned image evaluate alike, whatever the tables hold, and
    /// sampling stays consistent with `eval` and `pdf` on both halves.
    #[test]
    fn reduced_azimuths_turn_into_the_stored_range() {
        let iso = ggx_tables(0.4, Rgb::new(0.9, 0.6, 0.3), 24, 8);
        let phis = vec![-PI, -PI / 2.0, 0.0];
        let copies = |a: &MeasuredArray| {
            let mut shape = a.shape.clone();
            shape[0] = phis.len();
            MeasuredArray { shape, data: a.data.repeat(phis.len()) }
        };
        let half = MeasuredTables {
            phi_i: phis.clone(),
            vndf: copies(&iso.vndf),
            luminance: copies(&iso.luminance),
            rgb: copies(&iso.rgb),
            ..iso.clone()
        };
        let data = MeasuredData::new(half).unwrap();
        assert_eq!(data.reduction, 2);
        let bsdf = Measured::new(Arc::new(data));
        let turn = |w: Vec3| Vec3::new(-w.x, -w.y, w.z);
        let mut rng = crate::sampler::Pcg32::new(5, 5);
        for _ in 0..200 {
            let wo = Vec3::new(rng.next_f32() - 0.5, rng.next_f32() - 0.5, 0.3 + rng.next_f32()).normalize();
            let wi = Vec3::new(rng.next_f32() - 0.5, rng.next_f32() - 0.5, 0.3 + rng.next_f32()).normalize();
            let (a, b) = (bsdf.eval(wo, wi), bsdf.eval(turn(wo), turn(wi)));
            assert!((a - b).map(f32::abs).max_component() <= 1e-4 * a.max_component().max(1e-3), "{a:?} vs {b:?}");
            assert!((bsdf.pdf(wo, wi) - bsdf.pdf(turn(wo), turn(wi))).abs() <= 1e-4 * bsdf.pdf(wo, wi).max(1e-3));
        }
        // Samples whose half vector is nearly perpendicular to wo are left out: there the
        // visible normals' density falls to zero, and the rounding of m = normalize(wo + wi),
        // a sum that cancels, moves the recomputed pdf by more than the check's 0.2%.
        let away_from_the_rim = |wo: Vec3, u| bsdf.sample(wo, u).filter(|s| wo.dot((wo + s.wi).normalize()) > 0.02);
        testutil::check_consistency(
            |wo, _, u| away_from_the_rim(wo, u),
            |wo, wi| bsdf.eval(wo, wi),
            |wo, wi| bsdf.pdf(wo, wi),
        );
    }

    #[test]
    fn rejects_inconsistent_shapes() {
        let mut t = ggx_tables(0.4, Rgb::splat(1.0), 8, 4);
        t.rgb.shape[2] = 2;
        assert!(MeasuredData::new(t).unwrap_err().contains("\"rgb\""));
        let mut t = ggx_tables(0.4, Rgb::splat(1.0), 8, 4);
        t.vndf.data.pop();
        assert!(MeasuredData::new(t).unwrap_err().contains("\"vndf\""));
    }
}
