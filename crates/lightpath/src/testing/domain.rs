//! The domains a χ² test bins samples over, and how points map to the 2D parameter rectangle
//! that is divided into cells.

use std::f32::consts::TAU;

use glam::{Vec2, Vec3};

/// Where the samples of a χ² test live.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Domain {
    /// Unit directions, binned in `(cos θ ∈ [-1, 1], φ ∈ [0, 2π))` with `cos θ = w.z` and
    /// `φ = atan2(w.y, w.x)`. Since `dω = d(cos θ) dφ`, equal parameter areas are equal solid
    /// angles, and a cell's expected probability is the integral of the solid-angle pdf over
    /// its parameter rectangle. Samples are [`Vec3`]s.
    Spherical,
    /// Points of the rectangle `[min, max]`, binned on a regular grid; the pdf is per unit area.
    /// Samples are [`Vec2`]s.
    Planar {
        /// Lower corner.
        min: Vec2,
        /// Upper corner.
        max: Vec2,
    },
}

impl Domain {
    /// The parameter rectangle `(lower, upper)` that is divided into cells:
    /// `((-1, 0), (1, 2π))` for [`Domain::Spherical`], the rectangle itself for
    /// [`Domain::Planar`].
    pub fn param_bounds(&self) -> (Vec2, Vec2) {
        match *self {
            Domain::Spherical => (Vec2::new(-1.0, 0.0), Vec2::new(1.0, TAU)),
            Domain::Planar { min, max } => (min, max),
        }
    }

    /// The default number of cells along the two parameter axes: 51 × 101 (`cos θ` × `φ`) for
    /// spherical, 101 × 101 for planar domains. Odd counts put the equator and the rectangle's
    /// centre lines inside cells rather than on their boundaries.
    pub fn default_resolution(&self) -> (usize, usize) {
        match self {
            Domain::Spherical => (51, 101),
            Domain::Planar { .. } => (101, 101),
        }
    }

    /// True for [`Domain::Spherical`].
    pub fn is_spherical(&self) -> bool {
        matches!(self, Domain::Spherical)
    }

    /// Names of the two parameter axes, for reports.
    pub fn axis_names(&self) -> (&'static str, &'static str) {
        match self {
            Domain::Spherical => ("cos_theta", "phi"),
            Domain::Planar { .. } => ("x", "y"),
        }
    }
}

/// A sample point of a [`Domain`]: [`Vec3`] directions for [`Domain::Spherical`], [`Vec2`]
/// points for [`Domain::Planar`].
pub trait DomainPoint: Copy + std::fmt::Debug {
    /// Whether this point type belongs to the spherical domain.
    const SPHERICAL: bool;
    /// The parameter coordinates of the point, or why it is not a valid sample (not finite, not
    /// unit length). Bounds of planar domains are checked by the caller.
    fn to_param(self) -> Result<Vec2, String>;
    /// The point at parameter coordinates `p` (inverse of [`to_param`](Self::to_param)).
    fn from_param(p: Vec2) -> Self;
}

/// Largest accepted deviation of a sampled direction's length from 1.
pub const UNIT_LENGTH_TOLERANCE: f32 = 1e-3;

impl DomainPoint for Vec3 {
    const SPHERICAL: bool = true;

    fn to_param(self) -> Result<Vec2, String> {
        if !self.is_finite() {
            return Err(format!("non-finite direction {self}"));
        }
        let len = self.length();
        if (len - 1.0).abs() > UNIT_LENGTH_TOLERANCE {
            return Err(format!("direction {self} is not unit length (|w| = {len})"));
        }
        let w = self / len;
        let mut phi = w.y.atan2(w.x);
        if phi < 0.0 {
            phi += TAU;
        }
        Ok(Vec2::new(w.z.clamp(-1.0, 1.0), phi))
    }

    fn from_param(p: Vec2) -> Vec3 {
        let c = p.x.clamp(-1.0, 1.0);
        let s = (1.0 - c * c).max(0.0).sqrt();
        let (sp, cp) = p.y.sin_cos();
        Vec3::new(s * cp, s * sp, c)
    }
}

impl DomainPoint for Vec2 {
    const SPHERICAL: bool = false;

    fn to_param(self) -> Result<Vec2, String> {
        if self.is_finite() {
            Ok(self)
        } else {
            Err(format!("non-finite point {self}"))
        }
    }

    fn from_param(p: Vec2) -> Vec2 {
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spherical_round_trip() {
        for &w in &[Vec3::X, Vec3::Y, -Vec3::Y, Vec3::new(0.3, -0.4, 0.5).normalize(), Vec3::Z] {
            let p = w.to_param().unwrap();
            assert!((0.0..=TAU).contains(&p.y) && (-1.0..=1.0).contains(&p.x));
            assert!((Vec3::from_param(p) - w).length() < 1e-6);
        }
        assert!(Vec3::new(1.01, 0.0, 0.0).to_param().is_err());
        assert!(Vec3::new(f32::NAN, 0.0, 1.0).to_param().is_err());
        assert!(Vec2::new(f32::INFINITY, 0.0).to_param().is_err());
    }
}
