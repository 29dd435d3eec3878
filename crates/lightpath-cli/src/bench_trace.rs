//! `lightpath bench-trace`: the BVH alone, on a mesh and a ray file shared with Embree's
//! `../shared/tools/embree_bench.c`, so the two are measured on identical work.
//!
//! Ray file: little-endian f32 × 8 per ray (origin xyz, direction xyz, tmin, tmax). Hits
//! file: per ray the hit distance (f32, +inf on a miss) and the triangle index (u32,
//! 0xFFFFFFFF on a miss), the triangle index counting the mesh's faces after
//! fan-triangulation, as Embree's `primID` does.

use crate::args::BenchTraceArgs;
use crate::output;
use anyhow::{bail, Context, Result};
use lightpath::accel::TriangleBvh;
use lightpath::math::{Ray, Vec3};
use rayon::prelude::*;
use std::time::Instant;

/// Rays per parallel work item: large enough to amortise scheduling, small enough to balance.
const CHUNK: usize = 4096;

/// One ray of the file: the ray and its interval.
struct FileRay {
    ray: Ray,
    t_min: f32,
    t_max: f32,
}

fn read_rays(path: &std::path::Path) -> Result<Vec<FileRay>> {
    let bytes = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
    if bytes.len() % 32 != 0 {
        bail!("{}: {} bytes is not a whole number of 32-byte rays", path.display(), bytes.len());
    }
    let f = |b: &[u8], i: usize| f32::from_le_bytes([b[4 * i], b[4 * i + 1], b[4 * i + 2], b[4 * i + 3]]);
    bytes
        .chunks_exact(32)
        .enumerate()
        .map(|(i, b)| {
            let (o, d) = (Vec3::new(f(b, 0), f(b, 1), f(b, 2)), Vec3::new(f(b, 3), f(b, 4), f(b, 5)));
            let (t_min, t_max) = (f(b, 6), f(b, 7));
            if !o.is_finite() || !d.is_finite() || !(t_min >= 0.0) || t_max.is_nan() {
                bail!("{}: ray {i} is malformed (origin {o}, direction {d}, t in [{t_min}, {t_max}])", path.display());
            }
            Ok(FileRay { ray: Ray::new(o, d), t_min, t_max })
        })
        .collect()
}

/// The closest hit of `r` as (t, triangle), or (+inf, u32::MAX). A positive `t_min` starts
/// the ray at `o + t_min·d`, and the distance is reported from the original origin.
fn closest(bvh: &TriangleBvh, r: &FileRay) -> (f32, u32) {
    let (ray, t_max) = shifted(r);
    match bvh.closest_hit(&ray, t_max) {
        Some(h) => (h.hit.t + r.t_min, h.id as u32),
        None => (f32::INFINITY, u32::MAX),
    }
}

/// As Embree's `--occluded` reports it: (0, 0) when something blocks `r`, else a miss.
fn occluded(bvh: &TriangleBvh, r: &FileRay) -> (f32, u32) {
    let (ray, t_max) = shifted(r);
    if bvh.any_hit(&ray, t_max) {
        (0.0, 0)
    } else {
        (f32::INFINITY, u32::MAX)
    }
}

fn shifted(r: &FileRay) -> (Ray, f32) {
    if r.t_min > 0.0 {
        (Ray::new(r.ray.o + r.ray.d * r.t_min, r.ray.d), r.t_max - r.t_min)
    } else {
        (r.ray, r.t_max)
    }
}

pub fn bench_trace(args: BenchTraceArgs) -> Result<()> {
    let threads = args.threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if threads == 0 || args.repeat == 0 {
        bail!("--threads and --repeat must be at least 1");
    }
    let data = std::fs::read(&args.mesh).with_context(|| format!("reading {}", args.mesh.display()))?;
    let mesh = lightpath_scene::mesh::ply::parse_ply(&data, &args.mesh)?;
    let triangles: Vec<[Vec3; 3]> = mesh.indices.iter().map(|t| t.map(|i| mesh.positions[i as usize])).collect();
    let rays = read_rays(&args.rays)?;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().context("starting worker threads")?;

    let start = Instant::now();
    let bvh = pool.install(|| TriangleBvh::build(&triangles));
    let build_seconds = start.elapsed().as_secs_f64();

    let query = if args.occluded { occluded } else { closest };
    let mut hits = vec![(0f32, 0u32); rays.len()];
    let mut trace_seconds = f64::INFINITY;
    for _ in 0..args.repeat {
        let start = Instant::now();
        pool.install(|| {
            hits.par_chunks_mut(CHUNK).zip(rays.par_chunks(CHUNK)).for_each(|(out, rays)| {
                for (o, r) in out.iter_mut().zip(rays) {
                    *o = query(&bvh, r);
                }
            })
        });
        trace_seconds = trace_seconds.min(start.elapsed().as_secs_f64());
    }
    let hit_count = hits.iter().filter(|h| h.1 != u32::MAX).count();
    let mrays_per_s = rays.len() as f64 / trace_seconds / 1e6;

    if let Some(path) = &args.hits {
        let mut bytes = Vec::with_capacity(8 * hits.len());
        for (t, prim) in &hits {
            bytes.extend_from_slice(&t.to_le_bytes());
            bytes.extend_from_slice(&prim.to_le_bytes());
        }
        output::write_bytes(path, &bytes)?;
    }
    let json = serde_json::json!({
        "build_seconds": build_seconds,
        "rays": rays.len(),
        "threads": threads,
        "trace_seconds": trace_seconds,
        "mrays_per_s": mrays_per_s,
        "hits": hit_count,
        "memory_bytes": bvh.memory_bytes(),
        "triangles": triangles.len(),
        "occluded": args.occluded,
    });
    if let Some(path) = &args.stats_json {
        output::write_json(path, &json)?;
    }
    println!(
        "{} triangles: build {:.3} s; {} rays ({}) on {threads} threads: best of {} {:.3} s, {:.2} Mrays/s, {hit_count} hits; {:.1} MiB",
        triangles.len(),
        build_seconds,
        rays.len(),
        if args.occluded { "occlusion" } else { "closest hit" },
        args.repeat,
        trace_seconds,
        mrays_per_s,
        bvh.memory_bytes() as f64 / (1 << 20) as f64
    );
    Ok(())
}
