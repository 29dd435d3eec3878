//! The sample-dimension layout: which random decision of a camera path takes which dimension
//! of its [`SampleStream`]. Every path draws the same numbers in the same order, used or not,
//! so a decision's dimension depends only on its place in the path, never on what happened
//! before, and no two decisions share one:
//!
//! | dimensions      | draw | decision |
//! |-----------------|------|----------|
//! | 0–1             | 2D   | film position (the pixel filter's importance sample) |
//! | 2–3             | 2D   | lens position (thin-lens cameras) |
//! | 4 + 7b          | 1D   | bounce b: which light next-event estimation samples |
//! | 4 + 7b + 1–2    | 2D   | bounce b: the point or direction on that light |
//! | 4 + 7b + 3      | 1D   | bounce b: Russian roulette |
//! | 4 + 7b + 4      | 1D   | bounce b: the BSDF lobe (mixtures, Fresnel choice, masks) |
//! | 4 + 7b + 5–6    | 2D   | bounce b: the BSDF direction |
//!
//! BSDFs made of several lobes (blend, mask, principled) choose with the one lobe number and
//! rescale it for the nested choice, as pbrt-v4 does, so a bounce never needs more numbers.

use crate::math::Vec2;
use crate::sampler::SampleStream;

/// Dimensions the camera takes before the first bounce.
pub const CAMERA_DIMENSIONS: u32 = 4;
/// Dimensions each bounce takes.
pub const BOUNCE_DIMENSIONS: u32 = 7;

/// The camera's numbers: film then lens.
#[derive(Clone, Copy, Debug)]
pub struct CameraSamples {
    /// Offset of the sample inside the pixel, warped by the pixel filter.
    pub film: Vec2,
    /// Position on the lens.
    pub lens: Vec2,
}

impl CameraSamples {
    /// Draws the camera's dimensions, the first of a stream.
    pub fn draw(s: &mut SampleStream) -> CameraSamples {
        let film = s.next_2d();
        CameraSamples { film, lens: s.next_2d() }
    }
}

/// The random numbers of one bounce, in the order of the table above.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BounceSamples {
    pub light_pick: f32,
    pub light_uv: Vec2,
    pub roulette: f32,
    pub bsdf_lobe: f32,
    pub bsdf_uv: Vec2,
}

impl BounceSamples {
    pub fn draw(s: &mut SampleStream) -> BounceSamples {
        BounceSamples {
            light_pick: s.next_1d(),
            light_uv: s.next_2d(),
            roulette: s.next_1d(),
            bsdf_lobe: s.next_1d(),
            bsdf_uv: s.next_2d(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Sampler;
    use crate::scene::{SamplerDesc, SamplerKind};
    use glam::UVec2;

    /// The draws take exactly the dimensions the table gives them.
    #[test]
    fn draws_take_the_documented_dimensions() {
        let desc = SamplerDesc { kind: SamplerKind::Independent, spp: 1, seed: 0 };
        let mut s = Sampler::new(&desc, UVec2::ONE).stream(UVec2::ZERO, 0);
        CameraSamples::draw(&mut s);
        assert_eq!(s.dimension(), CAMERA_DIMENSIONS);
        for b in 1..4 {
            BounceSamples::draw(&mut s);
            assert_eq!(s.dimension(), CAMERA_DIMENSIONS + b * BOUNCE_DIMENSIONS);
        }
    }
}
