//! `lightpath info`: what a scene holds, without rendering it.

use lightpath::bsdf::CoatedBase;
use lightpath::medium::{Medium, MediumBoundary};
use lightpath::scene::{BsdfDesc, LightDesc, MaterialDesc, Scene, SceneDesc};
use std::collections::BTreeMap;

/// The plugin name of a BSDF (the outermost one for wrappers, with the wrapped one after it).
fn bsdf_name(b: &BsdfDesc) -> String {
    match b {
        BsdfDesc::Diffuse { .. } => "diffuse".into(),
        BsdfDesc::Plastic(_) => "plastic".into(),
        BsdfDesc::RoughPlastic(_) => "roughplastic".into(),
        BsdfDesc::PolarizedPlastic(_) => "pplastic".into(),
        BsdfDesc::Principled(_) => "principled".into(),
        BsdfDesc::PrincipledThin(_) => "principledthin".into(),
        BsdfDesc::Blend { bsdfs, .. } => {
            format!("blendbsdf({}, {})", bsdf_name(&bsdfs[0].front), bsdf_name(&bsdfs[1].front))
        }
        BsdfDesc::Mask { material, .. } => format!("mask({})", bsdf_name(&material.front)),
        BsdfDesc::Conductor(_) => "conductor".into(),
        BsdfDesc::RoughConductor(_) => "roughconductor".into(),
        BsdfDesc::Dielectric(_) => "dielectric".into(),
        BsdfDesc::RoughDielectric(_) => "roughdielectric".into(),
        BsdfDesc::ThinDielectric(_) => "thindielectric".into(),
        BsdfDesc::DiffuseTransmission { .. } => "diffusetransmission".into(),
        BsdfDesc::Hair(_) => "hair".into(),
        BsdfDesc::Measured(d) => format!("measured \"{}\"", d.description()),
        BsdfDesc::Coated(d) => match d.base {
            CoatedBase::Diffuse { .. } => "coateddiffuse".into(),
            CoatedBase::Conductor { .. } => "coatedconductor".into(),
        },
        BsdfDesc::NormalMap { bsdf, .. } => format!("normalmap({})", bsdf_name(bsdf)),
        BsdfDesc::BumpMap { bsdf, .. } => format!("bumpmap({})", bsdf_name(bsdf)),
    }
}

fn light_name(l: &LightDesc) -> &'static str {
    match l {
        LightDesc::Constant { .. } => "constant",
        LightDesc::Envmap { .. } => "envmap",
        LightDesc::EqualAreaEnvmap { .. } => "equal-area envmap",
        LightDesc::Point { .. } => "point",
        LightDesc::Spot { .. } => "spot",
        LightDesc::Directional { .. } => "directional",
        LightDesc::Projector { .. } => "projector",
        LightDesc::Goniometric { .. } => "goniometric",
    }
}

/// Prints the description of `desc` (and of the scene built from it), with a glTF file's
/// material `variants`, to stdout.
pub fn print(desc: &SceneDesc, variants: &[String], warnings: &[String]) -> anyhow::Result<()> {
    let mut materials: BTreeMap<String, usize> = BTreeMap::new();
    let mut lights: BTreeMap<&str, usize> = BTreeMap::new();
    // The surfaces: world shapes, the members of groups that some instance places as they
    // are, and the surfaces of instances that bring their own (shared spheres).
    let mut plainly_placed = vec![false; desc.groups.len()];
    for i in desc.instances.iter().filter(|i| i.surface.is_none()) {
        if let Some(p) = plainly_placed.get_mut(i.group as usize) {
            *p = true;
        }
    }
    let members = desc.groups.iter().zip(&plainly_placed).filter(|(_, &p)| p).flat_map(|(g, _)| &g.shapes);
    let surfaces: Vec<(&MaterialDesc, &MediumBoundary)> = desc
        .shapes
        .iter()
        .chain(members)
        .map(|s| (&s.material, &s.media))
        .chain(desc.instances.iter().filter_map(|i| i.surface.as_ref()).map(|s| (&s.material, &s.media)))
        .collect();
    for (material, _) in &surfaces {
        let sides = if material.back.is_some() { "two-sided " } else { "" };
        *materials.entry(format!("{sides}{}", bsdf_name(&material.front))).or_default() += 1;
    }
    for s in &desc.shapes {
        match (&s.emission, s.two_sided_emission) {
            (Some(_), false) => *lights.entry("area").or_default() += 1,
            (Some(_), true) => *lights.entry("two-sided area").or_default() += 1,
            (None, _) => {}
        }
    }
    for l in &desc.lights {
        *lights.entry(light_name(l)).or_default() += 1;
    }
    // Media: the distinct ones, the shapes bounding them, and the camera's.
    let (mut media, mut bounding): (Vec<Medium>, usize) = (Vec::new(), 0);
    let mut add = |m: &Medium| {
        if !media.contains(m) {
            media.push(m.clone());
        }
    };
    for (_, boundary) in &surfaces {
        bounding += usize::from(**boundary != MediumBoundary::None);
        boundary.media().for_each(&mut add);
    }
    desc.camera.medium.iter().for_each(add);
    let (width, height, spp) = (desc.film.width, desc.film.height, desc.sampler.spp);
    let shapes = desc.shapes.len();
    let members: usize = desc.groups.iter().map(|g| g.shapes.len()).sum();
    let scene = Scene::new(desc.clone())?;
    let b = scene.bounds();
    println!("shapes:     {shapes}");
    if !desc.instances.is_empty() {
        let groups = desc.groups.len();
        println!(
            "instances:  {} of {groups} shape group{} ({members} shapes, each stored once)",
            desc.instances.len(),
            if groups == 1 { "" } else { "s" }
        );
    }
    println!("triangles:  {}", scene.triangle_count());
    if !desc.curves.is_empty() {
        println!("curves:     {} round curve segments in {} shapes", scene.curve_segment_count(), desc.curves.len());
    }
    println!(
        "BVH memory: {:.1} MiB, triangles and curves included",
        scene.accel_memory_bytes() as f64 / (1 << 20) as f64
    );
    let list = |m: &mut dyn Iterator<Item = (String, usize)>| {
        m.map(|(k, n)| format!("{n} {k}")).collect::<Vec<_>>().join(", ")
    };
    println!("materials:  {}", list(&mut materials.into_iter()));
    if !variants.is_empty() {
        println!("variants:   {} (--variant NAME)", variants.join(", "));
    }
    println!("lights:     {}", list(&mut lights.into_iter().map(|(k, n)| (k.to_string(), n))));
    if b.is_empty() {
        println!("bounds:     empty");
    } else {
        println!("bounds:     [{}, {}, {}] to [{}, {}, {}]", b.min.x, b.min.y, b.min.z, b.max.x, b.max.y, b.max.z);
    }
    if !media.is_empty() {
        let scattering = media.iter().filter(|m| m.scatters()).count();
        let camera = if desc.camera.medium.is_some() { ", the camera in one" } else { "" };
        let grids: Vec<String> = media.iter().filter_map(|m| m.density.as_ref().map(|d| d.describe())).collect();
        let kinds = match (media.len() - grids.len(), grids.len()) {
            (h, 0) => format!("{h} homogeneous"),
            (0, g) => format!("{g} heterogeneous [{}]", grids.join(", ")),
            (h, g) => format!("{h} homogeneous and {g} heterogeneous [{}]", grids.join(", ")),
        };
        println!("media:      {kinds} ({scattering} scattering), bounded by {bounding} shapes{camera}");
    }
    println!("image:      {width}×{height}, {spp} spp, {} sampler", desc.sampler.kind.name());
    println!("warnings:   {}", warnings.len());
    for w in warnings {
        println!("  {w}");
    }
    Ok(())
}
