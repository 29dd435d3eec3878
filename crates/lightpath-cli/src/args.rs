//! Command-line arguments (clap derive).

use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

/// lightpath: a physically based Monte Carlo path tracer.
#[derive(Parser, Debug)]
#[command(name = "lightpath", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Render a scene (without SCENE: the built-in Cornell box) to image files.
    Render(RenderArgs),
    /// Describe a scene (triangles, materials and lights by type, bounds, warnings) without
    /// rendering it.
    Info(InfoArgs),
    /// Benchmark the BVH alone: build it over a PLY mesh and trace a ray file (the format of
    /// ../shared/tools/make_bench.py and embree_bench.c).
    BenchTrace(BenchTraceArgs),
    /// Compare an image against a reference: MSE, relMSE, mean bias with a 99 % confidence
    /// interval, FLIP, and (with --ref-variance) the z-test of ../shared/references/README.md.
    /// Exits with status 2 when the z-test fails.
    Compare(CompareArgs),
}

#[derive(Args, Debug)]
pub struct CompareArgs {
    /// The image under test (.exr, linear; or .png, sRGB). A lightpath EXR's sample_variance
    /// and sample_count channels give the bias its confidence interval.
    pub test: PathBuf,
    /// The reference image, of the same size and kind (EXR or PNG).
    pub reference: PathBuf,
    /// The reference's per-sample variance (an EXR like ../shared/references/*/ref_var.exr):
    /// runs the z-test.
    #[arg(long, value_name = "VAR.exr")]
    pub ref_variance: Option<PathBuf>,
    /// Samples per pixel of the test image, for the z-test (default: the test EXR's
    /// lightpath:spp attribute).
    #[arg(long, value_name = "N")]
    pub spp: Option<u32>,
    /// Pixels per degree of visual angle for FLIP (default 67.02: 0.7 m from a 0.7 m wide
    /// 3840-pixel monitor).
    #[arg(long, value_name = "PPD")]
    pub ppd: Option<f32>,
    /// Write every number as a JSON object to this file.
    #[arg(long, value_name = "OUT.json")]
    pub json: Option<PathBuf>,
}

#[derive(Args, Debug)]
pub struct BenchTraceArgs {
    /// Triangle mesh (PLY, ascii or binary; polygons are fan-triangulated).
    #[arg(long)]
    pub mesh: PathBuf,
    /// Rays: little-endian f32 × 8 per ray (origin xyz, direction xyz, tmin, tmax).
    #[arg(long)]
    pub rays: PathBuf,
    /// Worker threads (default: all cores). The BVH is built with the same threads.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Trace the rays this many times; the fastest pass counts.
    #[arg(long, default_value_t = 1)]
    pub repeat: u32,
    /// Write per ray the hit distance (f32, +inf on a miss) and triangle index (u32,
    /// 0xFFFFFFFF on a miss).
    #[arg(long, value_name = "OUT.bin")]
    pub hits: Option<PathBuf>,
    /// Occlusion (any-hit) queries instead of closest hits; hits are then reported as t = 0,
    /// triangle 0, as embree_bench does.
    #[arg(long)]
    pub occluded: bool,
    /// Write build_seconds, rays, threads, trace_seconds, mrays_per_s, hits and memory_bytes
    /// as a JSON object to this file.
    #[arg(long, value_name = "PATH")]
    pub stats_json: Option<PathBuf>,
}

/// Which estimators the path tracer combines.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum StrategyArg {
    /// Light sampling and BSDF sampling combined by the power heuristic (the default).
    Mis,
    /// Light sampling only (for testing: emission hit by BSDF rays is ignored after diffuse bounces).
    Light,
    /// BSDF sampling only (for testing: no shadow rays).
    Bsdf,
}

/// How next-event estimation picks a light.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightSamplerArg {
    /// In proportion to emitted power (the default outside Mitsuba scenes).
    Power,
    /// Every light equally likely (Mitsuba's rule, the default for Mitsuba scenes).
    Uniform,
    /// Per shading point, from a BVH over the lights and area lights' triangles, by a bound on
    /// the light each sends there (pbrt-v4's rule, the default for pbrt scenes).
    Bvh,
}

/// Where a render's random numbers come from (all unbiased; they differ in noise).
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum SamplerArg {
    /// Independent uniform numbers (PCG32).
    Independent,
    /// One jittered sample per stratum in every dimension pair.
    Stratified,
    /// Owen-scrambled Sobol' points per pixel.
    Sobol,
    /// Owen-scrambled Sobol' points in Morton order across pixels: blue-noise error.
    Zsobol,
}

/// Where the scene comes from, shared by `render` and `info`.
#[derive(Args, Debug)]
pub struct SceneArgs {
    /// Scene file: Mitsuba 3 XML (.xml), glTF 2.0 (.gltf, .glb), Wavefront OBJ (.obj) or
    /// pbrt-v4 (.pbrt), picked by extension. Without it, the built-in Cornell box.
    pub scene: Option<PathBuf>,

    /// Set a scene `<default>` parameter, as Mitsuba's own `-D` does (repeatable).
    #[arg(short = 'D', value_name = "NAME=VALUE", value_parser = parse_define)]
    pub define: Vec<(String, String)>,

    /// Which of a glTF file's cameras to render, by index (default: the first one used).
    #[arg(long, value_name = "N")]
    pub camera: Option<usize>,

    /// Which of a glTF file's material variants (KHR_materials_variants) to render, by name
    /// (default: each primitive's own material).
    #[arg(long, value_name = "NAME")]
    pub variant: Option<String>,

    /// Light the scene with this equirectangular environment map (.exr, .hdr, .png, .jpg),
    /// replacing any environment the scene has.
    #[arg(long, value_name = "FILE")]
    pub env: Option<PathBuf>,

    /// Factor on the --env map's radiance.
    #[arg(long, value_name = "S", default_value_t = 1.0, requires = "env")]
    pub env_scale: f32,

    /// Copy each instance's shapes into world space under one BVH, instead of storing each
    /// instanced group once under a two-level BVH: memory per copy, and faster only while the
    /// copies fit in the caches.
    #[arg(long)]
    pub flatten_instances: bool,
}

#[derive(Args, Debug)]
pub struct InfoArgs {
    #[command(flatten)]
    pub source: SceneArgs,
}

#[derive(Args, Debug)]
pub struct RenderArgs {
    #[command(flatten)]
    pub source: SceneArgs,

    /// Samples per pixel (overrides the scene's sampler `sample_count`).
    #[arg(long, value_name = "N")]
    pub spp: Option<u32>,

    /// Sampler (overrides the scene's; default: the one a Mitsuba or pbrt file names, zsobol
    /// otherwise). The Sobol' samplers' nets need a power-of-two --spp.
    #[arg(long, value_enum, value_name = "NAME")]
    pub sampler: Option<SamplerArg>,

    /// Image width in pixels (overrides the scene's film).
    #[arg(long, value_name = "W")]
    pub width: Option<u32>,

    /// Image height in pixels (overrides the scene's film).
    #[arg(long, value_name = "H")]
    pub height: Option<u32>,

    /// Longest path in segments, Mitsuba's semantics: 1 = emitters only, 2 = direct light, -1 = unbounded.
    #[arg(long, value_name = "D", allow_negative_numbers = true)]
    pub max_depth: Option<i64>,

    /// Path depth at which Russian roulette starts (Mitsuba's `rr_depth`, default 5).
    #[arg(long, value_name = "D")]
    pub rr_depth: Option<u32>,

    /// Seed of every random number; the same seed gives a bit-identical image at any thread count.
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,

    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,

    /// Output file; the extension picks the format: .exr (linear float32 RGB), .png (sRGB 8-bit),
    /// .hdr (Radiance RGBE). Repeatable. Default: <scene name>.png and <scene name>.exr here.
    #[arg(long = "out", short = 'o', value_name = "PATH")]
    pub out: Vec<PathBuf>,

    /// Exposure for .png output, in stops (each stop doubles the brightness).
    #[arg(long, value_name = "STOPS", default_value_t = 0.0, allow_negative_numbers = true)]
    pub exposure: f32,

    /// Add each pixel's unbiased per-sample variance (channels sample_variance.R/G/B) to .exr
    /// outputs; a pixel's standard error is sqrt(sample_variance / sample_count).
    #[arg(long)]
    pub variance: bool,

    /// Add each pixel's number of samples (channel sample_count, u32; NaN or infinite samples
    /// are dropped and not counted) to .exr outputs.
    #[arg(long)]
    pub sample_count: bool,

    /// Reference image (EXR) of the same size: the summary and --stats-json add the render's
    /// MSE and relMSE against it.
    #[arg(long, value_name = "REF.exr")]
    pub reference: Option<PathBuf>,

    /// Render in passes of doubling samples per pixel (1, 2, 4, … up to --spp, accumulated
    /// into one film, so the work is that of one render) and write after each pass the render
    /// seconds so far, spp, MSE and relMSE against --reference as CSV.
    #[arg(long, value_name = "CSV", requires = "reference")]
    pub convergence: Option<PathBuf>,

    /// Draw the --convergence curve, relMSE against spp and against seconds on log-log axes
    /// with a line of slope −1 (the 1/N of an unbiased estimator), as a PNG.
    #[arg(long, value_name = "PNG", requires = "convergence")]
    pub plot: Option<PathBuf>,

    /// Adaptive sampling: render in passes of doubling spp (from --min-spp up to --spp) and stop
    /// sampling each 8×8 tile once every pixel's relative standard error, σ/(√n·max(|mean|,
    /// 10⁻³)) averaged over channels, is below T. --sample-count shows where samples went.
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    pub noise_threshold: Option<f64>,

    /// Samples every pixel gets before --noise-threshold may stop its tile, or a budget (--time,
    /// --mean-spp) starts sharing passes by error.
    #[arg(long, value_name = "N", default_value_t = 16)]
    pub min_spp: u32,

    /// Time budget in seconds of rendering (not loading): render in passes and stop at the pass
    /// boundary the budget allows. After --min-spp, each pass is shared among 4×4 pixel blocks
    /// to minimise the image's expected relative MSE, estimated from the render's own samples
    /// (more samples where the relative noise is larger; every block keeps at least 1/8 of the
    /// mean weight); --uniform turns that off. --spp stays an upper bound per pixel, so give a
    /// large one.
    #[arg(long = "time", value_name = "SECONDS", allow_negative_numbers = true)]
    pub time_budget: Option<f64>,

    /// A budget of N samples per pixel on average, shared among the pixels as --time shares
    /// its time (by estimated error, unless --uniform); --spp stays the limit per pixel.
    #[arg(long, value_name = "N")]
    pub mean_spp: Option<u32>,

    /// With --time or --mean-spp: give every pixel the same samples instead of sharing passes
    /// by error.
    #[arg(long)]
    pub uniform: bool,

    /// Biased: cap each direct-light contribution (emitters seen directly, light at the first
    /// hit) at X in its largest channel, hue kept. Off by default.
    #[arg(long, value_name = "X", allow_negative_numbers = true)]
    pub clamp_direct: Option<f32>,

    /// Biased: cap each indirect contribution (light that scattered twice or more) at X in its
    /// largest channel, hue kept. Off by default.
    #[arg(long, value_name = "X", allow_negative_numbers = true)]
    pub clamp_indirect: Option<f32>,

    /// Biased: drop a pixel's brightest sample when it is more than K standard deviations of the
    /// pixel's other samples above their mean, in some channel (pixels of 4 samples or more).
    #[arg(long, value_name = "K", allow_negative_numbers = true)]
    pub reject_outliers: Option<f64>,

    /// Estimator combination (light-only and BSDF-only exist for testing).
    #[arg(long, value_enum, default_value_t = StrategyArg::Mis)]
    pub strategy: StrategyArg,

    /// How lights are picked for next-event estimation (default: the scene format's rule,
    /// uniform for Mitsuba scenes as Mitsuba does, by power otherwise). Changes only noise.
    #[arg(long, value_enum, value_name = "RULE")]
    pub light_sampler: Option<LightSamplerArg>,

    /// Write render statistics as a JSON object to this file.
    #[arg(long, value_name = "PATH")]
    pub stats_json: Option<PathBuf>,

    /// No progress bar and no summary line.
    #[arg(long, short = 'q')]
    pub quiet: bool,
}

fn parse_define(s: &str) -> Result<(String, String), String> {
    match s.split_once('=') {
        Some((k, v)) if !k.is_empty() => Ok((k.to_string(), v.to_string())),
        _ => Err(format!("expected NAME=VALUE, got \"{s}\"")),
    }
}
