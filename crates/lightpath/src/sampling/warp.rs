//! Warps from the unit square `[0, 1)²` to disks, hemispheres, spheres and triangles, with their
//! densities and inverses.
//!
//! Conventions: directions are unit `Vec3`s and hemispheres are around local `+z`
//! (`cos θ = w.z`); spherical coordinates use `φ = atan2(y, x)` measured in `[0, 2π)`. Densities of
//! direction warps are per unit solid angle (sr⁻¹), densities of planar warps per unit area.

use std::f32::consts::{FRAC_1_PI, FRAC_PI_4, TAU};

use glam::{Vec2, Vec3};

use super::ONE_MINUS_EPSILON;

/// `1 / (4π)`.
const INV_FOUR_PI: f32 = 0.25 * FRAC_1_PI;
/// `1 / (2π)`.
const INV_TWO_PI: f32 = 0.5 * FRAC_1_PI;

/// Clamps a recovered sample value into `[0, 1)`.
fn clamp_unit(x: f32) -> f32 {
    if x > 0.0 {
        x.min(ONE_MINUS_EPSILON)
    } else {
        0.0
    }
}

/// `φ = atan2(y, x)` wrapped to `[0, 2π)`.
fn azimuth(x: f32, y: f32) -> f32 {
    let phi = y.atan2(x);
    if phi < 0.0 {
        phi + TAU
    } else {
        phi
    }
}

/// Maps `u ∈ [0, 1)²` to the unit disk with Shirley and Chiu's concentric mapping ("A
/// Low Distortion Map Between Disk and Square", 1997): concentric squares of `[-1, 1]²` go to
/// concentric circles, so the map preserves area fractions (uniform density [`uniform_disk_pdf`])
/// and keeps neighbouring samples close, unlike the polar `(√u₀, 2πu₁)` map.
pub fn sample_uniform_disk_concentric(u: Vec2) -> Vec2 {
    let o = 2.0 * u - Vec2::ONE;
    if o.x == 0.0 && o.y == 0.0 {
        return Vec2::ZERO;
    }
    // θ = φ on the left/right wedges and π/2 − φ on the others, φ = π/4·(ratio) ∈ [−π/4, π/4];
    // cos θ and sin θ swap on the latter.
    if o.x.abs() > o.y.abs() {
        let (s, c) = sin_cos_quarter(FRAC_PI_4 * (o.y / o.x));
        o.x * Vec2::new(c, s)
    } else {
        let (s, c) = sin_cos_quarter(FRAC_PI_4 * (o.x / o.y));
        o.y * Vec2::new(s, c)
    }
}

/// (sin x, cos x) for |x| ≤ π/4, by their Taylor series to x⁹ and x¹⁰: the first omitted
/// terms are below 2·10⁻⁹ there, far under f32's resolution, and the polynomials cost a
/// fraction of a general sin/cos (this map runs at every diffuse bounce).
fn sin_cos_quarter(x: f32) -> (f32, f32) {
    let x2 = x * x;
    let sin = x * (1.0 + x2 * (-1.0 / 6.0 + x2 * (1.0 / 120.0 + x2 * (-1.0 / 5040.0 + x2 * (1.0 / 362_880.0)))));
    let cos =
        1.0 + x2 * (-0.5 + x2 * (1.0 / 24.0 + x2 * (-1.0 / 720.0 + x2 * (1.0 / 40_320.0 + x2 * (-1.0 / 3_628_800.0)))));
    (sin, cos)
}

/// Density of [`sample_uniform_disk_concentric`] with respect to area: `1 / π` on the unit disk.
pub fn uniform_disk_pdf() -> f32 {
    FRAC_1_PI
}

/// Inverse of [`sample_uniform_disk_concentric`]: the `u ∈ [0, 1)²` that maps to the point `p`
/// of the unit disk. Points slightly outside the disk are accepted; the result is clamped to
/// `[0, 1)²`.
pub fn invert_uniform_disk_concentric(p: Vec2) -> Vec2 {
    if p.x == 0.0 && p.y == 0.0 {
        return Vec2::splat(0.5);
    }
    let r = p.length();
    // Which of the four wedges (|x| ≥ |y|: left/right, otherwise top/bottom) the point is in
    // decides the branch of the forward map; both branches agree on the diagonals.
    let o = if p.x.abs() >= p.y.abs() {
        let ox = r.copysign(p.x);
        Vec2::new(ox, ox * (p.y / p.x).atan() / FRAC_PI_4)
    } else {
        let oy = r.copysign(p.y);
        Vec2::new(oy * (p.x / p.y).atan() / FRAC_PI_4, oy)
    };
    let u = 0.5 * (o + Vec2::ONE);
    Vec2::new(clamp_unit(u.x), clamp_unit(u.y))
}

/// Cosine-weighted direction on the `+z` hemisphere by Malley's method: a uniform point of the
/// unit disk (concentric map) lifted onto the hemisphere. Density [`cosine_hemisphere_pdf`].
pub fn sample_cosine_hemisphere(u: Vec2) -> Vec3 {
    let d = sample_uniform_disk_concentric(u);
    let z = (1.0 - d.length_squared()).max(0.0).sqrt();
    Vec3::new(d.x, d.y, z)
}

/// Solid-angle density of [`sample_cosine_hemisphere`]: `max(cos θ, 0) / π`.
pub fn cosine_hemisphere_pdf(cos_theta: f32) -> f32 {
    cos_theta.max(0.0) * FRAC_1_PI
}

/// Inverse of [`sample_cosine_hemisphere`]: projects `w` onto the disk and inverts the
/// concentric map (the sign of `w.z` is ignored).
pub fn invert_cosine_hemisphere(w: Vec3) -> Vec2 {
    invert_uniform_disk_concentric(Vec2::new(w.x, w.y))
}

/// Uniform direction on the `+z` hemisphere: `cos θ = u₀`, `φ = 2πu₁`. Density
/// [`uniform_hemisphere_pdf`].
pub fn sample_uniform_hemisphere(u: Vec2) -> Vec3 {
    let z = u.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let (s, c) = (TAU * u.y).sin_cos();
    Vec3::new(r * c, r * s, z)
}

/// Solid-angle density of [`sample_uniform_hemisphere`] on the `+z` hemisphere: `1 / (2π)`
/// (callers return 0 themselves for directions with `cos θ < 0`).
pub fn uniform_hemisphere_pdf() -> f32 {
    INV_TWO_PI
}

/// Inverse of [`sample_uniform_hemisphere`] (`w.z` is taken as `cos θ`, clamped to `[0, 1)`).
/// At the pole the azimuth is undefined and 0 is returned for `u₁`.
pub fn invert_uniform_hemisphere(w: Vec3) -> Vec2 {
    Vec2::new(clamp_unit(w.z), clamp_unit(azimuth(w.x, w.y) * INV_TWO_PI))
}

/// Uniform direction on the unit sphere: `cos θ = 1 − 2u₀`, `φ = 2πu₁` (Archimedes: equal `z`
/// bands have equal area). Density [`uniform_sphere_pdf`].
pub fn sample_uniform_sphere(u: Vec2) -> Vec3 {
    let z = 1.0 - 2.0 * u.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let (s, c) = (TAU * u.y).sin_cos();
    Vec3::new(r * c, r * s, z)
}

/// Solid-angle density of [`sample_uniform_sphere`]: `1 / (4π)`.
pub fn uniform_sphere_pdf() -> f32 {
    INV_FOUR_PI
}

/// Inverse of [`sample_uniform_sphere`]. At the poles the azimuth is undefined and 0 is
/// returned for `u₁`.
pub fn invert_uniform_sphere(w: Vec3) -> Vec2 {
    Vec2::new(clamp_unit(0.5 * (1.0 - w.z)), clamp_unit(azimuth(w.x, w.y) * INV_TWO_PI))
}

/// Uniformly distributed barycentric coordinates `(b₀, b₁, b₂)` (non-negative, summing to 1)
/// by the classic square-root map: `b₀ = 1 − √u₀`, `b₁ = u₁ √u₀`, `b₂ = 1 − b₀ − b₁`
/// (Osada et al. 2002; pbrt-v3 §13.6.5). `u₀` picks a line parallel to the edge opposite vertex
/// 0 with probability proportional to its length, `u₁` a point on it. The map is invertible
/// ([`invert_uniform_triangle`]); the point `b₀ a + b₁ b + b₂ c` has density
/// [`uniform_triangle_pdf`] with respect to area.
pub fn sample_uniform_triangle(u: Vec2) -> [f32; 3] {
    let su0 = u.x.max(0.0).sqrt();
    let b0 = 1.0 - su0;
    let b1 = u.y * su0;
    [b0, b1, (1.0 - b0 - b1).max(0.0)]
}

/// Area density of [`sample_uniform_triangle`] for a triangle of area `area`: `1 / area`
/// (0 for a degenerate triangle).
pub fn uniform_triangle_pdf(area: f32) -> f32 {
    if area > 0.0 {
        1.0 / area
    } else {
        0.0
    }
}

/// Inverse of [`sample_uniform_triangle`]: the `u ∈ [0, 1)²` giving barycentrics `b` (only
/// `b₀` and `b₁` are used). At vertex 0 (`b₀ = 1`) `u₁` is undefined and 0 is returned.
pub fn invert_uniform_triangle(b: [f32; 3]) -> Vec2 {
    let su0 = 1.0 - b[0];
    let u1 = if su0 > 0.0 { b[1] / su0 } else { 0.0 };
    Vec2::new(clamp_unit(su0 * su0), clamp_unit(u1))
}

/// Converts a density with respect to area on a surface (e.g. a light) into a density with
/// respect to solid angle at a reference point: `pdf_area · r² / |cos θ_light|`, with `r²`
/// the squared distance between the points and `θ_light` the angle between the surface
/// normal and the connecting direction. Returns 0 when `cos_at_light` is 0 (the surface is
/// seen exactly edge-on, so it subtends no solid angle in that direction) or any input is not a
/// number.
pub fn area_to_solid_angle_pdf(pdf_area: f32, dist_sq: f32, cos_at_light: f32) -> f32 {
    let cos = cos_at_light.abs();
    if cos > 0.0 {
        let pdf = pdf_area * dist_sq / cos;
        if pdf.is_nan() {
            0.0
        } else {
            pdf
        }
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quarter_sin_cos_matches_f64() {
        let n = 100_000;
        let mut worst = 0.0f64;
        for i in 0..=n {
            let x = (i as f32 / n as f32 * 2.0 - 1.0) * FRAC_PI_4;
            let (s, c) = sin_cos_quarter(x);
            let (es, ec) = (x as f64).sin_cos();
            worst = worst.max((s as f64 - es).abs()).max((c as f64 - ec).abs());
        }
        // A few f32 ulps of values up to 1.
        assert!(worst < 3e-7, "{worst}");
    }
    use crate::sampler::Pcg32;

    /// u values on a `n × n` grid covering `[0, 1)²` including the edges `0` and `1 - 2^-24`.
    fn grid(n: usize) -> impl Iterator<Item = Vec2> {
        let f = move |i: usize| (i as f32 / (n - 1) as f32).min(ONE_MINUS_EPSILON);
        (0..n).flat_map(move |i| (0..n).map(move |j| Vec2::new(f(i), f(j))))
    }

    const EDGE: [f32; 4] = [0.0, 0.5, 0.25, ONE_MINUS_EPSILON];

    fn edge_cases() -> impl Iterator<Item = Vec2> {
        EDGE.iter().flat_map(|&a| EDGE.iter().map(move |&b| Vec2::new(a, b)))
    }

    #[test]
    fn disk_points_inside_and_invertible() {
        for u in grid(101).chain(edge_cases()) {
            let p = sample_uniform_disk_concentric(u);
            assert!(p.is_finite() && p.length() <= 1.0 + 1e-6, "{u} -> {p}");
            let v = invert_uniform_disk_concentric(p);
            assert!((v - u).abs().max_element() < 2e-6, "{u} -> {p} -> {v}");
        }
        assert_eq!(sample_uniform_disk_concentric(Vec2::splat(0.5)), Vec2::ZERO);
        // Corners of the square go to the diagonals at radius ~1.
        let p = sample_uniform_disk_concentric(Vec2::ZERO);
        assert!((p - Vec2::splat(-std::f32::consts::FRAC_1_SQRT_2)).length() < 1e-6);
    }

    #[test]
    fn disk_sample_of_inverse_is_identity() {
        let mut rng = Pcg32::new(3, 1);
        for _ in 0..10_000 {
            let p = sample_uniform_disk_concentric(Vec2::new(rng.next_f32(), rng.next_f32()));
            let q = sample_uniform_disk_concentric(invert_uniform_disk_concentric(p));
            assert!((p - q).length() < 2e-6);
        }
    }

    #[test]
    fn disk_pdf_normalized() {
        // Midpoint quadrature of the indicator over [-1, 1]².
        let n = 2000;
        let h = 2.0 / n as f64;
        let mut sum = 0.0;
        for i in 0..n {
            for j in 0..n {
                let p = Vec2::new((-1.0 + (i as f64 + 0.5) * h) as f32, (-1.0 + (j as f64 + 0.5) * h) as f32);
                if p.length_squared() <= 1.0 {
                    sum += uniform_disk_pdf() as f64 * h * h;
                }
            }
        }
        assert!((sum - 1.0).abs() < 1e-3, "{sum}");
    }

    #[test]
    fn cosine_hemisphere_unit_upper_and_invertible() {
        for u in grid(101).chain(edge_cases()) {
            let w = sample_cosine_hemisphere(u);
            assert!(w.is_finite() && (w.length() - 1.0).abs() < 1e-5 && w.z >= 0.0, "{u} -> {w}");
            let v = invert_cosine_hemisphere(w);
            assert!((v - u).abs().max_element() < 2e-6, "{u} -> {w} -> {v}");
        }
        assert_eq!(sample_cosine_hemisphere(Vec2::splat(0.5)), Vec3::Z);
    }

    /// Midpoint quadrature over the sphere in (cos θ, φ), where dω = d(cos θ) dφ.
    fn integrate_sphere(f: impl Fn(Vec3) -> f32) -> f64 {
        let (nc, np) = (1000, 200);
        let (hc, hp) = (2.0 / nc as f64, std::f64::consts::TAU / np as f64);
        let mut sum = 0.0;
        for i in 0..nc {
            let c = -1.0 + (i as f64 + 0.5) * hc;
            let s = (1.0 - c * c).sqrt();
            for j in 0..np {
                let phi = (j as f64 + 0.5) * hp;
                let w = Vec3::new((s * phi.cos()) as f32, (s * phi.sin()) as f32, c as f32);
                sum += f(w) as f64 * hc * hp;
            }
        }
        sum
    }

    #[test]
    fn direction_pdfs_normalized() {
        let cos = integrate_sphere(|w| cosine_hemisphere_pdf(w.z));
        assert!((cos - 1.0).abs() < 1e-4, "{cos}");
        let sph = integrate_sphere(|_| uniform_sphere_pdf());
        assert!((sph - 1.0).abs() < 1e-5, "{sph}");
        let hemi = integrate_sphere(|w| if w.z > 0.0 { uniform_hemisphere_pdf() } else { 0.0 });
        assert!((hemi - 1.0).abs() < 1e-5, "{hemi}");
        assert_eq!(cosine_hemisphere_pdf(-0.5), 0.0);
        assert_eq!(cosine_hemisphere_pdf(1.0), FRAC_1_PI);
    }

    #[test]
    fn uniform_sphere_unit_and_invertible() {
        for u in grid(101).chain(edge_cases()) {
            let w = sample_uniform_sphere(u);
            assert!(w.is_finite() && (w.length() - 1.0).abs() < 1e-5, "{u} -> {w}");
            // The azimuth is meaningless at the poles; compare directions there.
            let v = invert_uniform_sphere(w);
            let w2 = sample_uniform_sphere(v);
            assert!((w - w2).length() < 1e-5, "{u} -> {w} -> {v} -> {w2}");
            let sin_theta = (1.0 - w.z * w.z).max(0.0).sqrt();
            if sin_theta > 1e-3 {
                assert!((v.x - u.x).abs() < 1e-6, "{u} -> {v}");
                // u₁ near 1 may come back as a tiny value (φ wraps around); compare on the circle.
                let d = (v.y - u.y).abs();
                assert!(d.min(1.0 - d) < 1e-5 / sin_theta.clamp(1e-2, 1.0), "{u} -> {v}");
            }
        }
        assert_eq!(sample_uniform_sphere(Vec2::ZERO), Vec3::Z);
        assert!((sample_uniform_sphere(Vec2::splat(ONE_MINUS_EPSILON)).z + 1.0).abs() < 1e-6);
    }

    #[test]
    fn uniform_hemisphere_unit_and_invertible() {
        for u in grid(101).chain(edge_cases()) {
            let w = sample_uniform_hemisphere(u);
            assert!(w.is_finite() && (w.length() - 1.0).abs() < 1e-5 && w.z >= 0.0);
            let v = invert_uniform_hemisphere(w);
            assert!((sample_uniform_hemisphere(v) - w).length() < 1e-5);
            if w.z < 0.999 {
                let d = (v - u).abs();
                assert!(d.x < 1e-6 && d.y.min(1.0 - d.y) < 1e-5, "{u} -> {v}");
            }
        }
    }

    #[test]
    fn triangle_barycentrics_valid_and_invertible() {
        for u in grid(101).chain(edge_cases()) {
            let b = sample_uniform_triangle(u);
            assert!(b.iter().all(|&x| (0.0..=1.0).contains(&x)), "{u} -> {b:?}");
            assert!((b[0] + b[1] + b[2] - 1.0).abs() < 1e-6);
            let v = invert_uniform_triangle(b);
            if u.x > 1e-3 {
                assert!((v - u).abs().max_element() < 1e-5, "{u} -> {b:?} -> {v}");
            } else {
                // Near vertex 0, u₁ is ill-conditioned: check the point instead.
                let b2 = sample_uniform_triangle(v);
                assert!((0..3).all(|k| (b[k] - b2[k]).abs() < 1e-5));
            }
        }
        assert_eq!(sample_uniform_triangle(Vec2::ZERO), [1.0, 0.0, 0.0]);
        assert_eq!(invert_uniform_triangle([1.0, 0.0, 0.0]), Vec2::ZERO);
        assert_eq!(uniform_triangle_pdf(0.5), 2.0);
        assert_eq!(uniform_triangle_pdf(0.0), 0.0);
    }

    #[test]
    fn triangle_quadrature_of_mapping() {
        // The map has constant Jacobian: the barycentric area element b₁×b₂ summed over a grid of
        // small cells in u must be uniform. Check by counting: mean of b over the square = 1/3.
        let n = 512;
        let mut mean = [0.0f64; 3];
        for i in 0..n {
            for j in 0..n {
                let u = Vec2::new((i as f32 + 0.5) / n as f32, (j as f32 + 0.5) / n as f32);
                let b = sample_uniform_triangle(u);
                for k in 0..3 {
                    mean[k] += b[k] as f64 / (n * n) as f64;
                }
            }
        }
        for m in mean {
            assert!((m - 1.0 / 3.0).abs() < 1e-4, "{mean:?}");
        }
    }

    #[test]
    fn area_to_solid_angle() {
        assert_eq!(area_to_solid_angle_pdf(2.0, 9.0, 0.5), 36.0);
        assert_eq!(area_to_solid_angle_pdf(2.0, 9.0, -0.5), 36.0);
        assert_eq!(area_to_solid_angle_pdf(2.0, 9.0, 0.0), 0.0);
        assert_eq!(area_to_solid_angle_pdf(2.0, 9.0, -0.0), 0.0);
        assert_eq!(area_to_solid_angle_pdf(0.0, f32::INFINITY, 0.5), 0.0);
    }
}
