//! Samplers as the scene formats name them: Mitsuba's `<sampler>` plugins and pbrt's `Sampler`
//! directive map to lightpath's samplers with the formats' sample-count rules, warn where the
//! rendering differs, and refuse what is unknown with file:line:column.

mod common;

use common::temp_dir;
use lightpath::scene::{SamplerDesc, SamplerKind};
use lightpath_scene::{load_mitsuba_str, load_scene, ErrorKind};
use std::path::Path;

fn mitsuba(sampler: &str) -> Result<(SamplerDesc, Vec<String>), lightpath_scene::LoadError> {
    let xml = format!(r#"<scene version="3.0.0"><sensor type="perspective">{sampler}</sensor></scene>"#);
    load_mitsuba_str(&xml, Path::new("."), &[]).map(|s| (s.desc.sampler, s.warnings))
}

fn pbrt(directive: &str) -> Result<(SamplerDesc, Vec<String>), lightpath_scene::LoadError> {
    let path = temp_dir("sampler").join("scene.pbrt");
    std::fs::write(&path, format!("{directive}\nWorldBegin\n")).unwrap();
    // The sampler's warnings (the empty world adds one about having no lights).
    load_scene(&path, &[]).map(|s| (s.desc.sampler, s.warnings.into_iter().filter(|w| w.contains("Sampler")).collect()))
}

#[test]
fn mitsuba_samplers_and_their_sample_counts() {
    let count = |n: u32| format!(r#"<integer name="sample_count" value="{n}"/>"#);
    let cases = [
        // (plugin, parameters, kind, rendered spp, warns)
        ("independent", count(5), SamplerKind::Independent, 5, false),
        ("stratified", count(16), SamplerKind::Stratified { jitter: true }, 16, false),
        // Mitsuba rounds a stratified count up to a square …
        ("stratified", count(10), SamplerKind::Stratified { jitter: true }, 16, true),
        (
            "stratified",
            count(9) + r#"<boolean name="jitter" value="false"/>"#,
            SamplerKind::Stratified { jitter: false },
            9,
            false,
        ),
        // … and an ldsampler count up to a square power of two (at least 4).
        ("ldsampler", count(64), SamplerKind::Sobol, 64, false),
        ("ldsampler", count(20), SamplerKind::Sobol, 64, true),
        ("ldsampler", count(1), SamplerKind::Sobol, 4, true),
        ("multijitter", count(12), SamplerKind::Stratified { jitter: true }, 12, true),
        (
            "orthogonal",
            count(25) + r#"<integer name="strength" value="2"/>"#,
            SamplerKind::Stratified { jitter: true },
            25,
            true,
        ),
        ("sobol", count(32), SamplerKind::Sobol, 32, false),
        ("zsobol", count(32) + r#"<integer name="seed" value="3"/>"#, SamplerKind::ZSobol, 32, false),
    ];
    for (ty, params, kind, spp, warns) in cases {
        let (s, warnings) = mitsuba(&format!(r#"<sampler type="{ty}">{params}</sampler>"#)).unwrap();
        assert_eq!((s.kind, s.spp), (kind, spp), "{ty} {params}");
        assert_eq!(!warnings.is_empty(), warns, "{ty} {params}: {warnings:?}");
    }
    assert_eq!(mitsuba(r#"<sampler type="zsobol"><integer name="seed" value="3"/></sampler>"#).unwrap().0.seed, 3);
    // Without a sampler, Mitsuba's default: independent, 4 spp.
    let (s, _) = mitsuba("").unwrap();
    assert_eq!((s.kind, s.spp), (SamplerKind::Independent, 4));
}

#[test]
fn mitsuba_sampler_errors() {
    let e = mitsuba(r#"<sampler type="halton"/>"#).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Unsupported);
    assert!(e.to_string().contains("\"halton\"") && e.to_string().contains("ldsampler"), "{e}");
    let e = mitsuba(r#"<sampler type="independent"><boolean name="jitter" value="true"/></sampler>"#).unwrap_err();
    assert!(e.to_string().contains("jitter"), "{e}");
    let e = mitsuba(r#"<sampler type="stratified"><integer name="sample_count" value="0"/></sampler>"#).unwrap_err();
    assert!(e.to_string().contains("sample_count must be between 1 and"), "{e}");
}

#[test]
fn pbrt_samplers_and_their_parameters() {
    let cases = [
        // pbrt-v4's defaults: 4 spp for independent, 4 × 4 strata, 16 for the others.
        (r#"Sampler "independent""#, SamplerKind::Independent, 4, 0),
        (r#"Sampler "independent" "integer pixelsamples" 9 "integer seed" 12"#, SamplerKind::Independent, 9, 0),
        (r#"Sampler "stratified""#, SamplerKind::Stratified { jitter: true }, 16, 0),
        (
            r#"Sampler "stratified" "integer xsamples" 4 "integer ysamples" 2"#,
            SamplerKind::Stratified { jitter: true },
            8,
            0,
        ),
        (
            r#"Sampler "stratified" "integer xsamples" 2 "integer ysamples" 4 "bool jitter" false"#,
            SamplerKind::Stratified { jitter: false },
            8,
            1,
        ),
        (r#"Sampler "zsobol""#, SamplerKind::ZSobol, 16, 0),
        (r#"Sampler "zsobol" "integer pixelsamples" 64 "string randomization" "fastowen""#, SamplerKind::ZSobol, 64, 0),
        (r#"Sampler "zsobol" "string randomization" "owen""#, SamplerKind::ZSobol, 16, 1),
        (r#"Sampler "paddedsobol" "integer pixelsamples" 32"#, SamplerKind::Sobol, 32, 0),
        (r#"Sampler "sobol" "integer pixelsamples" 32"#, SamplerKind::Sobol, 32, 1),
        (r#"Sampler "halton""#, SamplerKind::ZSobol, 16, 1),
        (r#"Sampler "pmj02bn" "integer pixelsamples" 4"#, SamplerKind::ZSobol, 4, 1),
    ];
    for (directive, kind, spp, warnings) in cases {
        let (s, w) = pbrt(directive).unwrap_or_else(|e| panic!("{directive}: {e}"));
        assert_eq!((s.kind, s.spp), (kind, spp), "{directive}");
        assert_eq!(w.len(), warnings, "{directive}: {w:?}");
    }
    assert_eq!(pbrt(r#"Sampler "independent" "integer seed" 12"#).unwrap().0.seed, 12);
    // Without a Sampler directive, pbrt-v4's default: zsobol, 16 spp.
    let (s, _) = pbrt("").unwrap();
    assert_eq!((s.kind, s.spp), (SamplerKind::ZSobol, 16));
}

#[test]
fn pbrt_sampler_errors_have_locations() {
    let e = pbrt(r#"Sampler "mlt""#).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Unsupported);
    assert!(e.to_string().contains(":1:9:") && e.to_string().contains("\"mlt\""), "{e}");
    let e = pbrt(r#"Sampler "zsobol" "integer pixelsamples" 0"#).unwrap_err();
    assert!(e.to_string().contains(":1:18:") && e.to_string().contains("pixelsamples"), "{e}");
    let e = pbrt(r#"Sampler "zsobol" "string randomization" "scramble""#).unwrap_err();
    assert!(e.to_string().contains("unknown randomization \"scramble\""), "{e}");
}
