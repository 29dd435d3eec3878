//! pbrt-v4's `realistic` camera: rays traced from the film through a system of spherical lens
//! elements and an aperture stop (Kolb, Mitchell & Hanrahan 1995; pbrt-v4 §5.3).
//!
//! Coordinates are pbrt's camera space in metres: the film at z = 0 with +x to the image's
//! right as seen from behind, +y up, the lens in front of it along +z. The elements, read
//! from the scene side to the film side, each give the curvature radius of an interface (0
//! for the stop), its distance to the next one (the last: to the film, set by focusing), the
//! index of the medium behind it and its aperture diameter, all from the lens file in mm.
//!
//! A camera ray starts at a film point, aims at a point of the exit pupil's bounding box for
//! that film radius (precomputed on 64 rings, as pbrt does), and is traced through every
//! interface; rays the elements or the stop block carry nothing. The ray's weight,
//! cos⁴θ · A / z_rear² (A the box's area, θ the angle of the film-side ray to the axis), makes
//! the pixel the irradiance on the film, as in pbrt; since every point of the box is
//! sampled with the same density, the expected weight does not depend on the box as long as
//! it holds the whole pupil.
//!
//! A shaped stop ([`Aperture`], pbrt's `aperture`: a built-in diaphragm or an image) weights
//! each ray by the shape's value where the ray crosses the stop's square, the values scaled
//! to average π/4 over the square so that the stop passes as much light as the round one.

use std::sync::Arc;

use crate::bsdf::fresnel::refract;
use crate::math::{Vec2, Vec3};

/// One interface of a lens system, in metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LensElement {
    /// Signed radius of the spherical interface; 0 for the aperture stop.
    pub curvature_radius: f32,
    /// Distance along the axis to the next interface (the film after the last one).
    pub thickness: f32,
    /// Index of refraction behind the interface (toward the film); 0 or 1 for air.
    pub eta: f32,
    /// Radius of the interface's clear aperture.
    pub aperture_radius: f32,
}

/// The shape of an aperture stop over the square [−R, R]² of the stop's radius R (pbrt-v4's
/// aperture image): a grid of weights, bilinearly interpolated between pixel centres, 0
/// outside the square.
#[derive(Clone, Debug, PartialEq)]
pub struct Aperture {
    width: usize,
    height: usize,
    /// Row `j` covers lens-space y from −R (row 0) up to +R.
    values: Vec<f32>,
}

/// The resolution of the built-in diaphragms (pbrt's).
const BUILTIN_RESOLUTION: usize = 256;

impl Aperture {
    /// pbrt-v4's built-in diaphragms: `gaussian` (exp(−r²) − e⁻¹ over the unit disk),
    /// `square` (the middle half of the square on each side), `pentagon` (regular, corners
    /// at 0.8 of the radius) and `star` (five points, inner corners at cos 72°/cos 36°). Each
    /// is drawn in coordinates whose y runs down the stop, as pbrt draws it before flipping
    /// the image.
    pub fn builtin(name: &str) -> Option<Aperture> {
        let polygon = |corners: Vec<Vec2>| move |p: Vec2| inside_polygon(&corners, p) as u8 as f32;
        let shape: Box<dyn Fn(Vec2) -> f32> = match name {
            "gaussian" => Box::new(|p: Vec2| ((-p.length_squared()).exp() - (-1.0f32).exp()).max(0.0)),
            "square" => Box::new(|p: Vec2| (p.x.abs() < 0.5 && p.y.abs() < 0.5) as u8 as f32),
            "pentagon" => Box::new(polygon(
                (0..5)
                    .map(|k| {
                        let a = (90.0 - 72.0 * k as f32).to_radians();
                        0.8 * Vec2::new(a.cos(), a.sin())
                    })
                    .collect(),
            )),
            "star" => {
                let inner = 72f32.to_radians().cos() / 36f32.to_radians().cos();
                Box::new(polygon(
                    (0..10)
                        .map(|i| {
                            let a = std::f32::consts::PI * i as f32 / 5.0;
                            (if i % 2 == 1 { 1.0 } else { inner }) * Vec2::new(a.cos(), a.sin())
                        })
                        .collect(),
                ))
            }
            _ => return None,
        };
        let n = BUILTIN_RESOLUTION;
        let centre = |k: usize| -1.0 + 2.0 * (k as f32 + 0.5) / n as f32;
        // The drawing's rows, from its top: an image, flipped as any aperture image is.
        let drawing: Vec<f32> = (0..n)
            .flat_map(|j| (0..n).map(move |i| (i, j)))
            .map(|(i, j)| shape(Vec2::new(centre(i), centre(j))))
            .collect();
        Aperture::from_image(n, n, &drawing).ok()
    }

    /// An aperture from an image's values (`width × height`, rows from the top, one value per
    /// pixel: pbrt averages R, G and B). Fails on an empty, negative or all-black image.
    pub fn from_image(width: usize, height: usize, rows_from_top: &[f32]) -> Result<Aperture, String> {
        if width == 0 || height == 0 || rows_from_top.len() != width * height {
            return Err(format!("a {width}×{height} aperture image needs {} values", width * height));
        }
        if rows_from_top.iter().any(|v| !(v.is_finite() && *v >= 0.0)) {
            return Err("the aperture image has a negative or non-finite value".into());
        }
        let values = rows_from_top.chunks(width).rev().flatten().copied().collect();
        Aperture::scaled(width, height, values).ok_or_else(|| "the aperture image is black".into())
    }

    /// The weights scaled to average π/4, the round stop's share of its square.
    fn scaled(width: usize, height: usize, mut values: Vec<f32>) -> Option<Aperture> {
        let mean = values.iter().map(|&v| v as f64).sum::<f64>() / values.len() as f64;
        if !(mean > 0.0) {
            return None;
        }
        let scale = (std::f64::consts::FRAC_PI_4 / mean) as f32;
        values.iter_mut().for_each(|v| *v *= scale);
        Some(Aperture { width, height, values })
    }

    /// The weight at `uv` ∈ [0, 1]² of the stop's square (pbrt's `BilerpChannel` with black
    /// beyond the edges).
    fn weight(&self, uv: Vec2) -> f32 {
        let (x, y) = (uv.x * self.width as f32 - 0.5, uv.y * self.height as f32 - 0.5);
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let at = |i: f32, j: f32| {
            let inside = i >= 0.0 && j >= 0.0 && (i as usize) < self.width && (j as usize) < self.height;
            if inside {
                self.values[j as usize * self.width + i as usize]
            } else {
                0.0
            }
        };
        (1.0 - fy) * ((1.0 - fx) * at(x0, y0) + fx * at(x0 + 1.0, y0))
            + fy * ((1.0 - fx) * at(x0, y0 + 1.0) + fx * at(x0 + 1.0, y0 + 1.0))
    }
}

/// Whether `p` lies inside the polygon of `corners` (non-zero winding number).
fn inside_polygon(corners: &[Vec2], p: Vec2) -> bool {
    let mut winding = 0i32;
    for (k, &a) in corners.iter().enumerate() {
        let b = corners[(k + 1) % corners.len()];
        let side = (p.x - a.x) * (b.y - a.y) - (p.y - a.y) * (b.x - a.x);
        if a.y <= p.y {
            if b.y > p.y && side > 0.0 {
                winding += 1;
            }
        } else if b.y <= p.y && side < 0.0 {
            winding -= 1;
        }
    }
    winding != 0
}

/// A lens system focused for a film of a given diagonal.
#[derive(Clone, Debug, PartialEq)]
pub struct LensSystem {
    elements: Vec<LensElement>,
    film_diagonal: f32,
    /// The stop's shape, where it is not round.
    aperture: Option<Arc<Aperture>>,
    /// Bounds of the exit pupil on the rear element's plane for film points at radii
    /// [i, i + 1) · diagonal / 128, as seen from a point on the +x axis: (min, max).
    exit_pupils: Vec<(Vec2, Vec2)>,
}

/// Film rings with their own exit pupil bounds (pbrt's 64).
const PUPIL_RINGS: usize = 64;
/// Samples per ring that search for its exit pupil (pbrt takes 2^20; the bounds grow by two
/// sample spacings, so fewer only widen them).
const PUPIL_SAMPLES: u64 = 1 << 16;

impl LensSystem {
    /// The system of `rows` (curvature radius, thickness, η, aperture diameter per interface,
    /// in mm, as pbrt's lens files give them) with the stop opened to `aperture_diameter` mm
    /// (at most the stop's own diameter: a larger one is clamped, with a warning), focused at
    /// `focus_distance` metres for a film of diagonal `film_diagonal` metres, its stop shaped
    /// by `aperture` where one is given. Fails on a system that no ray crosses or that
    /// cannot focus that near.
    pub fn new(
        rows: &[[f32; 4]],
        aperture_diameter: f32,
        focus_distance: f32,
        film_diagonal: f32,
        aperture: Option<Arc<Aperture>>,
    ) -> Result<(LensSystem, Vec<String>), String> {
        if rows.is_empty() {
            return Err("the lens system has no elements".into());
        }
        if rows.iter().flatten().any(|v| !v.is_finite()) {
            return Err("the lens system has a value that is not a finite number".into());
        }
        if !(film_diagonal > 0.0 && film_diagonal.is_finite()) {
            return Err(format!("the film diagonal {film_diagonal} m must be positive"));
        }
        if !(focus_distance > 0.0 && focus_distance.is_finite()) {
            return Err(format!("the focus distance {focus_distance} must be positive"));
        }
        let mut warnings = Vec::new();
        let mut elements = Vec::with_capacity(rows.len());
        for &[radius, thickness, eta, diameter] in rows {
            let mut diameter = diameter / 1000.0;
            if radius == 0.0 {
                let wanted = aperture_diameter / 1000.0;
                if wanted > diameter {
                    warnings.push(format!(
                        "aperture diameter {aperture_diameter} mm is larger than the stop's {} mm; clamped to it",
                        diameter * 1000.0
                    ));
                } else {
                    diameter = wanted;
                }
            }
            if !(diameter > 0.0) || thickness < 0.0 || eta < 0.0 {
                return Err(format!(
                    "lens element ({radius} {thickness} {eta} {}) needs a positive aperture and non-negative thickness and index",
                    diameter * 1000.0
                ));
            }
            elements.push(LensElement {
                curvature_radius: radius / 1000.0,
                thickness: thickness / 1000.0,
                eta,
                aperture_radius: diameter / 2.0,
            });
        }
        let mut lens = LensSystem { elements, film_diagonal, aperture, exit_pupils: Vec::new() };
        let film_distance = lens.focus_thick_lens(focus_distance)?;
        lens.elements.last_mut().expect("not empty").thickness = film_distance;
        use rayon::prelude::*;
        let half = film_diagonal / 2.0;
        lens.exit_pupils = (0..PUPIL_RINGS)
            .into_par_iter()
            .map(|i| {
                let ring = |k: usize| k as f32 / PUPIL_RINGS as f32 * half;
                lens.bound_exit_pupil(ring(i), ring(i + 1))
            })
            .collect();
        Ok((lens, warnings))
    }

    /// The film's diagonal in metres.
    pub fn film_diagonal(&self) -> f32 {
        self.film_diagonal
    }

    /// The elements, front to rear, with the rear one's distance to the film as focused.
    pub fn elements(&self) -> &[LensElement] {
        &self.elements
    }

    /// Distance from the film to the rear interface.
    fn rear_z(&self) -> f32 {
        self.elements.last().expect("not empty").thickness
    }

    /// Distance from the film to the front interface.
    fn front_z(&self) -> f32 {
        self.elements.iter().map(|e| e.thickness).sum()
    }

    fn rear_radius(&self) -> f32 {
        self.elements.last().expect("not empty").aperture_radius
    }

    /// The ray leaving the front element (origin, unnormalised direction, in camera space)
    /// of the ray from `o` along `d` on the film side, and the weight a shaped stop gives it
    /// (1 for a round one); `None` where an element's rim or the stop blocks it or it
    /// reflects totally.
    pub fn trace_from_film(&self, o: Vec3, d: Vec3) -> Option<(Vec3, Vec3, f32)> {
        self.trace_through(o, d, self.aperture.as_deref().map_or(Stop::Round, Stop::Shaped))
    }

    /// [`trace_from_film`](Self::trace_from_film) with the stop taken as `stop`.
    fn trace_through(&self, o: Vec3, d: Vec3, stop: Stop) -> Option<(Vec3, Vec3, f32)> {
        // Lens space: camera space mirrored in z, the elements at negative z.
        let (mut o, mut d) = (Vec3::new(o.x, o.y, -o.z), Vec3::new(d.x, d.y, -d.z));
        let (mut z, mut weight) = (0.0, 1.0);
        for (i, e) in self.elements.iter().enumerate().rev() {
            z -= e.thickness;
            let (p, n) = match stop {
                // A shaped stop is its square, which the circle around it holds, weighted by
                // the shape; `AroundSquare` passes the whole circle.
                Stop::Shaped(_) | Stop::AroundSquare if e.curvature_radius == 0.0 => {
                    let around = LensElement { aperture_radius: e.aperture_radius * std::f32::consts::SQRT_2, ..*e };
                    let (p, n) = interface_hit(&around, z, o, d)?;
                    if let Stop::Shaped(shape) = stop {
                        let r = e.aperture_radius;
                        weight = shape.weight(Vec2::new((p.x / r + 1.0) / 2.0, (p.y / r + 1.0) / 2.0));
                        if !(weight > 0.0) {
                            return None;
                        }
                    }
                    (p, n)
                }
                _ => interface_hit(e, z, o, d)?,
            };
            o = p;
            if let Some(n) = n {
                let eta_i = air_if_zero(e.eta);
                let eta_t = if i > 0 { air_if_zero(self.elements[i - 1].eta) } else { 1.0 };
                d = refract(-d.normalize(), n, eta_t / eta_i)?.0;
            }
        }
        Some((Vec3::new(o.x, o.y, -o.z), Vec3::new(d.x, d.y, -d.z), weight))
    }

    /// The ray reaching the film side of the rear element of the ray from `o` along `d` in
    /// front of the lens (camera space), or `None` where it is blocked.
    fn trace_from_scene(&self, o: Vec3, d: Vec3) -> Option<(Vec3, Vec3)> {
        let (mut o, mut d) = (Vec3::new(o.x, o.y, -o.z), Vec3::new(d.x, d.y, -d.z));
        let mut z = -self.front_z();
        for (i, e) in self.elements.iter().enumerate() {
            let (p, n) = interface_hit(e, z, o, d)?;
            o = p;
            if let Some(n) = n {
                let eta_i = if i > 0 { air_if_zero(self.elements[i - 1].eta) } else { 1.0 };
                d = refract(-d.normalize(), n, air_if_zero(e.eta) / eta_i)?.0;
            }
            z += e.thickness;
        }
        Some((Vec3::new(o.x, o.y, -o.z), Vec3::new(d.x, d.y, -d.z)))
    }

    /// The principal plane and focal point (as pbrt's `ComputeCardinalPoints` gives them) on
    /// the film side, [0], and the scene side, [1], from rays parallel to the axis at a small
    /// height (pbrt's thick-lens approximation).
    fn thick_lens(&self) -> Result<([f32; 2], [f32; 2]), String> {
        let x = 0.001 * self.film_diagonal;
        let cardinal = |o_in: Vec3, (o, d): (Vec3, Vec3)| {
            let tf = -o.x / d.x;
            let tp = (o_in.x - o.x) / d.x;
            (-(o + d * tp).z, -(o + d * tf).z)
        };
        let blocked = || "no ray parallel to the axis crosses the lens system (is the stop closed?)".to_string();
        let from_scene = Vec3::new(x, 0.0, self.front_z() + 1.0);
        let film_side = self.trace_from_scene(from_scene, Vec3::new(0.0, 0.0, -1.0)).ok_or_else(blocked)?;
        let (p0, f0) = cardinal(from_scene, film_side);
        let from_film = Vec3::new(x, 0.0, self.rear_z() - 1.0);
        let (o, d, _) = self.trace_from_film(from_film, Vec3::Z).ok_or_else(blocked)?;
        let (p1, f1) = cardinal(from_film, (o, d));
        Ok(([p0, p1], [f0, f1]))
    }

    /// The rear element's distance to the film that focuses the plane `focus_distance` in
    /// front of the film (pbrt's `FocusThickLens`: the thick-lens equation solved for the
    /// lens's shift).
    fn focus_thick_lens(&self, focus_distance: f32) -> Result<f32, String> {
        let (pz, fz) = self.thick_lens()?;
        let f = fz[0] - pz[0];
        let z = -focus_distance;
        let c = (pz[1] - z - pz[0]) * (pz[1] - z - 4.0 * f - pz[0]);
        if !(c > 0.0) {
            return Err(format!("the lens system cannot focus as near as {focus_distance}"));
        }
        let delta = (pz[1] - z + pz[0] - c.sqrt()) / 2.0;
        Ok(self.rear_z() + delta)
    }

    /// Bounds of the points of the rear element's plane through which rays from the film
    /// segment x ∈ [x0, x1] (y = 0) cross the whole system, grown by two sample spacings.
    /// Turned to another film point's angle they bound its pupil only for a system symmetric
    /// about the axis, so a shaped stop is replaced here by the circle around its square:
    /// pbrt-v4 searches with the shape itself and so cuts off the parts of the stop that the
    /// turned bounds miss (7% of the light of its `square` at the film's centre).
    fn bound_exit_pupil(&self, x0: f32, x1: f32) -> (Vec2, Vec2) {
        let stop = if self.aperture.is_some() { Stop::AroundSquare } else { Stop::Round };
        let r = 1.5 * self.rear_radius();
        let (mut lo, mut hi) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
        let rear = self.rear_z();
        for i in 0..PUPIL_SAMPLES {
            let film = Vec3::new(x0 + (x1 - x0) * ((i as f32 + 0.5) / PUPIL_SAMPLES as f32), 0.0, 0.0);
            let p = Vec2::new(-r + 2.0 * r * radical_inverse(2, i), -r + 2.0 * r * radical_inverse(3, i));
            let inside = p.cmpge(lo).all() && p.cmple(hi).all();
            if !inside && self.trace_through(film, p.extend(rear) - film, stop).is_some() {
                (lo, hi) = (lo.min(p), hi.max(p));
            }
        }
        if !(lo.x <= hi.x) {
            return (Vec2::ZERO, Vec2::ZERO);
        }
        let grow = 2.0 * (2.0 * r * std::f32::consts::SQRT_2) / (PUPIL_SAMPLES as f32).sqrt();
        (lo - Vec2::splat(grow), hi + Vec2::splat(grow))
    }

    /// The ray from film point `film` (camera space, z = 0) through the exit pupil sample `u`:
    /// origin and unit direction leaving the front element, and its weight; `None` where the
    /// system blocks it.
    pub fn sample_ray(&self, film: Vec2, u: Vec2) -> Option<(Vec3, Vec3, f32)> {
        let r = film.length();
        let ring = ((r / (self.film_diagonal / 2.0)) * PUPIL_RINGS as f32) as usize;
        let (lo, hi) = self.exit_pupils[ring.min(PUPIL_RINGS - 1)];
        let area = (hi.x - lo.x) * (hi.y - lo.y);
        if !(area > 0.0) {
            return None;
        }
        let p = lo + (hi - lo) * u;
        // The bounds were found along +x: turn the sample to the film point's angle.
        let (sin, cos) = if r > 0.0 { (film.y / r, film.x / r) } else { (0.0, 1.0) };
        let pupil = Vec3::new(cos * p.x - sin * p.y, sin * p.x + cos * p.y, self.rear_z());
        let o = film.extend(0.0);
        let d = pupil - o;
        let (o_out, d_out, stop) = self.trace_from_film(o, d)?;
        let cos_theta = d.normalize().z;
        let weight = stop * cos_theta.powi(4) * area / (self.rear_z() * self.rear_z());
        Some((o_out, d_out.normalize(), weight))
    }
}

/// How [`LensSystem::trace_through`] treats the aperture stop.
#[derive(Clone, Copy)]
enum Stop<'a> {
    /// Its circle.
    Round,
    /// Its square, weighted by the shape.
    Shaped(&'a Aperture),
    /// The circle around its square, which holds any shape.
    AroundSquare,
}

fn air_if_zero(eta: f32) -> f32 {
    if eta == 0.0 {
        1.0
    } else {
        eta
    }
}

/// Where the ray (lens space) meets interface `e` whose vertex is at `z`, and the interface's
/// normal facing the ray's origin (`None` for the stop); `None` when it misses or passes
/// beyond the rim.
fn interface_hit(e: &LensElement, z: f32, o: Vec3, d: Vec3) -> Option<(Vec3, Option<Vec3>)> {
    let (t, n) = if e.curvature_radius == 0.0 {
        let t = (z - o.z) / d.z;
        if !(t >= 0.0) {
            return None;
        }
        (t, None)
    } else {
        let (t, n) = sphere_hit(e.curvature_radius, z + e.curvature_radius, o, d)?;
        (t, Some(n))
    };
    let p = o + d * t;
    (p.x * p.x + p.y * p.y <= e.aperture_radius * e.aperture_radius).then_some((p, n))
}

/// The ray's hit (lens space) with the sphere of signed `radius` centred at `z_center` on the
/// axis: the nearer root for a ray toward +z on a convex-forward surface, the farther
/// otherwise (pbrt's `IntersectSphericalElement`), in f64; with the normal facing −d.
fn sphere_hit(radius: f32, z_center: f32, o: Vec3, d: Vec3) -> Option<(f32, Vec3)> {
    let oc = (o - Vec3::new(0.0, 0.0, z_center)).as_dvec3();
    let dd = d.as_dvec3();
    let a = dd.length_squared();
    let b = 2.0 * dd.dot(oc);
    let c = oc.length_squared() - (radius as f64) * (radius as f64);
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return None;
    }
    let q = if b < 0.0 { -0.5 * (b - disc.sqrt()) } else { -0.5 * (b + disc.sqrt()) };
    let (t0, t1) = (q / a, c / q);
    let (near, far) = if t0 <= t1 { (t0, t1) } else { (t1, t0) };
    let t = if (d.z > 0.0) ^ (radius < 0.0) { near } else { far };
    if !(t >= 0.0) {
        return None;
    }
    let n = (oc + dd * t).as_vec3().normalize();
    Some((t as f32, if n.dot(d) > 0.0 { -n } else { n }))
}

/// The radical inverse of `i` in `base` (van der Corput), the Halton points pbrt searches
/// exit pupils with.
fn radical_inverse(base: u64, mut i: u64) -> f32 {
    let inv = 1.0 / base as f64;
    let (mut r, mut f) = (0.0, inv);
    while i > 0 {
        r += (i % base) as f64 * f;
        i /= base;
        f *= inv;
    }
    r as f32
}

/// Reads a pbrt lens file's text: numbers separated by white space, `#` to the end of a
/// line a comment, four per interface. The error names the first thing that is not a number
/// (with its line) or a count that is not a multiple of four.
pub fn parse_lens_file(text: &str) -> Result<Vec<[f32; 4]>, String> {
    let mut values = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("");
        for word in line.split_whitespace() {
            let v: f32 = word.parse().map_err(|_| format!("line {}: \"{word}\" is not a number", n + 1))?;
            values.push(v);
        }
    }
    if values.is_empty() || values.len() % 4 != 0 {
        return Err(format!("{} values; a lens file gives four for each interface", values.len()));
    }
    Ok(values.chunks_exact(4).map(|c| [c[0], c[1], c[2], c[3]]).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A biconvex singlet (R = ±50 mm, 6 mm thick, η 1.5, 20 mm across) with a 16 mm stop
    /// 2 mm behind it, focal length about 51 mm.
    fn singlet() -> Vec<[f32; 4]> {
        vec![[50.0, 6.0, 1.5, 20.0], [-50.0, 2.0, 1.0, 20.0], [0.0, 40.0, 0.0, 16.0]]
    }

    fn lens(focus: f32) -> LensSystem {
        LensSystem::new(&singlet(), 16.0, focus, 0.035, None).unwrap().0
    }

    /// The built-in diaphragms as pbrt draws them, y running down the stop: the pentagon's top
    /// corner (drawing (0, 0.8)) lies toward lens-space −y, its flat bottom edge toward +y; the
    /// star's point at drawing angle 180° toward −x, an inner corner toward +x. Each averages
    /// π/4 over the square; an image's top row is the stop's +y edge.
    #[test]
    fn aperture_shapes_face_as_pbrt_draws_them() {
        let at = |a: &Aperture, x: f32, y: f32| a.weight(Vec2::new((x + 1.0) / 2.0, (y + 1.0) / 2.0));
        let pentagon = Aperture::builtin("pentagon").unwrap();
        assert!(at(&pentagon, 0.0, -0.75) > 0.0 && at(&pentagon, 0.0, 0.7) == 0.0);
        assert!(at(&pentagon, 0.0, 0.6) > 0.0 && at(&pentagon, 0.0, -0.82) == 0.0);
        let star = Aperture::builtin("star").unwrap();
        assert!(at(&star, -0.9, 0.0) > 0.0 && at(&star, 0.9, 0.0) == 0.0 && at(&star, 0.3, 0.0) > 0.0);
        let square = Aperture::builtin("square").unwrap();
        assert!(at(&square, 0.45, -0.45) > 0.0 && at(&square, 0.55, 0.0) == 0.0 && at(&square, 0.0, 0.6) == 0.0);
        for name in ["gaussian", "square", "pentagon", "star"] {
            let a = Aperture::builtin(name).unwrap();
            let mean = a.values.iter().map(|&v| v as f64).sum::<f64>() / a.values.len() as f64;
            assert!((mean - std::f64::consts::FRAC_PI_4).abs() < 1e-5, "{name}: {mean}");
        }
        assert!(Aperture::builtin("hexagon").is_none());
        let mut image = vec![0.0; 4 * 4];
        image[1] = 1.0; // top row
        let top = Aperture::from_image(4, 4, &image).unwrap();
        assert!(at(&top, -0.25, 0.75) > 0.0 && at(&top, -0.25, -0.75) == 0.0);
        assert!(Aperture::from_image(4, 4, &[0.0; 16]).is_err() && Aperture::from_image(4, 3, &image).is_err());
    }

    #[test]
    fn lens_files_parse_with_comments_and_fail_clearly() {
        let rows = parse_lens_file("# r sep n ap\n35.9 1.2\t1.54 23.7 # front\n0 2.2 0 8.7\n").unwrap();
        assert_eq!(rows, vec![[35.9, 1.2, 1.54, 23.7], [0.0, 2.2, 0.0, 8.7]]);
        assert!(parse_lens_file("1 2 3\n").unwrap_err().contains("3 values"));
        assert!(parse_lens_file("1 2 x 4\n").unwrap_err().contains("line 1"));
        assert!(parse_lens_file("# nothing\n").is_err());
    }

    /// A paraxial ray from the film's centre, where the thick-lens model is exact, leaves the
    /// lens aimed at the axis point `focus` metres in front of the film: the system is in
    /// focus there. Rays nearer the rim cross nearby (the singlet's spherical aberration).
    #[test]
    fn focusing_images_the_focus_plane_on_the_film() {
        for focus in [0.5, 2.0, 10.0] {
            let l = lens(focus);
            let rear = l.rear_z();
            let (o, d, _) = l.trace_from_film(Vec3::ZERO, Vec3::new(1e-4, 0.0, rear)).unwrap();
            let z = o.z - o.x * d.z / d.x;
            assert!((z - focus).abs() < 2e-3 * focus, "focus {focus}: the ray meets the axis at {z}");
        }
    }

    /// Tracing is reversible: the ray that leaves the front element, sent back, reaches the
    /// rear element's film side along the reversed film-side ray.
    #[test]
    fn tracing_from_the_scene_reverses_tracing_from_the_film() {
        let l = lens(3.0);
        let film = Vec3::new(0.004, -0.003, 0.0);
        let d_film = Vec3::new(0.001, 0.002, l.rear_z()) - film;
        let (o, d, _) = l.trace_from_film(film, d_film).unwrap();
        let (o_back, d_back) = l.trace_from_scene(o + d * 0.1, -d).unwrap();
        let expect = film + d_film; // where the film-side ray meets the rear element's plane, near its vertex
        assert!((d_back.normalize() + d_film.normalize()).length() < 1e-4, "{d_back} {d_film}");
        assert!((o_back - expect).truncate().length() < 1e-3, "{o_back} {expect}");
    }

    /// The estimator is unbiased: the mean weight of rays from a film point is the integral
    /// of cos⁴θ / z² over the points of the rear element's plane (here the stop's) through
    /// which rays cross the system. On the axis the whole stop of radius R passes and the
    /// integral is π R² / (z² + R²); off the axis it is taken by a polar midpoint rule over
    /// the stop (the test checks that every node gets through, so that the stop is the whole
    /// pupil). The Monte Carlo mean of 2^16 samples is held to 4 of its standard errors.
    #[test]
    fn pupil_sampling_is_unbiased() {
        let l = lens(2.0);
        let (z, stop) = (l.rear_z() as f64, l.rear_radius() as f64);
        for film in [Vec2::ZERO, Vec2::new(0.007, 0.004)] {
            let o = film.extend(0.0);
            let integral = if film == Vec2::ZERO {
                std::f64::consts::PI * stop * stop / (z * z + stop * stop)
            } else {
                let (nr, nphi) = (400, 800);
                let mut sum = 0.0;
                for i in 0..nr {
                    let rho = (i as f64 + 0.5) / nr as f64 * stop;
                    for j in 0..nphi {
                        let phi = (j as f64 + 0.5) / nphi as f64 * std::f64::consts::TAU;
                        let p = Vec3::new((rho * phi.cos()) as f32, (rho * phi.sin()) as f32, z as f32);
                        assert!(l.trace_from_film(o, p - o).is_some(), "the lens rims vignette {p}");
                        let cos = (p - o).as_dvec3().normalize().z;
                        sum += cos.powi(4) / (z * z) * rho;
                    }
                }
                sum * (stop / nr as f64) * (std::f64::consts::TAU / nphi as f64)
            };
            let mut rng = crate::sampler::Pcg32::new(3, 7);
            let n = 1 << 16;
            let (mut sum, mut sum2) = (0.0f64, 0.0f64);
            for _ in 0..n {
                let u = Vec2::new(rng.next_f32(), rng.next_f32());
                let w = l.sample_ray(film, u).map_or(0.0, |s| s.2) as f64;
                sum += w;
                sum2 += w * w;
            }
            let mean = sum / n as f64;
            let se = ((sum2 / n as f64 - mean * mean) / n as f64).sqrt();
            assert!((mean - integral).abs() < 4.0 * se, "film {film}: mean {mean} ± {se}, integral {integral}");
        }
    }
}
