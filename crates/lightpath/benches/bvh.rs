//! BVH benchmarks: build, coherent (camera) and incoherent (random) closest-hit traversal and
//! occlusion, on a generated 500k-triangle height field (a smooth, connected surface, like a
//! scanned mesh) and a 100k-triangle random soup (overlapping, hard for any SAH).
//!
//!     cargo bench -p lightpath --bench bvh
//!
//! The side-by-side comparison with Embree on the shared meshes is
//! `scripts/bench_trace_vs_embree.py` (through `lightpath bench-trace`).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use lightpath::accel::TriangleBvh;
use lightpath::math::{Ray, Vec3};
use lightpath::sampler::Pcg32;

type Tri = [Vec3; 3];

fn height_field(n: usize) -> Vec<Tri> {
    let h = |i: usize, j: usize| {
        let (x, y) = (i as f32 / n as f32, j as f32 / n as f32);
        Vec3::new(x, 0.1 * ((x * 17.0).sin() * (y * 13.0).cos() + 0.3 * (x * 61.0 + y * 47.0).sin()), y)
    };
    let mut tris = Vec::with_capacity(2 * n * n);
    for i in 0..n {
        for j in 0..n {
            tris.push([h(i, j), h(i + 1, j), h(i + 1, j + 1)]);
            tris.push([h(i, j), h(i + 1, j + 1), h(i, j + 1)]);
        }
    }
    tris
}

fn random_soup(n: usize, rng: &mut Pcg32) -> Vec<Tri> {
    let mut p = || Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
    (0..n)
        .map(|_| {
            let c = p();
            [c, c + (p() - 0.5) * 0.05, c + (p() - 0.5) * 0.05]
        })
        .collect()
}

/// Camera rays from above the unit square, one per pixel of a 512×512 image.
fn coherent_rays() -> Vec<Ray> {
    let eye = Vec3::new(0.5, 1.5, -0.8);
    let (w, h) = (512, 512);
    (0..w * h)
        .map(|k| {
            let (x, y) = ((k % w) as f32 / w as f32, (k / w) as f32 / h as f32);
            let target = Vec3::new(x, 0.0, y);
            Ray::new(eye, (target - eye).normalize())
        })
        .collect()
}

/// Origins uniform in the unit cube, directions uniform on the sphere.
fn incoherent_rays(n: usize, rng: &mut Pcg32) -> Vec<Ray> {
    (0..n)
        .map(|_| {
            let o = Vec3::new(rng.next_f32(), rng.next_f32() * 0.2 - 0.1, rng.next_f32());
            let z = 2.0 * rng.next_f32() - 1.0;
            let phi = std::f32::consts::TAU * rng.next_f32();
            let r = (1.0 - z * z).max(0.0).sqrt();
            Ray::new(o, Vec3::new(r * phi.cos(), z, r * phi.sin()))
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let mut rng = Pcg32::new(7, 1);
    let meshes = [("height_field_500k", height_field(512)), ("soup_100k", random_soup(100_000, &mut rng))];
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    for (name, tris) in &meshes {
        let mut group = c.benchmark_group(format!("bvh/{name}"));
        group.sample_size(10);
        group.throughput(Throughput::Elements(tris.len() as u64));
        group.bench_function("build_1_thread", |b| b.iter(|| pool.install(|| TriangleBvh::build(tris))));
        group.bench_function("build_all_threads", |b| b.iter(|| TriangleBvh::build(tris)));

        let bvh = TriangleBvh::build(tris);
        for (kind, rays) in [("coherent", coherent_rays()), ("incoherent", incoherent_rays(1 << 18, &mut rng))] {
            group.throughput(Throughput::Elements(rays.len() as u64));
            group.bench_function(format!("closest_hit_{kind}"), |b| {
                b.iter(|| rays.iter().filter(|r| bvh.closest_hit(r, f32::INFINITY).is_some()).count())
            });
            group.bench_function(format!("any_hit_{kind}"), |b| {
                b.iter(|| rays.iter().filter(|r| bvh.any_hit(r, f32::INFINITY)).count())
            });
        }
        group.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
