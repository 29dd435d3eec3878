//! Shared checks for the BSDF models' tests: sample/eval/pdf consistency, reciprocity and
//! Monte Carlo albedo.

use super::BsdfSample;
use crate::color::Rgb;
use crate::math::{Vec2, Vec3};
use crate::sampler::Pcg32;

/// Outgoing directions from normal to grazing incidence (cos θ = 1, 0.7, 0.3, 0.02), off the
/// symmetry planes.
pub fn grazing_wos() -> Vec<Vec3> {
    [1.0f32, 0.7, 0.3, 0.02]
        .into_iter()
        .map(|z| {
            let s = (1.0 - z * z).max(0.0).sqrt();
            Vec3::new(s * 0.8, s * 0.6, z).normalize()
        })
        .collect()
}

fn rel_close(a: f32, b: f32, tol: f32) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()).max(1e-6)
}

/// For random `wo` above the surface: every non-delta sample's `f` and `pdf` equal
/// `eval`/`pdf` at the sampled direction, directions are unit, pdfs positive and f finite;
/// delta samples have a probability in (0, 1].
pub fn check_consistency(
    sample: impl Fn(Vec3, f32, Vec2) -> Option<BsdfSample>,
    eval: impl Fn(Vec3, Vec3) -> Rgb,
    pdf: impl Fn(Vec3, Vec3) -> f32,
) {
    consistency(false, sample, eval, pdf)
}

/// [`check_consistency`] with half of the `wo` below the surface, for models that transmit.
pub fn check_consistency_both_sides(
    sample: impl Fn(Vec3, f32, Vec2) -> Option<BsdfSample>,
    eval: impl Fn(Vec3, Vec3) -> Rgb,
    pdf: impl Fn(Vec3, Vec3) -> f32,
) {
    consistency(true, sample, eval, pdf)
}

fn consistency(
    both_sides: bool,
    sample: impl Fn(Vec3, f32, Vec2) -> Option<BsdfSample>,
    eval: impl Fn(Vec3, Vec3) -> Rgb,
    pdf: impl Fn(Vec3, Vec3) -> f32,
) {
    let mut rng = Pcg32::new(0x5eed, 7);
    let mut non_delta = 0;
    for i in 0..20_000 {
        let z = if i % 4 == 0 { 0.01 + 0.05 * rng.next_f32() } else { rng.next_f32().max(1e-3) };
        let z = if both_sides && i % 2 == 1 { -z } else { z };
        let phi = 2.0 * std::f32::consts::PI * rng.next_f32();
        let s = (1.0 - z * z).sqrt();
        let wo = Vec3::new(s * phi.cos(), s * phi.sin(), z);
        let Some(bs) = sample(wo, rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32())) else { continue };
        assert!((bs.wi.length() - 1.0).abs() < 1e-4, "wi {:?} not unit", bs.wi);
        assert!(bs.pdf > 0.0 && bs.f.is_finite(), "{bs:?}");
        if bs.is_specular() {
            assert!(bs.pdf <= 1.0 + 1e-6);
            continue;
        }
        non_delta += 1;
        let (f, p) = (eval(wo, bs.wi), pdf(wo, bs.wi));
        assert!(rel_close(p, bs.pdf, 2e-3), "pdf {p} vs sampled {} at wo {wo} wi {}", bs.pdf, bs.wi);
        for c in 0..3 {
            assert!(rel_close(f[c], bs.f[c], 2e-3), "f {f:?} vs sampled {:?} at wo {wo} wi {}", bs.f, bs.wi);
        }
    }
    assert!(non_delta > 1000, "only {non_delta} non-delta samples");
}

/// f(a, b) = f(b, a) for random pairs above the surface.
pub fn check_reciprocity(eval: impl Fn(Vec3, Vec3) -> Rgb) {
    let mut rng = Pcg32::new(0x2ec1, 3);
    let dir = |rng: &mut Pcg32| {
        let z = rng.next_f32().max(1e-3);
        let phi = 2.0 * std::f32::consts::PI * rng.next_f32();
        let s = (1.0 - z * z).sqrt();
        Vec3::new(s * phi.cos(), s * phi.sin(), z)
    };
    for _ in 0..10_000 {
        let (a, b) = (dir(&mut rng), dir(&mut rng));
        let (x, y) = (eval(a, b), eval(b, a));
        for c in 0..3 {
            assert!(rel_close(x[c], y[c], 1e-3), "f({a}, {b}) = {x:?} but f({b}, {a}) = {y:?}");
        }
    }
}

/// Monte Carlo directional albedo ∫ f |cos θi| dωi for `wo`, from the BSDF's own samples.
pub fn albedo(wo: Vec3, sample: impl Fn(Vec3, f32, Vec2) -> Option<BsdfSample>) -> Rgb {
    let mut rng = Pcg32::new(0xa1bed0, 1);
    let n = 100_000;
    let mut sum = [0f64; 3];
    for _ in 0..n {
        if let Some(s) = sample(wo, rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32())) {
            let w = s.f * (s.wi.z.abs() / s.pdf);
            for c in 0..3 {
                sum[c] += w[c] as f64;
            }
        }
    }
    Rgb::new((sum[0] / n as f64) as f32, (sum[1] / n as f64) as f32, (sum[2] / n as f64) as f32)
}

/// The smallest channel.
pub fn min_channel(c: Rgb) -> f32 {
    c.r.min(c.g).min(c.b)
}

/// Chi-square test (spherical domain) of the non-delta directions `sample(wo, uc, u)` draws
/// against `pdf(wo, wi)`, one member of a Šidák family of `family` tests.
pub fn assert_sample_matches_pdf(
    name: &str,
    family: usize,
    wo: Vec3,
    sample: impl Fn(Vec3, f32, Vec2) -> Option<BsdfSample>,
    pdf: impl Fn(Vec3, Vec3) -> f32,
) {
    crate::testing::Chi2Test::spherical(name)
        .test_count(family)
        .run_with_rng(
            |rng| {
                let s = sample(wo, rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32()))?;
                (!s.is_specular()).then_some(s.wi)
            },
            |wi: Vec3| pdf(wo, wi),
        )
        .assert_passed();
}
