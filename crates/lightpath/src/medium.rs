//! Homogeneous, purely absorbing interiors: the Beer–Lambert law T(d) = exp(−σ_a·d) per
//! channel, with no scattering or emission inside (glTF's `KHR_materials_volume`, whose
//! attenuation coefficient is σ_a = −ln(attenuationColor)/attenuationDistance).
//!
//! A shape may bound one ([`ShapeDesc::interior`](crate::scene::ShapeDesc)): a ray that
//! leaves its surface to the back (against the geometric normal) travels inside it, one that
//! leaves to the front travels outside; other surfaces do not change the medium a ray is in.
//! Interiors nest ([`MediumStack`]): leaving a liquid inside a glass puts the ray back in the
//! glass. Outside every one of them is vacuum.

use crate::color::Rgb;

/// A homogeneous medium that only absorbs.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Absorber {
    /// Absorption coefficient per unit scene length, per channel (finite, ≥ 0).
    pub sigma_a: Rgb,
}

impl Absorber {
    /// The medium of glTF's `KHR_materials_volume`: white light turns `color` after
    /// `distance` (σ_a = −ln(color)/distance; an infinite distance absorbs nothing). A black
    /// channel is taken as the smallest positive colour, so that σ_a stays finite (white
    /// turns 10⁻³⁸ after the distance).
    pub fn from_attenuation(color: Rgb, distance: f32) -> Absorber {
        let sigma = |c: f32| {
            if distance.is_infinite() || c >= 1.0 {
                0.0
            } else {
                -c.max(f32::MIN_POSITIVE).ln() / distance
            }
        };
        Absorber { sigma_a: Rgb::new(sigma(color.r), sigma(color.g), sigma(color.b)) }
    }

    /// The fraction exp(−σ_a·d) of radiance that survives `distance` (which may be +∞)
    /// inside, per channel: 1 where σ_a is 0, whatever the distance.
    pub fn transmittance(&self, distance: f32) -> Rgb {
        let t = |s: f32| if s == 0.0 { 1.0 } else { (-s * distance).exp() };
        Rgb::new(t(self.sigma_a.r), t(self.sigma_a.g), t(self.sigma_a.b))
    }

    /// True when it absorbs nothing.
    pub fn is_clear(&self) -> bool {
        self.sigma_a.is_black()
    }
}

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
    media: [Absorber; MAX_NESTING],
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
    pub fn current(&self) -> Option<Absorber> {
        self.len.checked_sub(1).map(|i| self.media[i])
    }

    /// After entering `shape`'s interior `medium` (again, if the path is inside it already,
    /// as after a hit the ray's rounding put on the inside twice: it is moved innermost).
    pub fn enter(self, shape: Boundary, medium: Absorber) -> MediumStack {
        let mut s = self.leave(shape);
        if s.len < MAX_NESTING {
            (s.shapes[s.len], s.media[s.len]) = (shape, medium);
            s.len += 1;
        }
        s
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
        let a = Absorber::from_attenuation(color, 2.0);
        let close = |x: Rgb, y: Rgb| (x.r - y.r).abs() < 1e-6 && (x.g - y.g).abs() < 1e-6 && (x.b - y.b).abs() < 1e-6;
        assert!(close(a.transmittance(2.0), color), "{:?}", a.transmittance(2.0));
        assert!(close(a.transmittance(4.0), Rgb::new(0.25, 1.0, 0.01)));
        assert!(close(a.transmittance(0.0), Rgb::WHITE));
        assert_eq!(a.transmittance(f32::INFINITY), Rgb::new(0.0, 1.0, 0.0));
        assert!((a.sigma_a.r - 2f32.ln() / 2.0).abs() < 1e-7);
        assert!(Absorber::from_attenuation(color, f32::INFINITY).is_clear());
        let black = Absorber::from_attenuation(Rgb::BLACK, 1.0);
        assert!(black.sigma_a.is_finite() && black.transmittance(1.0).max_component() < 1e-30);
        assert_eq!(black.transmittance(0.0), Rgb::WHITE);
    }

    /// Entering and leaving in any order keeps the innermost entered interior current.
    #[test]
    fn interiors_nest() {
        let m = |s: f32| Absorber { sigma_a: Rgb::splat(s) };
        let vacuum = MediumStack::default();
        assert_eq!(vacuum.current(), None);
        let glass = vacuum.enter(7, m(1.0));
        let liquid = glass.enter(3, m(2.0));
        assert_eq!(liquid.current(), Some(m(2.0)));
        assert_eq!(liquid.leave(3).current(), Some(m(1.0)));
        // Overlapping rather than nested: leaving the outer one first keeps the inner.
        assert_eq!(liquid.leave(7).current(), Some(m(2.0)));
        assert_eq!(liquid.leave(3).leave(7), vacuum);
        // Leaving a shape never entered (the camera started inside it) changes nothing.
        assert_eq!(glass.leave(9), glass);
        // Entering twice counts once.
        assert_eq!(glass.enter(7, m(1.0)).leave(7), vacuum);
        // Beyond the limit the deepest entries are not tracked.
        let deep = (0..6).fold(vacuum, |s, i| s.enter(i, m(i as f32)));
        assert_eq!(deep.current(), Some(m(3.0)));
    }
}
