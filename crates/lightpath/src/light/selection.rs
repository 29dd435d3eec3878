//! How next-event estimation picks a light: from a fixed table (uniform, or by power), or for
//! the shading point from the light BVH, down to one triangle of an area light.

use super::{AreaLight, Light, LightBounds, LightBvh, LightQuery, LightSample, Unit};
use crate::math::{Vec2, Vec3};
use crate::sampling::AliasTable;
use crate::scene::LightSampler;

/// A light chosen for a shading point, and the probability of the choice.
#[derive(Clone, Copy, Debug)]
pub struct LightChoice<'a> {
    /// The light's index in the scene.
    pub id: u32,
    /// The light.
    pub light: &'a Light,
    /// The triangle of an area light the choice is confined to (the light BVH's), or `None`:
    /// the whole light, which samples its own points.
    pub triangle: Option<u32>,
    /// Probability of this choice.
    pub pmf: f32,
}

impl LightChoice<'_> {
    /// A direction toward the chosen light (or triangle) from `p`: [`Light::sample_li`]'s.
    pub fn sample_li(&self, p: Vec3, u: Vec2, coverage: super::Coverage) -> Option<LightSample> {
        match (self.light, self.triangle) {
            (Light::Area(l), Some(t)) => l.sample_li_on(t, p, u),
            _ => self.light.sample_li(p, u, coverage),
        }
    }
}

/// The light-selection rule of a scene with its precomputed tables.
#[derive(Clone, Debug)]
pub enum LightSelection {
    /// One probability per light, whatever the shading point.
    Table(AliasTable),
    /// The light BVH over units: each area light's triangles, every other light one unit.
    Bvh {
        /// The tree over the units.
        bvh: LightBvh,
        /// Per light, its first unit (an area light's triangle `t` is unit `first + t`).
        first_unit: Vec<u32>,
        /// Per unit, its light and triangle (`u32::MAX` for a light that is not an area light).
        units: Vec<(u32, u32)>,
    },
}

impl LightSelection {
    /// The selection `rule` asks for over `lights`; `None` when no light can be picked.
    pub fn new(lights: &[Light], rule: LightSampler) -> Option<LightSelection> {
        let weights: Vec<f32> = match rule {
            LightSampler::Power => lights.iter().map(Light::power).collect(),
            LightSampler::Uniform => vec![1.0; lights.len()],
            LightSampler::Bvh => return LightSelection::bvh(lights),
        };
        AliasTable::new(&weights).map(LightSelection::Table)
    }

    fn bvh(lights: &[Light]) -> Option<LightSelection> {
        let (mut bounds, mut first_unit, mut units) = (Vec::new(), Vec::new(), Vec::new());
        for (id, light) in lights.iter().enumerate() {
            first_unit.push(units.len() as u32);
            let power = light.power();
            let omni = |p: Vec3| Unit::Finite(LightBounds::point(p, power, Vec3::Z, std::f32::consts::PI));
            let whole = match light {
                Light::Area(l) => {
                    for (t, b) in l.triangle_bounds().into_iter().enumerate() {
                        bounds.push(b.map_or(Unit::Dark, Unit::Finite));
                        units.push((id as u32, t as u32));
                    }
                    continue;
                }
                Light::Point(l) => omni(l.position()),
                // Bounded as a point emitting everywhere: a frustum's cone would be tighter.
                Light::Projector(l) => omni(l.position()),
                Light::Spot(l) => Unit::Finite(l.light_bounds()),
                Light::Constant(_) | Light::Envmap(_) | Light::EqualAreaEnvmap(_) | Light::Directional(_) => {
                    Unit::Infinite
                }
            };
            bounds.push(if power > 0.0 { whole } else { Unit::Dark });
            units.push((id as u32, u32::MAX));
        }
        if !bounds.iter().any(|u| matches!(u, Unit::Finite(_) | Unit::Infinite)) {
            return None;
        }
        Some(LightSelection::Bvh { bvh: LightBvh::new(&bounds), first_unit, units })
    }

    /// How many lights (for the BVH: units) there are to choose from.
    pub fn choices(&self) -> usize {
        match self {
            LightSelection::Table(t) => t.len(),
            LightSelection::Bvh { units, .. } => units.len(),
        }
    }

    /// Picks a light for `q` with `u ∈ [0, 1)`.
    #[inline]
    pub fn sample<'a>(&self, lights: &'a [Light], q: &LightQuery, u: f32) -> Option<LightChoice<'a>> {
        match self {
            LightSelection::Table(t) => {
                let (i, pmf, _) = t.sample(u);
                Some(LightChoice { id: i as u32, light: &lights[i], triangle: None, pmf })
            }
            LightSelection::Bvh { bvh, units, .. } => {
                let (unit, pmf) = bvh.sample(q, u)?;
                let (id, t) = units[unit as usize];
                Some(LightChoice { id, light: &lights[id as usize], triangle: (t != u32::MAX).then_some(t), pmf })
            }
        }
    }

    /// The probability that [`LightSelection::sample`] picks light `id` for `q`, a light
    /// other than an area light.
    pub fn pmf(&self, q: &LightQuery, id: u32) -> f32 {
        match self {
            LightSelection::Table(t) => t.pmf(id as usize),
            LightSelection::Bvh { bvh, first_unit, .. } => bvh.pmf(q, first_unit[id as usize]),
        }
    }

    /// The probability density with which light sampling for `q` reaches the point `hit_p`
    /// (normal `n`) of triangle `triangle` of area light `id`: selection times the light's
    /// solid-angle pdf, whichever way the rule splits them.
    pub fn area_pdf(&self, q: &LightQuery, id: u32, light: &AreaLight, triangle: u32, hit_p: Vec3, n: Vec3) -> f32 {
        match self {
            LightSelection::Table(t) => t.pmf(id as usize) * light.pdf_li(q.p, hit_p, n),
            LightSelection::Bvh { bvh, first_unit, .. } => {
                let pmf = bvh.pmf(q, first_unit[id as usize] + triangle);
                if pmf == 0.0 {
                    return 0.0;
                }
                pmf * light.pdf_li_on(triangle, q.p, hit_p, n)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::light::{AreaLight, Coverage, SurfaceUv};
    use crate::sampler::Pcg32;
    use crate::texture::Texture;

    /// Next-event estimates of the irradiance from a quad light (two triangles) agree between
    /// the table and the BVH, within 4 standard errors of their difference (independent
    /// streams, the errors from the samples' own spread).
    #[test]
    fn irradiance_estimates_agree() {
        let (a, b, c, d) = (
            Vec3::new(-1.0, 2.0, -0.5),
            Vec3::new(1.0, 2.0, -0.5),
            Vec3::new(1.0, 2.0, 0.5),
            Vec3::new(-1.0, 2.0, 0.5),
        );
        let tris = vec![[a, b, c], [a, c, d]];
        let light = AreaLight::new(tris, Texture::value(1.0), SurfaceUv::Barycentric, false).unwrap();
        let lights = vec![Light::Area(light)];
        for (p, n) in
            [(Vec3::new(0.3, 0.0, 0.1), Vec3::Y), (Vec3::new(2.0, 0.5, 1.0), Vec3::new(-0.5, 1.0, 0.0).normalize())]
        {
            let q = LightQuery { p, n };
            let mut est = Vec::new();
            for (stream, rule) in [LightSampler::Power, LightSampler::Bvh].into_iter().enumerate() {
                let sel = LightSelection::new(&lights, rule).unwrap();
                let mut rng = Pcg32::new(1, 2 + stream as u64);
                let (mut sum, mut sum_sq) = (0.0f64, 0.0f64);
                let n_samples = 400_000;
                for _ in 0..n_samples {
                    let choice = sel.sample(&lights, &q, rng.next_f32());
                    let u = Vec2::new(rng.next_f32(), rng.next_f32());
                    if let Some((choice, ls)) = choice.and_then(|c| Some((c, c.sample_li(p, u, Coverage::Complete)?))) {
                        let x = (ls.radiance.r * ls.wi.dot(n).max(0.0) / (choice.pmf * ls.pdf)) as f64;
                        sum += x;
                        sum_sq += x * x;
                    }
                }
                // The mean and the variance of the mean.
                let (count, mean) = (n_samples as f64, sum / n_samples as f64);
                est.push((mean, (sum_sq / count - mean * mean) / (count - 1.0)));
            }
            let ((a, va), (b, vb)) = (est[0], est[1]);
            assert!(a > 0.0, "{p}: no light reached");
            assert!((a - b).abs() < 4.0 * (va + vb).sqrt(), "{p}: {est:?}");
        }
    }
}
