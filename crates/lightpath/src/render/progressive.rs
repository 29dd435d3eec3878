//! Progressive rendering: passes of doubling sample counts accumulated into one film, ending
//! at the sample limit, when a time budget is spent, or, with adaptive sampling, where every
//! part of the image is as good as asked.
//!
//! A pass renders sample indices `done..end` of every active pixel, so a render in passes is
//! bit-identical to one pass over the same indices, and the random numbers a pixel receives do
//! not depend on where the render stops.
//!
//! **Adaptive sampling** decides between passes, per tile of [`TILE`]×[`TILE`] pixels: a tile
//! stops receiving samples once it has `min_spp` and the largest relative standard error of its
//! pixels ([`crate::film::Pixel::relative_std_error`], σ/(√n·max(|mean|, 10⁻³)) averaged over channels) is
//! below the threshold. Deciding per tile rather than per pixel is what keeps the estimate
//! close to unbiased: a stopping rule that looks at a pixel's own samples favours stopping
//! pixels that have not yet seen their rare bright paths (a pixel with no firefly has a small
//! variance), and so under-estimates them. A tile stops only when none of its 64 pixels has
//! seen one, so a rare path must be rare over all 64·n of the tile's samples to be missed.
//! Pixels that keep sampling keep their unbiased running mean; each pixel's sample count is
//! in the film (the EXR `sample_count` layer).
//!
//! **Time budgets** end the render on a pass boundary: each pass after the first is shortened
//! to the samples the time left affords at the speed of the pass before, and the render stops
//! when not one more sample per active pixel fits.

use super::{render_pass, RenderStats};
use crate::film::Film;
use crate::math::UVec2;
use crate::scene::Scene;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

/// Side in pixels of the square tiles adaptive sampling decides on.
pub const TILE: u32 = 8;

/// How a progressive render divides its samples into passes, and when it stops.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Schedule {
    /// Most samples per pixel (≥ 1).
    pub spp: u32,
    /// Samples per pixel of the first pass (≥ 1); each later pass doubles the total.
    pub first_pass: u32,
    /// Adaptive sampling: a tile stops once its noisiest pixel's relative standard error is
    /// below this (and it has `min_spp` samples).
    pub noise_threshold: Option<f64>,
    /// Samples every pixel receives before adaptive sampling may stop its tile.
    pub min_spp: u32,
    /// Seconds of rendering after which no further pass starts, and which passes are shortened
    /// not to exceed.
    pub time_budget: Option<f64>,
}

impl Schedule {
    /// One pass of `spp` samples per pixel: a plain render.
    pub fn fixed(spp: u32) -> Schedule {
        Schedule { spp, first_pass: spp, noise_threshold: None, min_spp: spp, time_budget: None }
    }
}

/// Why a progressive render ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// Every pixel has the schedule's `spp`.
    SampleLimit,
    /// Adaptive sampling stopped every tile.
    Converged,
    /// The time budget allows no further sample.
    TimeBudget,
}

/// The tiles that still receive samples.
#[derive(Clone, Debug)]
pub struct TileMask {
    width: u32,
    height: u32,
    tiles_x: u32,
    active: Vec<bool>,
}

impl TileMask {
    /// Every tile of a `width × height` image active.
    pub fn all(width: u32, height: u32) -> TileMask {
        let (tiles_x, tiles_y) = (width.div_ceil(TILE), height.div_ceil(TILE));
        TileMask { width, height, tiles_x, active: vec![true; (tiles_x * tiles_y) as usize] }
    }

    /// Whether pixel `p`'s tile receives samples.
    pub fn is_active(&self, p: UVec2) -> bool {
        self.active[(p.y / TILE * self.tiles_x + p.x / TILE) as usize]
    }

    /// Tiles still active, and all tiles.
    pub fn active_tiles(&self) -> (usize, usize) {
        (self.active.iter().filter(|&&a| a).count(), self.active.len())
    }

    /// Pixels in active tiles (edge tiles are partial).
    pub fn active_pixels(&self) -> u64 {
        let side = |t: u32, extent: u32| (extent - t * TILE).min(TILE) as u64;
        self.active
            .iter()
            .enumerate()
            .filter(|(_, &a)| a)
            .map(|(i, _)| {
                let (tx, ty) = (i as u32 % self.tiles_x, i as u32 / self.tiles_x);
                side(tx, self.width) * side(ty, self.height)
            })
            .sum()
    }

    /// Stops every active tile whose pixels all have a relative standard error below
    /// `threshold` in `film`.
    fn retire_converged(&mut self, film: &Film, threshold: f64) {
        let mut noisy = vec![false; self.active.len()];
        for (i, pixel) in film.pixels.iter().enumerate() {
            let p = UVec2::new(i as u32 % film.width, i as u32 / film.width);
            noisy[(p.y / TILE * self.tiles_x + p.x / TILE) as usize] |= pixel.relative_std_error() >= threshold;
        }
        for (active, noisy) in self.active.iter_mut().zip(noisy) {
            *active &= noisy;
        }
    }
}

/// The state of a progressive render after one of its passes.
pub struct Pass<'a> {
    /// The film so far.
    pub film: &'a Film,
    /// Samples per pixel of the pixels still sampled.
    pub spp: u32,
    /// Seconds spent rendering so far (not counting the `on_pass` calls).
    pub seconds: f64,
    /// The tiles that will receive the next pass.
    pub mask: &'a TileMask,
}

/// What a progressive render produced.
pub struct Progressive {
    /// The accumulated samples.
    pub film: Film,
    /// Summed over the passes.
    pub stats: RenderStats,
    /// Seconds spent rendering (not counting the `on_pass` calls).
    pub seconds: f64,
    /// Passes rendered.
    pub passes: u32,
    /// Why the render ended.
    pub stop: Stop,
    /// The tiles still active at the end.
    pub mask: TileMask,
}

/// Renders `scene` in the passes `schedule` describes, calling `on_pass` after each (for
/// convergence curves) and `on_row` after every row of every pass. `None` when `cancel` became
/// true.
pub fn render_progressive(
    scene: &Scene,
    schedule: &Schedule,
    on_row: &(dyn Fn() + Sync),
    cancel: &AtomicBool,
    on_pass: &mut dyn FnMut(&Pass),
) -> Option<Progressive> {
    let (width, height) = (scene.film.width, scene.film.height);
    let spp = schedule.spp.max(1);
    let mut film = Film::new(width, height);
    let mut mask = TileMask::all(width, height);
    let (mut stats, mut seconds, mut passes) = (RenderStats::default(), 0.0, 0);
    let (mut done, mut end) = (0, schedule.first_pass.clamp(1, spp));
    let stop = loop {
        let start = Instant::now();
        let pass = render_pass(scene, &mut film, done..end, Some(&mask), on_row, cancel)?;
        done = end;
        if let Some(threshold) = schedule.noise_threshold.filter(|_| done >= schedule.min_spp) {
            mask.retire_converged(&film, threshold);
        }
        let pass_seconds = start.elapsed().as_secs_f64();
        (stats, seconds, passes) = (stats.merge(pass), seconds + pass_seconds, passes + 1);
        on_pass(&Pass { film: &film, spp: done, seconds, mask: &mask });

        if done >= spp {
            break Stop::SampleLimit;
        }
        let pixels = mask.active_pixels();
        if pixels == 0 {
            break Stop::Converged;
        }
        let last = LastPass { seconds: pass_seconds, samples: pass.samples };
        let Some(next) = next_pass(done, spp, schedule.time_budget.map(|b| b - seconds), last, pixels) else {
            break Stop::TimeBudget;
        };
        end = done + next;
    };
    Some(Progressive { film, stats, seconds, passes, stop, mask })
}

/// The time and samples of the pass just rendered.
#[derive(Clone, Copy, Debug)]
struct LastPass {
    seconds: f64,
    samples: u64,
}

/// Samples per pixel of the next pass, after `done` of at most `spp`, for `pixels` active
/// pixels: as many again as so far, but not past the limit, nor past the `time_left` of a
/// budget at the last pass's speed per sample; `None` when not one sample per pixel fits.
fn next_pass(done: u32, spp: u32, time_left: Option<f64>, last: LastPass, pixels: u64) -> Option<u32> {
    let doubled = done.saturating_mul(2).min(spp) - done;
    let Some(time_left) = time_left else { return Some(doubled) };
    let per_sample = last.seconds / last.samples.max(1) as f64;
    let affordable = time_left / (per_sample * pixels as f64);
    (affordable >= 1.0).then(|| doubled.min(affordable as u32))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::color::Rgb;

    #[test]
    fn passes_double_up_to_the_sample_limit() {
        let mut desc = crate::scene::cornell_box();
        (desc.film.width, desc.film.height, desc.sampler.spp) = (4, 4, 12);
        let scene = Scene::new(desc).unwrap();
        let ends = |first_pass: u32| {
            let mut ends = Vec::new();
            let schedule = Schedule { first_pass, ..Schedule::fixed(12) };
            let r = render_progressive(&scene, &schedule, &|| {}, &AtomicBool::new(false), &mut |p| ends.push(p.spp));
            assert_eq!(r.unwrap().stop, Stop::SampleLimit);
            ends
        };
        assert_eq!(ends(1), [1, 2, 4, 8, 12]);
        assert_eq!(ends(3), [3, 6, 12]);
        assert_eq!(ends(12), [12]);
        assert_eq!(ends(0), [1, 2, 4, 8, 12]);
    }

    /// Passes double; a budget shortens them to what the time left affords at the last pass's
    /// speed, and ends the render when not one sample per pixel fits.
    #[test]
    fn the_time_budget_shortens_and_ends_passes() {
        // The last pass: 1000 samples in 0.1 s, 1e-4 s per sample; 100 pixels active.
        let last = LastPass { seconds: 0.1, samples: 1000 };
        assert_eq!(next_pass(8, 64, None, last, 100), Some(8));
        assert_eq!(next_pass(48, 64, None, last, 100), Some(16));
        // 8 spp more cost 0.08 s: a budget with 1 s left allows them; 0.05 s allows 5.
        assert_eq!(next_pass(8, 64, Some(1.0), last, 100), Some(8));
        assert_eq!(next_pass(8, 64, Some(0.05), last, 100), Some(5));
        assert_eq!(next_pass(8, 64, Some(0.0101), last, 100), Some(1));
        // Less than one sample per pixel, or a budget already spent, ends the render.
        assert_eq!(next_pass(8, 64, Some(0.0099), last, 100), None);
        assert_eq!(next_pass(8, 64, Some(-0.5), last, 100), None);
    }

    #[test]
    fn active_pixels_count_partial_edge_tiles() {
        let mut mask = TileMask::all(20, 10);
        assert_eq!(mask.active_tiles(), (6, 6));
        assert_eq!(mask.active_pixels(), 200);
        mask.active[2] = false; // top right: 4 × 8 pixels
        mask.active[3] = false; // bottom left: 8 × 2
        assert_eq!(mask.active_pixels(), 200 - 32 - 16);
        assert!(!mask.is_active(UVec2::new(19, 7)) && mask.is_active(UVec2::new(19, 8)));
    }

    #[test]
    fn a_tile_stops_only_when_all_its_pixels_are_below_the_threshold() {
        // Two tiles side by side: the left one even, the right one with one noisy pixel.
        let mut film = Film::new(16, 8);
        for (i, p) in film.pixels.iter_mut().enumerate() {
            let spread = if i == 8 * 16 - 1 { 1.0 } else { 0.01 };
            for s in [1.0 - spread, 1.0 + spread] {
                p.add(Rgb::splat(s));
            }
        }
        // Relative standard errors: 0.01/1 = 0.01 in the even pixels, 1.0 in the noisy one.
        let mut mask = TileMask::all(16, 8);
        mask.retire_converged(&film, 0.5);
        assert_eq!(mask.active, [false, true]);
        mask.retire_converged(&film, 2.0);
        assert_eq!(mask.active, [false, false]);
    }
}
