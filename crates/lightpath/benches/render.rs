//! Render benchmark: the built-in Cornell box, 128×128 at 4 spp, max_depth 16, one thread
//! and all threads.
//!
//!     cargo bench -p lightpath --bench render
//!
//! The side-by-side comparison with Mitsuba 3 is `scripts/bench_vs_mitsuba.py`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use lightpath::render::render;
use lightpath::scene::{cornell_box, Scene};
use std::sync::atomic::AtomicBool;

fn bench(c: &mut Criterion) {
    let mut desc = cornell_box();
    (desc.film.width, desc.film.height, desc.sampler.spp) = (128, 128, 4);
    desc.integrator.max_depth = Some(16);
    let scene = Scene::new(desc).unwrap();
    let samples = 128 * 128 * 4;
    let mut group = c.benchmark_group("render/cornell_128x128_4spp");
    group.sample_size(10);
    group.throughput(Throughput::Elements(samples));
    let cancel = AtomicBool::new(false);
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    group.bench_function("1_thread", |b| b.iter(|| one.install(|| render(&scene, &|| {}, &cancel).unwrap())));
    group.bench_function("all_threads", |b| b.iter(|| render(&scene, &|| {}, &cancel).unwrap()));
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
