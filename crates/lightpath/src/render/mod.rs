//! The render loop: rayon over image rows, each pixel's samples in index order.
//!
//! Every sample's random numbers depend only on (pixel, sample index, dimension, seed) and
//! each pixel's sums are accumulated by one thread in sample order, so the image is
//! bit-identical whatever the number of threads.

use crate::camera::{CameraRay, CameraSample};
use crate::color::Rgb;
use crate::film::{Film, Pixel};
use crate::integrator::samples::CameraSamples;
use crate::integrator::{PathIntegrator, PathStats};
use crate::math::{UVec2, Vec2};
use crate::sampler::{SampleStream, Sampler};
use crate::scene::Scene;
use rayon::prelude::*;
use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

mod progressive;

pub use progressive::{
    render_progressive, Allocation, Pass, Progressive, Schedule, Stop, TileMask, ALLOCATION_FLOOR, BLOCK, TILE,
};

/// What a render did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RenderStats {
    /// Camera samples taken (pixels × spp).
    pub samples: u64,
    /// Rays traced, all kinds.
    pub rays_traced: u64,
    /// Samples dropped because their value was NaN or infinite.
    pub nan_samples: u64,
}

impl RenderStats {
    /// The totals of two renders (or passes).
    pub fn merge(self, o: RenderStats) -> RenderStats {
        RenderStats {
            samples: self.samples + o.samples,
            rays_traced: self.rays_traced + o.rays_traced,
            nan_samples: self.nan_samples + o.nan_samples,
        }
    }
}

/// Renders `scene.sampler.spp` samples per pixel on the current rayon pool. `on_row` is called
/// after each finished row (for progress bars); when `cancel` becomes true the render stops
/// early and returns `None`.
pub fn render(scene: &Scene, on_row: &(dyn Fn() + Sync), cancel: &AtomicBool) -> Option<(Film, RenderStats)> {
    let mut film = Film::new(scene.film.width, scene.film.height);
    let stats = render_samples(scene, &mut film, 0..scene.sampler.spp, on_row, cancel)?;
    Some((film, stats))
}

/// Adds samples `indices` of every pixel to `film` (of the scene's size), continuing a render:
/// after passes over `0..a` and `a..b` the film is bit-identical to one render of `0..b`.
/// `on_row` and `cancel` are as for [`render`]; a cancelled pass leaves `film` partial.
pub fn render_samples(
    scene: &Scene,
    film: &mut Film,
    indices: Range<u32>,
    on_row: &(dyn Fn() + Sync),
    cancel: &AtomicBool,
) -> Option<RenderStats> {
    render_pass(scene, film, &|_| indices.clone(), None, on_row, cancel)
}

/// [`render_samples`] with each pixel's own sample indices, `indices(pixel)` (empty for pixels
/// that receive none); `nanos`, when given (one per pixel), receives the nanoseconds each
/// pixel's samples took, the measured cost that error-driven allocation weighs samples by.
pub fn render_pass(
    scene: &Scene,
    film: &mut Film,
    indices: &(dyn Fn(UVec2) -> Range<u32> + Sync),
    nanos: Option<&mut [u64]>,
    on_row: &(dyn Fn() + Sync),
    cancel: &AtomicBool,
) -> Option<RenderStats> {
    let width = scene.film.width as usize;
    assert_eq!((film.width, film.height), (scene.film.width, scene.film.height), "film of another size");
    let integrator = PathIntegrator::new(&scene.integrator);
    let sampler = Sampler::new(&scene.sampler, UVec2::new(scene.film.width, scene.film.height));
    let render_row = |y: usize, row: &mut [Pixel], mut row_nanos: Option<&mut [u64]>| {
        let mut stats = RenderStats::default();
        if cancel.load(Ordering::Relaxed) {
            return stats;
        }
        // One stream for the row, restarted for every sample.
        let mut stream = sampler.stream(UVec2::new(0, y as u32), 0);
        for (x, pixel) in row.iter_mut().enumerate() {
            let p = UVec2::new(x as u32, y as u32);
            let start = row_nanos.is_some().then(Instant::now);
            render_pixel(scene, &integrator, &sampler, &mut stream, p, indices(p), pixel, &mut stats);
            if let (Some(n), Some(start)) = (row_nanos.as_deref_mut(), start) {
                n[x] = start.elapsed().as_nanos() as u64;
            }
        }
        on_row();
        stats
    };
    // One task per row: rows of a pass can differ in work many times over (error-driven
    // allocation gives some blocks 4× the mean), and rayon's adaptive splitting left whole
    // runs of rows on one thread at a pass's end while the other idled (14% of a 2-thread
    // render's CPU time).
    let rows = film.pixels.par_chunks_mut(width).enumerate().with_max_len(1);
    let stats = match nanos {
        Some(nanos) => {
            assert_eq!(nanos.len(), width * scene.film.height as usize, "one time per pixel");
            rows.zip(nanos.par_chunks_mut(width))
                .map(|((y, row), n)| render_row(y, row, Some(n)))
                .reduce(RenderStats::default, RenderStats::merge)
        }
        None => rows.map(|(y, row)| render_row(y, row, None)).reduce(RenderStats::default, RenderStats::merge),
    };
    (!cancel.load(Ordering::Relaxed)).then_some(stats)
}

#[allow(clippy::too_many_arguments)]
fn render_pixel(
    scene: &Scene,
    integrator: &PathIntegrator,
    sampler: &Sampler,
    stream: &mut SampleStream,
    p: UVec2,
    indices: Range<u32>,
    pixel: &mut Pixel,
    stats: &mut RenderStats,
) {
    let mut path_stats = PathStats::default();
    stats.samples += indices.len() as u64;
    for index in indices {
        stream.restart(sampler, p, index);
        let u = CameraSamples::draw(stream, scene.camera.has_lens(), scene.moves());
        let (offset, weight) = scene.filter.sample(u.film, p);
        let p_film = p.as_vec2() + Vec2::splat(0.5) + offset;
        let camera_ray = scene.camera.generate_ray(&CameraSample { p_film, p_lens: u.lens, time: u.time });
        // A ray that a lens system blocks brings nothing back, and is not traced.
        let value = if camera_ray.weight == 0.0 {
            Rgb::BLACK
        } else {
            let CameraRay { ray, t_max, weight: lens_weight } = camera_ray;
            let v = integrator.camera_sample(scene, ray, t_max, stream, &mut path_stats)
                * (lens_weight * weight * scene.film.imaging_ratio);
            match scene.film.white_balance {
                Some(m) => Rgb::from((m * glam::Vec3::from(v.to_array())).to_array()),
                None => v,
            }
        };
        // A non-finite sample never reaches the film: it is dropped and counted.
        if value.is_finite() {
            pixel.add(value);
        } else {
            stats.nan_samples += 1;
        }
    }
    stats.rays_traced += path_stats.rays;
}
