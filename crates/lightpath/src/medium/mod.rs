//! Participating media: absorption σ_a and scattering σ_s per channel, a phase function
//! (Henyey–Greenstein or Rayleigh), and the Beer–Lambert transmittance T(d) = exp(−σ_t·d),
//! σ_t = σ_a + σ_s, along a straight segment through a homogeneous medium. Purely absorbing
//! media are glTF's `KHR_materials_volume` (σ_a = −ln(attenuationColor)/attenuationDistance);
//! scattering ones Mitsuba's `homogeneous` and pbrt's `homogeneous` media. Heterogeneous
//! media scale the coefficients by voxel grids ([`grid`]) or pbrt's procedural cloud
//! ([`cloud`]) and are crossed by tracking.
//!
//! Shapes bound media in one of two ways ([`MediumBoundary`]). glTF's interiors nest
//! ([`MediumStack`]): a ray that leaves a surface to its back (against the geometric normal)
//! enters the shape's interior, one that leaves to the front leaves it, and leaving a liquid
//! inside a glass puts the ray back in the glass. Mitsuba's and pbrt's shapes name the medium
//! on each side instead (an *interface*): crossing one puts the ray in the medium on the side it
//! leaves to, vacuum where none is named, whatever it was in before. Other surfaces do not
//! change the medium a ray is in.

pub mod cloud;
pub mod grid;
mod phase;
pub mod sparse;

pub use phase::{BlendPhase, Phase, TabulatedPhase};

use std::sync::Arc;

use crate::color::Rgb;
use crate::math::Ray;
use crate::sampler::TrackingRng;
use grid::GridDensity;

/// A medium: homogeneous, or with its coefficients scaled by grids.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Medium {
    /// Absorption coefficient per unit scene length, per channel (finite, ≥ 0); at unit
    /// density in a heterogeneous medium.
    pub sigma_a: Rgb,
    /// Scattering coefficient per unit scene length, per channel (finite, ≥ 0); at unit
    /// density in a heterogeneous medium.
    pub sigma_s: Rgb,
    /// How it scatters by angle.
    pub phase: Phase,
    /// The grids of a heterogeneous medium (`None`: homogeneous).
    pub density: Option<Arc<GridDensity>>,
    /// Emitted radiance per unit absorption, per channel: the medium adds σ_a·Le per unit
    /// length (pbrt-v4's `Le`; black for media that do not emit).
    pub emission: Rgb,
}

/// Where a free flight through a medium ends ([`Medium::free_flight`]), with the event's
/// contribution `f` and, per channel, its density were it sampled by that channel's
/// extinction (σ_t·T(d) for a scattering at d, T(end) for reaching the end); `f` and `pdf`
/// go to [`SpectralMis::weight`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FreeFlight {
    /// How far along the segment it scattered, or `None` if it reached the end.
    pub scattered_at: Option<f32>,
    /// σ_s·T(d) for a scattering, T(end) for reaching the end.
    pub f: Rgb,
    /// The event's density per channel.
    pub pdf: Rgb,
}

/// Spectral MIS along a path (Miller, Georgiev and Jarosz 2019; pbrt-v4's `r_u`): every free
/// flight of the path samples its distance by the extinction of one channel, picked once per
/// path, and the path is weighted by the balance heuristic over the three choices, f/avg_c
/// p_c over the whole path. Its weight in a channel is then at most 3× what sampling by that
/// channel alone would give, where dividing by the picked channel's density alone (Mitsuba's
/// `volpath`) gives weights that grow without bound with the number of scatterings in
/// chromatic media. It keeps the three channels' path densities relative to their mean.
#[derive(Clone, Copy, Debug)]
pub struct SpectralMis {
    ratios: Rgb,
    channel: Option<usize>,
}

impl Default for SpectralMis {
    fn default() -> SpectralMis {
        SpectralMis { ratios: Rgb::WHITE, channel: None }
    }
}

impl SpectralMis {
    /// The channel the path's free flights sample by, picked uniformly from `u` the first
    /// time, and `u` with that choice taken out (a fresh uniform number).
    pub fn channel(&mut self, u: f32) -> (usize, f32) {
        match self.channel {
            Some(c) => (c, u),
            None => {
                let c = ((u * 3.0) as usize).min(2);
                self.channel = Some(c);
                (c, (u * 3.0 - c as f32).clamp(0.0, 1.0 - f32::EPSILON))
            }
        }
    }

    /// The factor on the path throughput for a free flight with contribution `f` and
    /// per-channel densities `pdf`: f / avg_c(r_c·pdf_c), r being the path's relative
    /// densities so far, which it then updates.
    pub fn weight(&mut self, f: Rgb, pdf: Rgb) -> Rgb {
        let p = self.ratios * pdf;
        let mean = p.average();
        if mean.is_nan() || mean <= 0.0 {
            return Rgb::BLACK; // an event the picked channel cannot sample
        }
        self.ratios = p / mean;
        f / mean
    }
}

impl Medium {
    /// A homogeneous medium.
    pub const fn homogeneous(sigma_a: Rgb, sigma_s: Rgb, phase: Phase) -> Medium {
        Medium { sigma_a, sigma_s, phase, density: None, emission: Rgb::BLACK }
    }

    /// A medium that only absorbs.
    pub fn absorbing(sigma_a: Rgb) -> Medium {
        Medium { sigma_a, ..Medium::default() }
    }

    /// The medium of glTF's `KHR_materials_volume`: white light turns `color` after
    /// `distance` (σ_a = −ln(color)/distance; an infinite distance absorbs nothing). A black
    /// channel is taken as the smallest positive colour, so that σ_a stays finite (white
    /// turns 10⁻³⁸ after the distance).
    pub fn from_attenuation(color: Rgb, distance: f32) -> Medium {
        let sigma = |c: f32| {
            if distance.is_infinite() || c >= 1.0 {
                0.0
            } else {
                -c.max(f32::MIN_POSITIVE).ln() / distance
            }
        };
        Medium::absorbing(Rgb::new(sigma(color.r), sigma(color.g), sigma(color.b)))
    }

    /// The extinction coefficient σ_t = σ_a + σ_s (at unit density in a heterogeneous medium).
    pub fn sigma_t(&self) -> Rgb {
        self.sigma_a + self.sigma_s
    }

    /// The fraction exp(−σ_t·d) of radiance that survives `distance` (which may be +∞)
    /// inside a homogeneous medium, per channel: 1 where σ_t is 0, whatever the distance.
    pub fn transmittance(&self, distance: f32) -> Rgb {
        let t = |s: f32| if s == 0.0 { 1.0 } else { (-s * distance).exp() };
        let st = self.sigma_t();
        Rgb::new(t(st.r), t(st.g), t(st.b))
    }

    /// True when it neither absorbs nor scatters.
    pub fn is_clear(&self) -> bool {
        self.sigma_t().is_black()
            || self.density.as_ref().is_some_and(|d| d.majorant(self.sigma_a, self.sigma_s) == 0.0)
    }

    /// The radiance a homogeneous medium emits toward the start of a segment of length
    /// `distance` (may be +∞) through it: ∫₀^d σ_a·Le·e^(−σ_t·t) dt = σ_a·Le·(1 − T(d))/σ_t
    /// per channel, exactly.
    pub fn emitted(&self, distance: f32) -> Rgb {
        let (st, tr) = (self.sigma_t(), self.transmittance(distance));
        let e = |a: f32, le: f32, st: f32, tr: f32| if a == 0.0 || le == 0.0 { 0.0 } else { a * le * (1.0 - tr) / st };
        Rgb::new(
            e(self.sigma_a.r, self.emission.r, st.r, tr.r),
            e(self.sigma_a.g, self.emission.g, st.g, tr.g),
            e(self.sigma_a.b, self.emission.b, st.b, tr.b),
        )
    }

    /// The fraction of radiance that survives along `ray` over (0, `t_end`) inside: exact in
    /// a homogeneous medium, estimated without bias by ratio tracking (from `rng`) in a
    /// heterogeneous one.
    pub fn transmittance_along(&self, ray: &Ray, t_end: f32, rng: &mut TrackingRng) -> Rgb {
        match &self.density {
            None => self.transmittance(t_end * ray.d.length()),
            Some(d) => d.transmittance(self.sigma_a, self.sigma_s, ray, t_end, rng.get()),
        }
    }

    /// True when it scatters in some channel: paths then sample where they scatter in it;
    /// through a purely absorbing homogeneous one they are attenuated by its transmittance.
    pub fn scatters(&self) -> bool {
        !self.sigma_s.is_black()
    }

    /// Samples where a flight of length `end` (may be +∞) scatters, by the extinction of
    /// `channel` (a distance from its exponential density; none for a channel that does
    /// not attenuate), from the uniform number `u`.
    pub fn free_flight(&self, channel: usize, u: f32, end: f32) -> FreeFlight {
        let st = self.sigma_t();
        let sigma = st.to_array()[channel];
        let distance = if sigma > 0.0 { -(1.0 - u).ln() / sigma } else { f32::INFINITY };
        if distance < end {
            let tr = self.transmittance(distance);
            FreeFlight { scattered_at: Some(distance), f: self.sigma_s * tr, pdf: st * tr }
        } else {
            let tr = self.transmittance(end);
            FreeFlight { scattered_at: None, f: tr, pdf: tr }
        }
    }
}

/// How a shape bounds media (see the module's description): descriptions name the media
/// themselves (`M` = [`Medium`]), a built scene its table's indices ([`MediumId`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum MediumBoundary<M = Medium> {
    /// It changes no ray's medium.
    #[default]
    None,
    /// glTF: it encloses this medium behind its front faces; interiors nest.
    Interior(M),
    /// Mitsuba and pbrt: the medium behind its front faces and the one in front of them
    /// (`None`: vacuum).
    Interface {
        /// Behind the front faces (Mitsuba's `interior`, pbrt's `inside`).
        inside: Option<M>,
        /// In front of them (Mitsuba's `exterior`, pbrt's `outside`).
        outside: Option<M>,
    },
}

impl<M> MediumBoundary<M> {
    /// The media it names.
    pub fn media(&self) -> impl Iterator<Item = &M> {
        let (a, b) = match self {
            MediumBoundary::None => (None, None),
            MediumBoundary::Interior(m) => (Some(m), None),
            MediumBoundary::Interface { inside, outside } => (inside.as_ref(), outside.as_ref()),
        };
        a.into_iter().chain(b)
    }

    /// The same boundary with each medium replaced by `f` of it.
    pub fn map<N>(self, mut f: impl FnMut(M) -> N) -> MediumBoundary<N> {
        match self {
            MediumBoundary::None => MediumBoundary::None,
            MediumBoundary::Interior(m) => MediumBoundary::Interior(f(m)),
            MediumBoundary::Interface { inside, outside } => {
                MediumBoundary::Interface { inside: inside.map(&mut f), outside: outside.map(f) }
            }
        }
    }
}

/// A medium's index in the scene's table of media: the stack a path carries stays small
/// enough to copy in registers.
pub type MediumId = u32;

/// The boundary id of the medium a camera sits in: no shape's.
pub const CAMERA_BOUNDARY: Boundary = u64::MAX;

/// Interiors a path can be nested in and still track; entering a deeper one is ignored (its
/// absorption is lost, the enclosing one stays in effect).
pub const MAX_NESTING: usize = 4;

/// Identifies the surface bounding an interior: a shape, and for an instanced shape also its
/// instance (each instance's copy bounds its own interior).
pub type Boundary = u64;

/// The interiors a path is inside, innermost last, each with the shape that bounds it:
/// crossing a shape's surface to its back enters its interior, crossing to its front leaves
/// it, whatever other interiors were entered in between.
#[derive(Clone, Copy, Debug, Default)]
pub struct MediumStack {
    shapes: [Boundary; MAX_NESTING],
    media: [MediumId; MAX_NESTING],
    len: usize,
}

/// Stacks are equal when their live entries are (what lies past `len` is stale).
impl PartialEq for MediumStack {
    fn eq(&self, other: &MediumStack) -> bool {
        let n = self.len;
        n == other.len && self.shapes[..n] == other.shapes[..n] && self.media[..n] == other.media[..n]
    }
}

impl MediumStack {
    /// The medium the path travels through: the innermost interior, or none (vacuum).
    pub fn current(&self) -> Option<MediumId> {
        self.len.checked_sub(1).map(|i| self.media[i])
    }

    /// After entering `shape`'s interior `medium` (again, if the path is inside it already,
    /// as after a hit the ray's rounding put on the inside twice: it is moved innermost).
    pub fn enter(self, shape: Boundary, medium: MediumId) -> MediumStack {
        let mut s = self.leave(shape);
        if s.len < MAX_NESTING {
            (s.shapes[s.len], s.media[s.len]) = (shape, medium);
            s.len += 1;
        }
        s
    }

    /// In `medium` only (vacuum for `None`), as after crossing the interface `shape`.
    pub fn only(shape: Boundary, medium: Option<MediumId>) -> MediumStack {
        match medium {
            Some(m) => MediumStack::default().enter(shape, m),
            None => MediumStack::default(),
        }
    }

    /// After leaving `shape`'s interior (nothing changes if the path was not inside it).
    pub fn leave(mut self, shape: Boundary) -> MediumStack {
        if let Some(i) = self.shapes[..self.len].iter().rposition(|&s| s == shape) {
            self.shapes.copy_within(i + 1..self.len, i);
            self.media.copy_within(i + 1..self.len, i);
            self.len -= 1;
        }
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// After the attenuation distance white light has turned the attenuation colour; after
    /// twice the distance its square; a clear channel passes everything even over an infinite
    /// path, an absorbing one nothing.
    #[test]
    fn beer_lambert_reaches_the_attenuation_colour() {
        let color = Rgb::new(0.5, 1.0, 0.1);
        let a = Medium::from_attenuation(color, 2.0);
        let close = |x: Rgb, y: Rgb| (x.r - y.r).abs() < 1e-6 && (x.g - y.g).abs() < 1e-6 && (x.b - y.b).abs() < 1e-6;
        assert!(close(a.transmittance(2.0), color), "{:?}", a.transmittance(2.0));
        assert!(close(a.transmittance(4.0), Rgb::new(0.25, 1.0, 0.01)));
        assert!(close(a.transmittance(0.0), Rgb::WHITE));
        assert_eq!(a.transmittance(f32::INFINITY), Rgb::new(0.0, 1.0, 0.0));
        assert!((a.sigma_a.r - 2f32.ln() / 2.0).abs() < 1e-7 && a.sigma_s.is_black());
        assert!(Medium::from_attenuation(color, f32::INFINITY).is_clear());
        let black = Medium::from_attenuation(Rgb::BLACK, 1.0);
        assert!(black.sigma_a.is_finite() && black.transmittance(1.0).max_component() < 1e-30);
        assert_eq!(black.transmittance(0.0), Rgb::WHITE);
    }

    /// Entering and leaving in any order keeps the innermost entered interior current.
    #[test]
    fn interiors_nest() {
        // Media by their ids in the scene's table.
        let vacuum = MediumStack::default();
        assert_eq!(vacuum.current(), None);
        let glass = vacuum.enter(7, 1);
        let liquid = glass.enter(3, 2);
        assert_eq!(liquid.current(), Some(2));
        assert_eq!(liquid.leave(3).current(), Some(1));
        // Overlapping rather than nested: leaving the outer one first keeps the inner.
        assert_eq!(liquid.leave(7).current(), Some(2));
        assert_eq!(liquid.leave(3).leave(7), vacuum);
        // Leaving a shape never entered (the camera started inside it) changes nothing.
        assert_eq!(glass.leave(9), glass);
        // Entering twice counts once.
        assert_eq!(glass.enter(7, 1).leave(7), vacuum);
        // Beyond the limit the deepest entries are not tracked.
        let deep = (0..6).fold(vacuum, |s, i| s.enter(i, i as MediumId));
        assert_eq!(deep.current(), Some(3));
        // Crossing an interface replaces the whole stack.
        assert_eq!(MediumStack::only(5, Some(4)).current(), Some(4));
        assert_eq!(MediumStack::only(5, None), vacuum);
    }

    /// One free flight with spectral MIS: where it scattered and its throughput factor.
    fn flight(m: &Medium, mis: &mut SpectralMis, u: f32, end: f32) -> (Option<f32>, Rgb) {
        let (channel, u) = mis.channel(u);
        let f = m.free_flight(channel, u, end);
        (f.scattered_at, mis.weight(f.f, f.pdf))
    }

    const MEDIA: [Medium; 3] = [
        Medium::homogeneous(Rgb::new(0.2, 0.5, 0.0), Rgb::new(1.0, 0.1, 2.0), Phase::HenyeyGreenstein { g: 0.3 }),
        Medium::homogeneous(Rgb::splat(0.4), Rgb::splat(0.6), Phase::Rayleigh),
        // A channel that neither absorbs nor scatters, and one that only absorbs.
        Medium::homogeneous(Rgb::new(0.0, 0.7, 0.0), Rgb::new(0.0, 0.0, 1.5), Phase::HenyeyGreenstein { g: -0.5 }),
    ];

    /// T(d) in closed form (1 where σ_t is 0, even for d = ∞).
    fn tr(sigma_t: f64, d: f64) -> f64 {
        if sigma_t == 0.0 {
            1.0
        } else {
            (-sigma_t * d).exp()
        }
    }

    /// A free flight's weights are unbiased per channel, chromatic medium or not: over u
    /// spread evenly on [0, 1), the pass weights average T(end) and the scatter weights times
    /// a test function h(t) = e^(−t/2) average ∫₀^end σ_s T(t) h(t) dt, both in closed form.
    #[test]
    fn free_flight_weights_are_unbiased_per_channel() {
        let n = 600_000;
        for m in &MEDIA {
            for end in [0.3f32, 2.0, f32::INFINITY] {
                let (mut pass, mut scatter) = ([0f64; 3], [0f64; 3]);
                for i in 0..n {
                    let (at, w) = flight(m, &mut SpectralMis::default(), (i as f32 + 0.5) / n as f32, end);
                    let (acc, h) = match at {
                        None => (&mut pass, 1.0),
                        Some(d) => {
                            assert!(d >= 0.0 && d < end);
                            (&mut scatter, (-0.5 * d as f64).exp())
                        }
                    };
                    for (a, w) in acc.iter_mut().zip(w.to_array()) {
                        *a += w as f64 * h / n as f64;
                    }
                }
                let (st, ss) = (m.sigma_t().to_array(), m.sigma_s.to_array());
                for c in 0..3 {
                    let (st, ss) = (st[c] as f64, ss[c] as f64);
                    let k = st + 0.5;
                    let want_scatter = ss / k * (1.0 - (-k * end as f64).exp());
                    let want_pass = tr(st, end as f64);
                    let msg = format!("{m:?} end {end} channel {c}");
                    assert!((pass[c] - want_pass).abs() < 1e-3, "{msg}: pass {} vs {want_pass}", pass[c]);
                    assert!(
                        (scatter[c] - want_scatter).abs() < 1e-3,
                        "{msg}: scatter {} vs {want_scatter}",
                        scatter[c]
                    );
                }
            }
        }
    }

    /// The free flight's distances (channel picked from u, then that channel's exponential)
    /// follow the density its weights divide by, avg_c σ_c·e^(−σ_c·d), with the mass
    /// avg_c e^(−σ_c·end) on reaching the end: χ² over 32 distance bins and the end.
    #[test]
    fn free_flight_distances_follow_their_density() {
        use crate::testing::chi2::chi2_discrete;
        const BINS: usize = 32;
        for (i, m) in MEDIA.iter().enumerate() {
            let end = 2.5f32;
            let st = m.sigma_t().to_array().map(f64::from);
            let survive = |d: f64| st.iter().map(|&s| tr(s, d)).sum::<f64>() / 3.0;
            let width = end as f64 / BINS as f64;
            let mut expected: Vec<f64> =
                (0..BINS).map(|b| survive(b as f64 * width) - survive((b + 1) as f64 * width)).collect();
            expected.push(survive(end as f64));
            let sample = |u: f32| {
                let mut mis = SpectralMis::default();
                let (c, u) = mis.channel(u);
                match m.free_flight(c, u, end).scattered_at {
                    Some(d) => ((d as f64 / width) as usize).min(BINS - 1),
                    None => BINS,
                }
            };
            chi2_discrete(&format!("free flight {i}"), &expected, sample, 1_000_000, MEDIA.len()).assert_passed();
        }
    }

    /// Along a path of two segments (lengths 0.7 and 1.5) the weights stay unbiased with the
    /// channel kept from the first flight: passing both averages T(2.2), passing the first
    /// and scattering in the second averages T(0.7)·∫₀^1.5 σ_s T(t) dt. And passing both has
    /// weight at most 3 in every channel (the path-level balance heuristic's bound), where
    /// the picked channel's density alone would give T_c(2.2)/T_k(2.2), up to e^(2.2·1.5).
    #[test]
    fn spectral_mis_is_unbiased_and_bounded_along_a_path() {
        let n = 2000;
        for m in &MEDIA {
            let (mut pass, mut scatter) = ([0f64; 3], [0f64; 3]);
            for i in 0..n {
                for j in 0..n {
                    let mut mis = SpectralMis::default();
                    let (u0, u1) = ((i as f32 + 0.5) / n as f32, (j as f32 + 0.5) / n as f32);
                    let (first, w0) = flight(m, &mut mis, u0, 0.7);
                    if first.is_some() {
                        continue;
                    }
                    let (second, w1) = flight(m, &mut mis, u1, 1.5);
                    let w = w0 * w1;
                    if second.is_none() {
                        assert!(w.max_component() <= 3.0 * (1.0 + 1e-5), "{m:?}: {w:?}");
                    }
                    let acc = if second.is_some() { &mut scatter } else { &mut pass };
                    for (a, w) in acc.iter_mut().zip(w.to_array()) {
                        *a += w as f64 / (n * n) as f64;
                    }
                }
            }
            let (st, ss) = (m.sigma_t().to_array(), m.sigma_s.to_array());
            for c in 0..3 {
                let (st, ss) = (st[c] as f64, ss[c] as f64);
                let want_pass = tr(st, 2.2);
                let want_scatter = tr(st, 0.7) * if st == 0.0 { 0.0 } else { ss / st * (1.0 - tr(st, 1.5)) };
                assert!((pass[c] - want_pass).abs() < 2e-3, "{m:?} channel {c}: pass {} vs {want_pass}", pass[c]);
                assert!(
                    (scatter[c] - want_scatter).abs() < 2e-3,
                    "{m:?} channel {c}: scatter {} vs {want_scatter}",
                    scatter[c]
                );
            }
        }
    }

    /// Only media with scattering scatter; through the others the path tracer attenuates by
    /// the transmittance instead of sampling flights.
    #[test]
    fn only_media_with_scattering_scatter() {
        assert!(!Medium::absorbing(Rgb::new(0.1, 0.0, 2.0)).scatters());
        assert!(Medium { sigma_s: Rgb::new(0.0, 0.0, 0.1), ..Medium::default() }.scatters());
        assert!(Medium::default().is_clear());
    }
}
