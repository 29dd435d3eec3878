//! Curves (hair, fur, grass, wires): tubes swept by a sphere whose radius varies along a cubic
//! centre line, the round curves of Embree, Mitsuba 3 (`bsplinecurve`, `linearcurve`) and,
//! standing in for its camera-facing ribbons, pbrt-v4 (`curve`).
//!
//! Each segment is a cubic Bézier centre line c(u) with a Bézier radius r(u), u ∈ [0, 1]
//! (B-splines and polylines are converted on load). Two profiles, as Mitsuba renders them
//! (probed ray by ray): polylines are swept by a sphere (a cone tangent to the spheres at
//! the joints, the envelope's radius r/cos α across the axis where the radius slopes by
//! tan α), B-splines by a circle across the curve (radius r(u) exactly, so that they are cut
//! flat where they end). A ray is intersected with the segment split into pieces short enough
//! to be straight to 1% of the radius: each piece is the convex hull of two spheres, a cone
//! tangent to both between two spherical caps (a "round cone"), met in closed form; for the
//! circle profile the sphere at each joint is shrunk by the cos α of the radius' slope there,
//! so that the cones pass through the circles of radius r(u) across the curve (exactly where
//! the radius is linear), and the spheres, shared by neighbouring pieces, only round joints. Only hits that enter the tube count, as with
//! Embree's back-face culled curves in Mitsuba: a ray that starts inside a fibre (a hair's
//! transmitted light) leaves it without a hit. The shading normal is the swept surface's own
//! at the hit's parameter ([`CurveSegment::normal_at`]), continuous across pieces; the
//! geometric normal is the piece's.

use crate::math::{Aabb, Ray, Vec3};
use glam::DVec3;

/// Largest straightness error of a piece, relative to the segment's smallest radius.
const STRAIGHTNESS: f32 = 0.01;
/// At most this many pieces per segment.
const MAX_PIECES: u32 = 64;

/// The cross-section a curve is swept with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CurveProfile {
    /// A sphere of radius r(u) (Mitsuba's `linearcurve`): round cones.
    Spheres,
    /// A circle of radius r(u) across the centre line (Mitsuba's `bsplinecurve`, and pbrt's
    /// curves, whose width is measured across the curve).
    Circles,
}

/// One cubic segment of a round curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurveSegment {
    /// Bézier control points of the centre line.
    pub p: [Vec3; 4],
    /// Bézier coefficients of the radius (each ≥ 0).
    pub r: [f32; 4],
    /// The curve's texture coordinate u at the segment's start and end.
    pub u: [f32; 2],
    /// Whether the sphere at the start (end) closes the tube there. Where a curve ends, Mitsuba's
    /// linear curves are capped so and its B-splines (and pbrt's curves) are open: cut where
    /// the swept surface ends, and seen through from that end.
    pub caps: [bool; 2],
    /// The cross-section swept along the centre line.
    pub profile: CurveProfile,
}

/// Where a ray enters a segment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurveHit {
    /// Ray distance.
    pub t: f32,
    /// Segment parameter of the swept sphere the hit lies on.
    pub s: f32,
    /// Unit normal of the traced surface (the piece's) at the hit.
    pub n: Vec3,
}

/// The segment's geometry at one parameter: centre, its first and second derivatives, radius
/// and its derivative.
#[derive(Clone, Copy, Debug)]
pub struct CurvePoint {
    /// Centre.
    pub c: Vec3,
    /// dc/ds.
    pub dc: Vec3,
    /// d²c/ds².
    pub ddc: Vec3,
    /// Radius.
    pub r: f32,
    /// dr/ds.
    pub dr: f32,
}

/// Cubic Bernstein weights at `t` and those of the first and second derivative.
fn bernstein(t: f32) -> ([f32; 4], [f32; 4], [f32; 4]) {
    let s = 1.0 - t;
    (
        [s * s * s, 3.0 * s * s * t, 3.0 * s * t * t, t * t * t],
        [-3.0 * s * s, 3.0 * s * (s - 2.0 * t), 3.0 * t * (2.0 * s - t), 3.0 * t * t],
        [6.0 * s, 6.0 * (3.0 * t - 2.0), 6.0 * (1.0 - 3.0 * t), 6.0 * t],
    )
}

impl CurveSegment {
    /// A uniform cubic B-spline span of control points `p` and radii `r` (Mitsuba's
    /// `bsplinecurve`), as the Bézier segment that traces the same curve.
    pub fn bspline(p: [Vec3; 4], r: [f32; 4], u: [f32; 2]) -> CurveSegment {
        let points = [
            (p[0] + 4.0 * p[1] + p[2]) / 6.0,
            (2.0 * p[1] + p[2]) / 3.0,
            (p[1] + 2.0 * p[2]) / 3.0,
            (p[1] + 4.0 * p[2] + p[3]) / 6.0,
        ];
        let radii = [
            (r[0] + 4.0 * r[1] + r[2]) / 6.0,
            (2.0 * r[1] + r[2]) / 3.0,
            (r[1] + 2.0 * r[2]) / 3.0,
            (r[1] + 4.0 * r[2] + r[3]) / 6.0,
        ];
        CurveSegment { p: points, r: radii, u, caps: [true; 2], profile: CurveProfile::Circles }
    }

    /// A straight piece from `a` (radius `ra`) to `b` (radius `rb`), the radius linear between.
    pub fn linear(a: Vec3, b: Vec3, ra: f32, rb: f32, u: [f32; 2]) -> CurveSegment {
        let lerp = |x: f32| (a + (b - a) * x, ra + (rb - ra) * x);
        let ([p1, p2], [r1, r2]) = ([lerp(1.0 / 3.0).0, lerp(2.0 / 3.0).0], [lerp(1.0 / 3.0).1, lerp(2.0 / 3.0).1]);
        CurveSegment { p: [a, p1, p2, b], r: [ra, r1, r2, rb], u, caps: [true; 2], profile: CurveProfile::Spheres }
    }

    /// The segment's geometry at parameter `s`.
    pub fn at(&self, s: f32) -> CurvePoint {
        let (b, db, ddb) = bernstein(s);
        let sum = |w: [f32; 4]| self.p.iter().zip(w).fold(Vec3::ZERO, |acc, (p, w)| acc + *p * w);
        let sum_r = |w: [f32; 4]| self.r.iter().zip(w).map(|(r, w)| r * w).sum::<f32>();
        CurvePoint { c: sum(b), dc: sum(db), ddc: sum(ddb), r: sum_r(b), dr: sum_r(db) }
    }

    /// A box around the tube (the control points' hull holds the centre line, the largest
    /// coefficient bounds the radius).
    pub fn bounds(&self) -> Aabb {
        let r = self.r.iter().fold(0.0f32, |a, &b| a.max(b));
        let b = Aabb::from_points(&self.p);
        Aabb::new(b.min - Vec3::splat(r), b.max + Vec3::splat(r))
    }

    /// How many straight pieces the segment is traced as: a cubic's distance from its chord
    /// over a parameter span h is at most h²/8 · max|c″|, and |c″| ≤ 6 · the largest second
    /// difference of the control points (the hull of the derivative's Bézier form). The
    /// radius it is measured against is the smallest, but not below a quarter of the largest:
    /// a hair tapering to a point would otherwise always take the most pieces.
    fn pieces(&self) -> u32 {
        let [p0, p1, p2, p3] = self.p;
        let second = (p0 - 2.0 * p1 + p2).length().max((p1 - 2.0 * p2 + p3).length());
        let r_min = self.r.iter().fold(f32::INFINITY, |a, &b| a.min(b));
        let r_max = self.r.iter().fold(0.0f32, |a, &b| a.max(b));
        let r_ref = r_min.max(0.25 * r_max).max(1e-30);
        let n = (0.75 * second / (STRAIGHTNESS * r_ref)).sqrt().ceil();
        if n.is_finite() {
            (n as u32).clamp(1, MAX_PIECES)
        } else {
            MAX_PIECES
        }
    }

    /// The first point where `ray` enters the tube within `(0, t_max)`.
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<CurveHit> {
        let n = self.pieces();
        let ends = |i: u32| self.piece_end(i, n);
        let (o, d) = (ray.o.as_dvec3(), ray.d.as_dvec3());
        let mut best: Option<(f64, u32, f64, DVec3)> = None;
        let mut piece = [ends(0), ends(1)];
        let mut before: Option<(DVec3, f64)> = None;
        for i in 0..n {
            let after = (i + 1 < n).then(|| ends(i + 2));
            let limit = best.map_or(f64::from(t_max), |b| b.0);
            let cone = self.end_piece(self.cone(piece[0], piece[1]), i, n);
            if let Some((t, s, normal)) = cone.entry(o, d, limit) {
                // A piece's surface inside its neighbour is inside the tube, not on it.
                let p = o + d * t;
                let inside = |nb: Option<(DVec3, f64)>, own: (DVec3, f64)| {
                    nb.is_some_and(|other| self.cone(own, other).contains(p, 1e-9 * (own.1 + other.1)))
                };
                if !inside(before, piece[0]) && !inside(after, piece[1]) {
                    best = Some((t, i, s, normal));
                }
            }
            before = Some(piece[0]);
            if let Some(next) = after {
                piece = [piece[1], next];
            }
        }
        let (t, i, s, normal) = best?;
        Some(CurveHit { t: t as f32, s: ((f64::from(i) + s) / f64::from(n)) as f32, n: normal.as_vec3() })
    }

    /// Piece `i` of `n` with the segment's ends: capped by their spheres, or open, cut across
    /// the curve's tangent there (where the flat cut of a circle sweep lies).
    fn end_piece(&self, mut cone: RoundCone, i: u32, n: u32) -> RoundCone {
        cone.caps = [i > 0 || self.caps[0], i + 1 < n || self.caps[1]];
        for (end, s) in [(0, 0.0), (1, 1.0)] {
            if !cone.caps[end] {
                let t = self.at(s).dc.as_dvec3();
                cone.cut[end] = if t.length_squared() > 0.0 { t.normalize() } else { cone.w };
            }
        }
        cone
    }

    /// The piece between two joint spheres (centre, radius), for the segment's profile.
    fn cone(&self, a: (DVec3, f64), b: (DVec3, f64)) -> RoundCone {
        RoundCone { planar: self.profile == CurveProfile::Circles, ..RoundCone::new(a.0, b.0, a.1, b.1) }
    }

    /// The joint sphere (centre, radius) at parameter i/n, where piece `i` of `n` starts, in
    /// double precision: the swept sphere, or for swept circles the sphere of radius r·cos α
    /// (tan α = (dr/ds)/|dc/ds|), to which a cone of the radius' slope through the circle of
    /// radius r is tangent.
    fn piece_end(&self, i: u32, n: u32) -> (DVec3, f64) {
        let (b, db, _) = bernstein(i as f32 / n as f32);
        let sum = |w: [f32; 4]| self.p.iter().zip(w).fold(DVec3::ZERO, |acc, (p, w)| acc + p.as_dvec3() * f64::from(w));
        let sum_r = |w: [f32; 4]| self.r.iter().zip(w).map(|(r, w)| f64::from(r * w)).sum::<f64>();
        let (c, r) = (sum(b), sum_r(b).max(0.0));
        let r = match self.profile {
            CurveProfile::Spheres => r,
            CurveProfile::Circles => {
                let (speed, dr) = (sum(db).length(), sum_r(db));
                if speed > 0.0 {
                    r / (1.0 + (dr / speed).powi(2)).sqrt()
                } else {
                    r
                }
            }
        };
        (c, r)
    }

    /// Whether `p` lies inside the piece at the segment's start (`end` 0) or end (1) by more
    /// than `margin`: where a curve continues into this segment, a hit on its neighbour there
    /// is inside the tube. (Points on the sphere the two share are on both.)
    pub fn end_contains(&self, end: usize, p: Vec3, margin: f32) -> bool {
        let n = self.pieces();
        let i = if end == 0 { 0 } else { n - 1 };
        let cone = self.end_piece(self.cone(self.piece_end(i, n), self.piece_end(i + 1, n)), i, n);
        cone.contains(p.as_dvec3(), f64::from(margin))
    }

    /// The surface's unit normal at a hit point `p` of parameter `s`, continuous across
    /// pieces. Swept spheres: the radial direction of the sphere at `s` (the envelope of a
    /// family of spheres touches each along the circle where it is normal to the sphere).
    /// Swept circles: the direction e from the centre line across it, tilted against the
    /// tangent t by the radius' slope, e − (dr/ds)/|dc/ds|·t, the normal of c + r·e.
    pub fn normal_at(&self, s: f32, p: Vec3) -> Vec3 {
        let g = self.at(s);
        match self.profile {
            CurveProfile::Spheres => (p - g.c).normalize_or_zero(),
            CurveProfile::Circles => {
                let speed = g.dc.length();
                if speed == 0.0 {
                    return (p - g.c).normalize_or_zero();
                }
                let t = g.dc / speed;
                let e = (p - g.c - t * t.dot(p - g.c)).normalize_or_zero();
                (e - t * (g.dr / speed)).normalize_or_zero()
            }
        }
    }
}

/// The convex hull of two spheres: a cone tangent to both between their caps.
struct RoundCone {
    a: DVec3,
    ra: f64,
    b: DVec3,
    rb: f64,
    /// Unit axis a → b and length.
    w: DVec3,
    len: f64,
    /// sin α of the cone's half-angle, (ra − rb)/len (positive when it narrows toward b).
    sin: f64,
    /// Whether the spheres at a and b close it (see [`CurveSegment::caps`]); an open end is
    /// cut flat by the plane through its centre across `cut`.
    caps: [bool; 2],
    /// The normals (along the curve) of the planes that cut open ends.
    cut: [DVec3; 2],
    /// Whether hits report the parameter of the plane across the axis they lie in (swept
    /// circles) rather than that of the sphere they touch.
    planar: bool,
}

impl RoundCone {
    fn new(a: DVec3, b: DVec3, ra: f64, rb: f64) -> RoundCone {
        let len = (b - a).length();
        let w = if len > 0.0 { (b - a) / len } else { DVec3::Z };
        RoundCone {
            a,
            ra,
            b,
            rb,
            w,
            len,
            sin: if len > 0.0 { (ra - rb) / len } else { 0.0 },
            caps: [true; 2],
            cut: [w; 2],
            planar: false,
        }
    }

    /// Whether a point of the side, at `q` from `a` and axial `x`, lies on the hull: between
    /// the caps' tangent circles, or on the inner side of an open end's cut.
    fn in_band(&self, q: DVec3, x: f64) -> bool {
        let start = if self.caps[0] { x >= self.ra * self.sin } else { q.dot(self.cut[0]) >= 0.0 };
        let end = if self.caps[1] {
            x <= self.len + self.rb * self.sin
        } else {
            (q - self.w * self.len).dot(self.cut[1]) <= 0.0
        };
        start && end
    }

    /// One sphere holds the other: the hull is the larger sphere.
    fn degenerate(&self) -> bool {
        self.len <= (self.ra - self.rb).abs()
    }

    /// Whether `p` lies inside by more than the distance `margin`.
    fn contains(&self, p: DVec3, margin: f64) -> bool {
        let in_sphere = |c: DVec3, r: f64| (p - c).length() < r - margin;
        let degenerate = self.degenerate();
        let capped = |end: usize| self.caps[end] || degenerate;
        if (capped(0) && in_sphere(self.a, self.ra)) || (capped(1) && in_sphere(self.b, self.rb)) {
            return true;
        }
        if degenerate {
            return false;
        }
        let x = (p - self.a).dot(self.w);
        let rho = (p - self.a - x * self.w).length();
        let cos = (1.0 - self.sin * self.sin).sqrt();
        self.in_band(p - self.a, x) && rho * cos + x * self.sin < self.ra - margin
    }

    /// The entry into the hull along o + t·d within (0, t_max): its distance, the parameter
    /// (0 at `a`, 1 at `b`) of the sphere it touches, and the unit normal. None when the ray
    /// starts inside.
    fn entry(&self, o: DVec3, d: DVec3, t_max: f64) -> Option<(f64, f64, DVec3)> {
        if self.contains(o, 0.0) {
            return None;
        }
        let mut best: Option<(f64, f64, DVec3)> = None;
        let mut keep = |t: f64, s: f64, n: DVec3| {
            if t > 0.0 && t < t_max && best.is_none_or(|b| t < b.0) {
                best = Some((t, s, n));
            }
        };
        let dd = d.length_squared();
        // The caps: the first root of |o + t·d − c|² = r².
        let degenerate = self.degenerate();
        for (c, r, s, capped) in [(self.a, self.ra, 0.0, self.caps[0]), (self.b, self.rb, 1.0, self.caps[1])] {
            if !(capped || degenerate) {
                continue;
            }
            let oc = o - c;
            let half_b = oc.dot(d);
            let disc = half_b * half_b - dd * (oc.length_squared() - r * r);
            if r > 0.0 && disc >= 0.0 {
                let t = (-half_b - disc.sqrt()) / dd;
                // Only the part of the sphere beyond the cone's band is on the hull (the rest
                // is inside, and reached from outside only through an open end).
                let x = (o + d * t - self.a).dot(self.w);
                let exposed =
                    degenerate || if s == 0.0 { x <= self.ra * self.sin } else { x >= self.len + self.rb * self.sin };
                if exposed {
                    keep(t, s, (o + d * t - c) / r);
                }
            }
        }
        if !degenerate {
            // The cone: ρ·cos α + x·sin α = ra, for axial x and radial ρ, squared to
            // cos²α·(|q|² − x²) = (ra − x·sin α)² with q = o + t·d − a, a quadratic in t.
            let (sin, cos2) = (self.sin, 1.0 - self.sin * self.sin);
            let oa = o - self.a;
            let (x0, xd) = (oa.dot(self.w), d.dot(self.w));
            let k = self.ra - sin * x0;
            let qa = cos2 * (dd - xd * xd) - sin * sin * xd * xd;
            let qb = cos2 * (oa.dot(d) - x0 * xd) + sin * xd * k;
            let qc = cos2 * (oa.length_squared() - x0 * x0) - k * k;
            let disc = qb * qb - qa * qc;
            if disc >= 0.0 && qa != 0.0 {
                let root = disc.sqrt();
                // Written to avoid cancellation (Numerical Recipes §5.6).
                let q = -(qb + root.copysign(qb));
                let mut ts = [q / qa, if q != 0.0 { qc / q } else { q / qa }];
                ts.sort_by(f64::total_cmp);
                for t in ts {
                    let p = oa + d * t;
                    let x = p.dot(self.w);
                    let radial = p - x * self.w;
                    let rho = radial.length();
                    // The nappe the tube lies on, within the band between the caps' tangent
                    // circles, entered rather than left.
                    if !self.in_band(p, x) || self.ra - sin * x < 0.0 || rho == 0.0 {
                        continue;
                    }
                    let n = sin * self.w + cos2.sqrt() * radial / rho;
                    if n.dot(d) < 0.0 {
                        let s = if self.planar { x / self.len } else { (x - self.ra * sin) / (self.len * cos2) };
                        keep(t, s.clamp(0.0, 1.0), n);
                        break;
                    }
                }
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Pcg32;

    /// Signed distance from `p` to the swept-sphere tube (outside it, exact for the union of
    /// the spheres at 2001 parameters, spaced far below the radii).
    fn distance(seg: &CurveSegment, p: Vec3) -> f32 {
        (0..=2000).map(|i| seg.at(i as f32 / 2000.0)).map(|g| (p - g.c).length() - g.r).fold(f32::INFINITY, f32::min)
    }

    /// The first contact of `ray` with the tube by sphere tracing the distance above.
    fn traced(seg: &CurveSegment, ray: &Ray) -> Option<f32> {
        let mut t = 0.0;
        for _ in 0..400 {
            let d = distance(seg, ray.at(t));
            if d < 1e-5 {
                return Some(t);
            }
            t += d;
            if t > 20.0 {
                return None;
            }
        }
        None
    }

    fn bent() -> CurveSegment {
        CurveSegment::bspline(
            [
                Vec3::new(-1.0, 0.0, 0.0),
                Vec3::new(-0.3, 0.8, 0.1),
                Vec3::new(0.4, -0.2, 0.3),
                Vec3::new(1.0, 0.5, -0.2),
            ],
            [0.10, 0.14, 0.06, 0.09],
            [0.0, 1.0],
        )
    }

    /// Random rays aimed near a bent segment of varying radius: where sphere tracing the
    /// tube's distance finds a contact the intersection finds it too, at the same distance to
    /// within the pieces' straightness (1% of the radius) and facing the ray; where it finds
    /// none, the intersection finds none, but for rays grazing the tube within that tolerance.
    #[test]
    fn hits_match_sphere_tracing_of_the_swept_spheres() {
        let seg = CurveSegment { profile: CurveProfile::Spheres, ..bent() };
        let mut rng = Pcg32::new(7, 1);
        let (mut hits, mut misses) = (0, 0);
        let tolerance = 2.0 * STRAIGHTNESS * 0.06;
        for _ in 0..300 {
            let o = Vec3::new(rng.next_f32() * 4.0 - 2.0, rng.next_f32() * 4.0 - 2.0, 3.0);
            let g = seg.at(rng.next_f32());
            let off = Vec3::new(rng.next_f32() - 0.5, rng.next_f32() - 0.5, rng.next_f32() - 0.5) * (3.0 * g.r);
            let ray = Ray::new(o, (g.c + off - o).normalize());
            match (seg.intersect(&ray, f32::INFINITY), traced(&seg, &ray)) {
                (Some(h), Some(t)) => {
                    hits += 1;
                    assert!((h.t - t).abs() < tolerance, "hit {} traced {t}", h.t);
                    assert!(h.n.dot(ray.d) < 0.0 && (h.n.length() - 1.0).abs() < 1e-4);
                    let n = seg.normal_at(h.s, ray.at(h.t));
                    assert!(n.dot(h.n) > 0.99, "shading {n} geometric {}", h.n);
                }
                (None, None) => misses += 1,
                (h, t) => {
                    let t = h.map_or_else(|| t.unwrap(), |h| h.t);
                    let closest = (0..2000).map(|i| distance(&seg, ray.at(t + (i as f32 - 1000.0) * 1e-3)));
                    assert!(closest.fold(f32::INFINITY, f32::min).abs() < tolerance, "{h:?} vs traced {t}");
                }
            }
        }
        assert!(hits > 100 && misses > 30, "{hits} hits, {misses} misses");
    }

    /// Rays aimed at the centre line of a bent B-spline of varying radius hit where its
    /// cross-section through the hit (the plane across the curve at the hit's parameter) has
    /// radius r there, to the pieces' straightness; the shading normal is that of c + r·e.
    #[test]
    fn circle_sweep_hits_lie_on_their_cross_sections() {
        let seg = bent();
        let mut rng = Pcg32::new(5, 2);
        for _ in 0..300 {
            let g = seg.at(0.05 + 0.9 * rng.next_f32());
            let o = g.c + Vec3::new(rng.next_f32() - 0.5, rng.next_f32() - 0.5, 1.0).normalize() * 3.0;
            let ray = Ray::new(o, (g.c - o).normalize());
            let h = seg.intersect(&ray, f32::INFINITY).expect("aimed at the centre line");
            let p = ray.at(h.t);
            // The parameter whose plane across the curve holds p, by bisection near the hit's.
            let across = |s: f32| (p - seg.at(s).c).dot(seg.at(s).dc);
            let (mut lo, mut hi) = ((h.s - 0.05).max(0.0), (h.s + 0.05).min(1.0));
            assert!(across(lo) * across(hi) <= 0.0, "no cross-section near s = {}", h.s);
            for _ in 0..40 {
                let mid = 0.5 * (lo + hi);
                if across(lo) * across(mid) <= 0.0 {
                    hi = mid
                } else {
                    lo = mid
                }
            }
            let c = seg.at(lo);
            assert!(
                ((p - c.c).length() - c.r).abs() < 2.0 * STRAIGHTNESS * c.r,
                "|p − c| {} vs r {}",
                (p - c.c).length(),
                c.r
            );
            assert!((h.s - lo).abs() < 0.02, "hit parameter {} vs its plane's {lo}", h.s);
            let n = seg.normal_at(h.s, p);
            assert!(n.dot(h.n) > 0.99, "shading {n} geometric {} at s {}", h.n, h.s);
        }
    }

    /// A straight B-spline whose radius falls linearly, where Mitsuba 3.9.1's `bsplinecurve`
    /// (probed ray by ray) has its side at distance r(u) from the axis, a cone's normal, and
    /// flat ends at the planes through the end points: control points z = −3, −1, 1, 3 with
    /// radii 1.6, 1.2, 0.8, 0.4 (the curve runs from z = −1 to 1, r = 1.2 − 0.2(z + 1)).
    #[test]
    fn bspline_cone_as_mitsuba_renders_it() {
        let seg = CurveSegment {
            caps: [false; 2],
            ..CurveSegment::bspline(
                [-3.0, -1.0, 1.0, 3.0].map(|z| Vec3::new(0.0, 0.0, z)),
                [1.6, 1.2, 0.8, 0.4],
                [0.0, 1.0],
            )
        };
        let probe = |z: f32| seg.intersect(&Ray::new(Vec3::new(5.0, 0.0, z), -Vec3::X), f32::INFINITY);
        for (z, x) in [(-0.99, 1.198), (-0.9, 1.18), (-0.6, 1.12), (0.0, 1.0), (0.95, 0.81), (1.0, 0.8)] {
            let h = probe(z).unwrap_or_else(|| panic!("no hit at z = {z}"));
            assert!((5.0 - h.t - x).abs() < 1e-4, "z {z}: side at {} instead of {x}", 5.0 - h.t);
            let n = Vec3::new(1.0, 0.0, 0.2).normalize();
            assert!(
                (h.n - n).length() < 1e-4 && (seg.normal_at(h.s, Vec3::new(5.0 - h.t, 0.0, z)) - n).length() < 1e-4
            );
            assert!((h.s - (z + 1.0) / 2.0).abs() < 1e-4, "z {z}: parameter {}", h.s);
        }
        for z in [-1.01, -1.1, 1.01, 1.03] {
            assert_eq!(probe(z), None, "beyond the end at z = {z}");
        }
    }

    /// A ray that starts inside the tube leaves it without a hit, whichever way it points; one
    /// that starts just outside and points in enters at once.
    #[test]
    fn rays_from_inside_do_not_hit() {
        let seg = bent();
        let g = seg.at(0.4);
        let mut rng = Pcg32::new(3, 9);
        for _ in 0..200 {
            let d = Vec3::new(rng.next_f32() - 0.5, rng.next_f32() - 0.5, rng.next_f32() - 0.5).normalize();
            assert_eq!(seg.intersect(&Ray::new(g.c + d * (0.5 * g.r), d), f32::INFINITY), None);
        }
        let side = g.dc.cross(Vec3::Z).normalize();
        let start = g.c + side * (g.r * 1.01);
        let h = seg.intersect(&Ray::new(start, -side), f32::INFINITY).expect("enters");
        assert!(h.t < 0.02 * g.r && (h.s - 0.4).abs() < 0.05, "{h:?}");
        assert_eq!(seg.intersect(&Ray::new(start, -side), 0.001 * g.r), None, "beyond t_max");
    }

    /// A straight piece of constant radius is a capsule: its side at distance r from the axis,
    /// its caps the spheres at the ends.
    #[test]
    fn straight_segment_is_a_capsule() {
        let seg = CurveSegment::linear(Vec3::ZERO, Vec3::new(0.0, 2.0, 0.0), 0.25, 0.25, [0.0, 1.0]);
        let h = seg.intersect(&Ray::new(Vec3::new(0.0, 1.5, 5.0), -Vec3::Z), f32::INFINITY).unwrap();
        assert!((h.t - 4.75).abs() < 1e-5 && (h.s - 0.75).abs() < 1e-4 && (h.n - Vec3::Z).length() < 1e-5, "{h:?}");
        let cap = seg.intersect(&Ray::new(Vec3::new(0.0, 5.0, 0.0), -Vec3::Y), f32::INFINITY).unwrap();
        assert!((cap.t - 2.75).abs() < 1e-5 && cap.s == 1.0 && (cap.n - Vec3::Y).length() < 1e-5, "{cap:?}");
        assert_eq!(seg.intersect(&Ray::new(Vec3::new(0.3, 1.0, 5.0), -Vec3::Z), f32::INFINITY), None);
        // The B-spline of a straight, evenly spaced polygon is that line.
        let line = CurveSegment::bspline([0.0, 1.0, 2.0, 3.0].map(|y| Vec3::new(0.0, y, 0.0)), [0.2; 4], [0.0, 1.0]);
        assert!((line.at(0.0).c - Vec3::new(0.0, 1.0, 0.0)).length() < 1e-6 && (line.at(1.0).c.y - 2.0).abs() < 1e-6);
    }

    /// An open end (a curve's end, for B-splines) is cut where the swept surface ends and seen
    /// through along the axis; a capped one is the sphere there.
    #[test]
    fn open_and_capped_ends() {
        let mut seg = CurveSegment::linear(Vec3::ZERO, Vec3::Y, 0.2, 0.2, [0.0, 1.0]);
        let beyond = Ray::new(Vec3::new(0.0, 1.1, 5.0), -Vec3::Z);
        let axial = Ray::new(Vec3::new(0.05, 5.0, 0.0), -Vec3::Y);
        assert!(seg.intersect(&beyond, f32::INFINITY).is_some() && seg.intersect(&axial, f32::INFINITY).is_some());
        seg.caps = [true, false];
        assert_eq!(seg.intersect(&beyond, f32::INFINITY), None);
        assert_eq!(seg.intersect(&axial, f32::INFINITY), None, "the open end is seen through");
        let side = seg.intersect(&Ray::new(Vec3::new(0.0, 0.95, 5.0), -Vec3::Z), f32::INFINITY).unwrap();
        assert!((side.t - 4.8).abs() < 1e-5);
        let start = seg.intersect(&Ray::new(Vec3::new(0.0, -0.1, 5.0), -Vec3::Z), f32::INFINITY);
        assert!(start.is_some(), "the start is still capped");
    }

    /// A straight segment is one piece whatever its radii; a bent one takes more the thinner it
    /// is, but a tip tapering to radius 0 no more than a quarter of its base radius asks for.
    #[test]
    fn pieces_follow_bending_and_radius() {
        let straight = CurveSegment::linear(Vec3::ZERO, Vec3::X, 0.01, 0.0, [0.0, 1.0]);
        assert_eq!(straight.pieces(), 1);
        let bent = |r: [f32; 4]| CurveSegment { r, ..bent() };
        let (thick, thin) = (bent([0.1; 4]).pieces(), bent([0.025; 4]).pieces());
        assert!(thick > 1 && thin > thick && thin < MAX_PIECES, "{thick} {thin}");
        assert_eq!(bent([0.1, 0.07, 0.03, 0.0]).pieces(), thin);
    }

    /// The swept sphere's normal is radial on a straight tube of constant radius, and tilts
    /// toward the thin end where the radius shrinks (a cone's normal).
    #[test]
    fn shading_normals_of_tubes_and_cones() {
        let tube = CurveSegment::linear(Vec3::ZERO, Vec3::X, 0.1, 0.1, [0.0, 1.0]);
        assert!((tube.normal_at(0.5, Vec3::new(0.5, 0.1, 0.0)) - Vec3::Y).length() < 1e-6);
        let cone = CurveSegment::linear(Vec3::ZERO, Vec3::X, 0.2, 0.1, [0.0, 1.0]);
        let h = cone.intersect(&Ray::new(Vec3::new(0.5, 3.0, 0.0), -Vec3::Y), f32::INFINITY).unwrap();
        let sin = 0.1f32; // (ra − rb)/len
        assert!((h.n - Vec3::new(sin, (1.0 - sin * sin).sqrt(), 0.0)).length() < 1e-4, "{h:?}");
        let n = cone.normal_at(h.s, Vec3::new(0.5, 3.0 - h.t, 0.0));
        assert!((n - h.n).length() < 1e-3, "{n} vs {}", h.n);
    }
}
