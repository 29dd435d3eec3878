//! The `lightpath` command line.

mod args;
mod bench_trace;
mod compare;
mod convergence;
mod info;
mod input;
mod output;

use anyhow::{bail, Context, Result};
use args::{Cli, Command, InfoArgs, LightSamplerArg, RenderArgs, SamplerArg, SceneArgs, StrategyArg};
use clap::Parser;
use indicatif::{ProgressBar, ProgressStyle};
use lightpath::render::{render_progressive, Allocation, Pass, Progressive, Schedule, Stop};
use lightpath::scene::{LightDesc, LightSampler, SampleClamp, SamplerKind, Scene, SceneDesc, Strategy};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

static CANCEL: AtomicBool = AtomicBool::new(false);

fn main() {
    restore_sigpipe();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Render(args) => render(args),
        Command::Info(args) => info(args),
        Command::BenchTrace(args) => bench_trace::bench_trace(args),
        Command::Compare(args) => match compare::compare(args) {
            // A failed z-test is a verdict, not an error: its own status, as imgcompare's.
            Ok(false) => std::process::exit(2),
            other => other.map(|_| ()),
        },
    };
    if let Err(e) = result {
        // One line: the whole context chain, outermost first.
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}

/// Rust ignores SIGPIPE, so that printing to a closed pipe (`lightpath info … | head -1`)
/// fails, and `println!` then panics. The default action ends the program quietly instead, as
/// for any Unix tool; output files are written by rename, so none is left half-written.
fn restore_sigpipe() {
    #[cfg(unix)]
    // SAFETY: called first thing in `main`, before any thread exists; SIG_DFL is a valid
    // disposition for SIGPIPE.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

/// The scene and the loader's warnings.
fn load(source: &SceneArgs) -> Result<(SceneDesc, Vec<String>)> {
    let (mut desc, mut warnings) = match &source.scene {
        None => {
            if !source.define.is_empty() || source.camera.is_some() {
                bail!("-D and --camera apply to a scene file, and no scene file was given");
            }
            (lightpath::scene::cornell_box(), Vec::new())
        }
        Some(path) => {
            let options = lightpath_scene::LoadOptions {
                defines: &source.define,
                camera: source.camera,
                variant: source.variant.as_deref(),
            };
            let loaded = lightpath_scene::load_scene_with(path, &options)
                .with_context(|| format!("loading {}", path.display()))?;
            (loaded.desc, loaded.warnings)
        }
    };
    if let Some(env) = &source.env {
        if !(source.env_scale >= 0.0 && source.env_scale.is_finite()) {
            bail!("--env-scale must be a finite number ≥ 0, found {}", source.env_scale);
        }
        let image = lightpath_scene::load_environment(env, &lightpath_scene::Location::file(env))
            .with_context(|| format!("loading --env {}", env.display()))?;
        let before = desc.lights.len();
        desc.lights.retain(|l| {
            !matches!(l, LightDesc::Constant { .. } | LightDesc::Envmap { .. } | LightDesc::EqualAreaEnvmap { .. })
        });
        if desc.lights.len() < before {
            warnings.push(format!("--env {} replaces the scene's environment", env.display()));
        }
        desc.lights.push(LightDesc::Envmap {
            image: std::sync::Arc::new(image),
            scale: source.env_scale,
            to_world: glam::Mat4::IDENTITY,
        });
    }
    if source.flatten_instances {
        desc = desc.flattened();
    }
    Ok((desc, warnings))
}

fn info(args: InfoArgs) -> Result<()> {
    let (desc, warnings) = load(&args.source)?;
    let gltf = args.source.scene.as_ref().filter(|p| {
        p.extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("gltf") || e.eq_ignore_ascii_case("glb"))
    });
    let variants = match gltf {
        Some(path) => lightpath_scene::gltf::variant_names(path)?,
        None => Vec::new(),
    };
    info::print(&desc, &variants, &warnings)
}

/// Command-line flags override what the scene file says.
fn apply_overrides(desc: &mut SceneDesc, args: &RenderArgs) -> Result<()> {
    if let Some(spp) = args.spp {
        desc.sampler.spp = spp;
    }
    if let Some(s) = args.sampler {
        desc.sampler.kind = match s {
            SamplerArg::Independent => SamplerKind::Independent,
            SamplerArg::Stratified => SamplerKind::Stratified { jitter: true },
            SamplerArg::Sobol => SamplerKind::Sobol,
            SamplerArg::Zsobol => SamplerKind::ZSobol,
        };
    }
    if args.width.is_some() || args.height.is_some() {
        if let Some(c) = desc.film.crop.take() {
            // The new size is the whole film's.
            eprintln!("warning: --width/--height set the whole image; the scene's crop window is not rendered");
            (desc.film.width, desc.film.height) = (c.full_width, c.full_height);
        }
    }
    if let Some(w) = args.width {
        desc.film.width = w;
    }
    if let Some(h) = args.height {
        desc.film.height = h;
    }
    if let Some(d) = args.max_depth {
        desc.integrator.max_depth = match d {
            -1 => None,
            d if d >= 0 && d <= u32::MAX as i64 => Some(d as u32),
            d => bail!("--max-depth {d}: use -1 (unbounded) or a depth ≥ 0"),
        };
    }
    if let Some(d) = args.rr_depth {
        desc.integrator.rr_depth = d;
    }
    if let Some(s) = args.seed {
        desc.sampler.seed = s;
    }
    desc.integrator.strategy = match args.strategy {
        StrategyArg::Mis => Strategy::Mis,
        StrategyArg::Light => Strategy::LightOnly,
        StrategyArg::Bsdf => Strategy::BsdfOnly,
    };
    for (name, value) in [
        ("--clamp-direct", args.clamp_direct.map(f64::from)),
        ("--clamp-indirect", args.clamp_indirect.map(f64::from)),
        ("--noise-threshold", args.noise_threshold),
        ("--time", args.time_budget),
        ("--reject-outliers", args.reject_outliers),
    ] {
        if value.is_some_and(|v| !(v > 0.0 && v.is_finite())) {
            bail!("{name} must be a finite number > 0, found {}", value.unwrap_or_default());
        }
    }
    if args.min_spp == 0 {
        bail!("--min-spp must be at least 1");
    }
    desc.integrator.clamp = SampleClamp { direct: args.clamp_direct, indirect: args.clamp_indirect };
    if let Some(rule) = args.light_sampler {
        desc.integrator.light_sampler = match rule {
            LightSamplerArg::Power => LightSampler::Power,
            LightSamplerArg::Uniform => LightSampler::Uniform,
            LightSamplerArg::Bvh => LightSampler::Bvh,
        };
    }
    Ok(())
}

fn render(args: RenderArgs) -> Result<()> {
    let outputs: Vec<PathBuf> = if args.out.is_empty() {
        let name = default_name(&args);
        vec![PathBuf::from(format!("{name}.png")), PathBuf::from(format!("{name}.exr"))]
    } else {
        args.out.clone()
    };
    // Check every output's format before spending time on the render.
    for o in &outputs {
        output::Format::from_path(o)?;
    }
    let load_start = Instant::now();
    let (mut desc, warnings) = load(&args.source)?;
    let load_seconds = load_start.elapsed().as_secs_f64();
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    apply_overrides(&mut desc, &args)?;
    let (kind, spp) = (desc.sampler.kind, desc.sampler.spp);
    if matches!(kind, SamplerKind::Sobol | SamplerKind::ZSobol) && !spp.is_power_of_two() {
        eprintln!(
            "warning: the {} sampler spreads {spp} samples less evenly than a power of two would (its nets \
             need 2^m samples); the image is unbiased",
            kind.name()
        );
    }
    let build_start = Instant::now();
    let scene = Scene::new(desc).context("invalid scene")?;
    let build_seconds = build_start.elapsed().as_secs_f64();
    let (w, h, spp) = (scene.film.width, scene.film.height, scene.sampler.spp);
    let reference =
        args.reference.as_ref().map(|p| input::load_sized(p, (w, h), "--reference")).transpose()?.map(|r| r.image);

    let threads = args.threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if threads == 0 {
        bail!("--threads must be at least 1");
    }
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().context("starting worker threads")?;
    ctrlc::set_handler(|| CANCEL.store(true, Ordering::Relaxed)).context("installing the Ctrl-C handler")?;

    // One pass, or passes of doubling size into one film: for the convergence curve (from 1
    // spp), adaptive sampling (from --min-spp) or a time or sample budget.
    let budgeted = args.time_budget.is_some() || args.mean_spp.is_some();
    if args.uniform && !budgeted {
        bail!("--uniform needs --time or --mean-spp");
    }
    if let Some(n) = args.mean_spp.filter(|&n| n == 0 || n > spp) {
        bail!("--mean-spp must be between 1 and the per-pixel limit --spp ({spp}), found {n}");
    }
    let first_pass = if args.convergence.is_some() || (budgeted && args.noise_threshold.is_none()) {
        1
    } else if args.noise_threshold.is_some() {
        args.min_spp
    } else {
        spp
    };
    let schedule = Schedule {
        spp,
        first_pass,
        noise_threshold: args.noise_threshold,
        min_spp: args.min_spp,
        time_budget: args.time_budget,
        sample_budget: args.mean_spp.map(|n| n as u64 * w as u64 * h as u64),
        // A budget is spent where the error is, unless asked otherwise.
        allocation: if budgeted && !args.uniform { Allocation::RelMse } else { Allocation::Uniform },
    };
    let bar = if args.quiet { ProgressBar::hidden() } else { ProgressBar::new(h as u64) };
    bar.set_style(
        ProgressStyle::with_template("{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} rows {msg}, eta {eta}")
            .expect("constant progress template"),
    );
    let mut rows = Vec::new();
    let mut on_pass = |pass: &Pass| {
        bar.set_position(0);
        bar.set_message(format!("of the pass after a mean {:.1} spp", pass.mean_spp));
        if let (Some(reference), true) = (&reference, args.convergence.is_some()) {
            let image = pass.film.develop();
            let (mse, rel_mse) =
                (lightpath::metrics::mse(&image, reference), lightpath::metrics::rel_mse(&image, reference));
            rows.push(convergence::Row { seconds: pass.seconds, spp: pass.mean_spp, mse, rel_mse });
        }
    };
    let rendered = pool.install(|| render_progressive(&scene, &schedule, &|| bar.inc(1), &CANCEL, &mut on_pass));
    bar.finish_and_clear();
    let Some(Progressive { mut film, stats, seconds, passes, stop, .. }) = rendered else {
        bail!("render interrupted; no output was written");
    };
    let outliers = args.reject_outliers.map(|k| film.reject_outliers(k));

    let image = film.develop();
    let variance = args.variance.then(|| film.variance());
    let counts: Option<Vec<u32>> = args.sample_count.then(|| film.pixels.iter().map(|p| p.count).collect());
    let biased = biased_options(&args);
    let extras = output::ExrExtras {
        sample_variance: variance.as_ref(),
        sample_count: counts.as_deref(),
        spp,
        seed: scene.sampler.seed,
        biased: &biased,
    };
    for o in &outputs {
        output::write(o, &image, &extras, args.exposure)?;
    }
    if let Some(path) = &args.convergence {
        convergence::write_csv(path, &rows)?;
    }
    if let Some(path) = &args.plot {
        convergence::plot(path, &rows)?;
    }
    if stats.nan_samples > 0 {
        eprintln!("warning: {} samples were NaN or infinite and were dropped", stats.nan_samples);
    }
    let samples_per_second = stats.samples as f64 / seconds.max(1e-9);
    let mean_spp = stats.samples as f64 / (w as f64 * h as f64);
    let rel_std_error = film.mean_relative_std_error();
    let errors =
        reference.as_ref().map(|r| (lightpath::metrics::mse(&image, r), lightpath::metrics::rel_mse(&image, r)));
    let stop_name = match stop {
        Stop::SampleLimit => "sample_limit",
        Stop::Converged => "converged",
        Stop::TimeBudget => "time_budget",
        Stop::SampleBudget => "sample_budget",
    };
    if let Some(path) = &args.stats_json {
        let mut json = serde_json::json!({
            "spp": spp,
            "mean_spp": mean_spp,
            "samples": stats.samples,
            "passes": passes,
            "stop": stop_name,
            "sampler": scene.sampler.kind.name(),
            "width": w,
            "height": h,
            "seconds": seconds,
            "load_seconds": load_seconds,
            "build_seconds": build_seconds,
            "samples_per_second": samples_per_second,
            "rays_traced": stats.rays_traced,
            "nan_samples": stats.nan_samples,
            "threads": threads,
            "triangles": scene.triangle_count(),
            "instances": scene.instance_count(),
            "accel_memory_bytes": scene.accel_memory_bytes(),
            "mean_relative_std_error": rel_std_error,
            "biased": biased,
        });
        if let Some((mse, rel_mse)) = errors {
            json["mse"] = mse.into();
            json["rel_mse"] = rel_mse.into();
        }
        if let Some(n) = outliers {
            json["outliers_rejected"] = n.into();
        }
        output::write_json(path, &json)?;
    }
    if !args.quiet {
        let mut names: Vec<String> = outputs.iter().map(|o| o.display().to_string()).collect();
        names.extend([&args.convergence, &args.plot].into_iter().flatten().map(|p| p.display().to_string()));
        let against = errors
            .map_or(String::new(), |(mse, rel)| format!(", against the reference MSE {mse:.4e}, relMSE {rel:.4e}"));
        let samples = match stop {
            _ if passes == 1 => format!("{spp} spp"),
            Stop::SampleLimit if mean_spp == spp as f64 => format!("{spp} spp in {passes} passes"),
            Stop::SampleLimit => format!("a mean {mean_spp:.1} spp (at most {spp}) in {passes} passes"),
            Stop::Converged => format!("a mean {mean_spp:.1} spp in {passes} passes, every tile below the threshold"),
            Stop::TimeBudget => format!("a mean {mean_spp:.1} spp in {passes} passes, stopped by the time budget"),
            Stop::SampleBudget => format!("a mean {mean_spp:.1} spp in {passes} passes, stopped by the sample budget"),
        };
        let biased_note = if biased.is_empty() {
            String::new()
        } else {
            let rejected = outliers.map_or(String::new(), |n| format!(", {n} outlier samples rejected"));
            format!("; BIASED by {}{rejected}", biased.join(", "))
        };
        eprintln!(
            "loaded in {load_seconds:.2} s, built in {build_seconds:.2} s; rendered {w}×{h} at {samples} ({}) in {seconds:.2} s on {threads} threads: {:.2} Msamples/s, {:.2} Mrays/s, mean relative standard error {rel_std_error:.4}{against}{biased_note}; wrote {}",
            scene.sampler.kind.name(),
            samples_per_second / 1e6,
            stats.rays_traced as f64 / seconds.max(1e-9) / 1e6,
            names.join(", ")
        );
    }
    Ok(())
}

/// The options of this render that bias its estimate, for the summary, the stats JSON and the
/// `lightpath:biased` EXR attribute.
fn biased_options(args: &RenderArgs) -> Vec<String> {
    let options = [
        ("clamp-direct", args.clamp_direct.map(f64::from)),
        ("clamp-indirect", args.clamp_indirect.map(f64::from)),
        ("reject-outliers", args.reject_outliers),
    ];
    options.into_iter().filter_map(|(name, v)| v.map(|v| format!("{name} {v}"))).collect()
}

/// The stem of default output files: the scene file's name, or `cornell`.
fn default_name(args: &RenderArgs) -> String {
    match &args.source.scene {
        None => "cornell".to_string(),
        Some(p) => p.file_stem().map_or("render".into(), |s| s.to_string_lossy().into_owned()),
    }
}
