//! The sample-dimension layout: which random decision of a camera path takes which dimension
//! of its [`SampleStream`]. Every path draws the same numbers in the same order, used or not,
//! so a decision's dimension depends only on its place in the path, never on what happened
//! before, and no two decisions share one:
//!
//! | dimensions      | draw | decision |
//! |-----------------|------|----------|
//! | 0–1             | 2D   | film position (the pixel filter's importance sample) |
//! | 2–3             | 2D   | lens position (thin-lens cameras) |
//! | (4)             | 1D   | time in the shutter interval, in scenes where something moves (the bounces' dimensions then start one later) |
//! | 4 + 8b          | 1D   | bounce b: where the segment to it scatters in a medium |
//! | 4 + 8b + 1      | 1D   | bounce b: which light next-event estimation samples |
//! | 4 + 8b + 2–3    | 2D   | bounce b: the point or direction on that light |
//! | 4 + 8b + 4      | 1D   | bounce b: Russian roulette |
//! | 4 + 8b + 5      | 1D   | bounce b: the BSDF lobe (mixtures, Fresnel choice, masks) |
//! | 4 + 8b + 6–7    | 2D   | bounce b: the BSDF (or phase function) direction |
//!
//! A bounce is one trip round the path loop: a vertex at a surface or in a medium, or a
//! mask passed as an index-matched boundary.
//!
//! BSDFs made of several lobes (blend, mask, principled) choose with the one lobe number and
//! rescale it for the nested choice, as pbrt-v4 does, so a bounce never needs more numbers.
//!
//! A decision the path does not make (no lens, a single light, no roulette yet, a BSDF with a
//! single lobe, no scattering medium) has its dimensions skipped rather than drawn: the numbers after it are the
//! same either way ([`SampleStream::skip`]), and the work of computing unused numbers (a
//! fifth of a ZSobol render) is saved.

use crate::math::Vec2;
use crate::sampler::SampleStream;

/// Dimensions the camera takes before the first bounce.
pub const CAMERA_DIMENSIONS: u32 = 4;
/// Dimensions each bounce takes.
pub const BOUNCE_DIMENSIONS: u32 = 8;

/// The camera's numbers: film, lens, then time.
#[derive(Clone, Copy, Debug)]
pub struct CameraSamples {
    /// Offset of the sample inside the pixel, warped by the pixel filter.
    pub film: Vec2,
    /// Position on the lens.
    pub lens: Vec2,
    /// Where in the shutter interval, in [0, 1).
    pub time: f32,
}

impl CameraSamples {
    /// Draws the camera's dimensions, the first of a stream; the lens position only for a
    /// camera that has a lens (`lens`), (0.5, 0.5) otherwise; a time only in a scene where
    /// something moves (`time`: its dimension exists only there, so still scenes keep their
    /// layout), 0 otherwise.
    pub fn draw(s: &mut SampleStream, lens: bool, time: bool) -> CameraSamples {
        let film = s.next_2d();
        let lens = draw_2d(s, lens);
        CameraSamples { film, lens, time: if time { s.next_1d() } else { 0.0 } }
    }
}

/// Which of a bounce's decisions the path makes; the others' numbers are skipped.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BounceDecisions {
    /// Next-event estimation picks one of several lights.
    pub light_pick: bool,
    /// Next-event estimation samples a point or direction on the light.
    pub light_uv: bool,
    pub roulette: bool,
    /// The BSDF chooses among lobes.
    pub bsdf_lobe: bool,
}

/// The random numbers of one bounce, in the order of the table above. A number whose decision
/// is not made is 0.5 (0.5, 0.5 for 2D): a valid number, never read.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BounceSamples {
    pub light_pick: f32,
    pub light_uv: Vec2,
    pub roulette: f32,
    pub bsdf_lobe: f32,
    pub bsdf_uv: Vec2,
}

impl BounceSamples {
    /// Draws the numbers of the decisions `d` makes and skips the others; the BSDF direction
    /// is always drawn.
    pub fn draw(s: &mut SampleStream, d: BounceDecisions) -> BounceSamples {
        BounceSamples {
            light_pick: draw_1d(s, d.light_pick),
            light_uv: draw_2d(s, d.light_uv),
            roulette: draw_1d(s, d.roulette),
            bsdf_lobe: draw_1d(s, d.bsdf_lobe),
            bsdf_uv: s.next_2d(),
        }
    }
}

/// The next 1D number if `used`, else skipped.
pub(crate) fn draw_1d(s: &mut SampleStream, used: bool) -> f32 {
    if used {
        s.next_1d()
    } else {
        s.skip(1);
        0.5
    }
}

/// The next 2D number if `used`, else skipped.
fn draw_2d(s: &mut SampleStream, used: bool) -> Vec2 {
    if used {
        s.next_2d()
    } else {
        s.skip(2);
        Vec2::splat(0.5)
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
        for used in [true, false] {
            let mut s = Sampler::new(&desc, UVec2::ONE).stream(UVec2::ZERO, 0);
            CameraSamples::draw(&mut s, used, false);
            assert_eq!(s.dimension(), CAMERA_DIMENSIONS);
            for b in 1..4 {
                let d = BounceDecisions { light_pick: used, light_uv: !used, roulette: used, bsdf_lobe: !used };
                draw_1d(&mut s, used);
                BounceSamples::draw(&mut s, d);
                assert_eq!(s.dimension(), CAMERA_DIMENSIONS + b * BOUNCE_DIMENSIONS);
            }
        }
        // Where something moves, the time takes one more camera dimension.
        let mut s = Sampler::new(&desc, UVec2::ONE).stream(UVec2::ZERO, 0);
        CameraSamples::draw(&mut s, false, true);
        assert_eq!(s.dimension(), CAMERA_DIMENSIONS + 1);
    }
}
