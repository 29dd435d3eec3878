//! Wavefront OBJ, the subset Mitsuba reads: `v`, `vn`, `vt`, `f` (forms `v`, `v/vt`, `v//vn`,
//! `v/vt/vn`, negative = relative indices), polygons fan-triangulated. `o`, `g`, `usemtl`, `s`,
//! `mtllib` and other statements are ignored. Vertices are shared between faces that use the
//! same (position, uv, normal) triple.

use crate::error::{LoadError, Location, Result};
use glam::{Vec2, Vec3};
use lightpath::geometry::TriangleMesh;
use std::collections::HashMap;
use std::path::Path;

fn floats<const N: usize>(toks: &[&str], min: usize, loc: &Location, what: &str) -> Result<[f32; N]> {
    if toks.len() < min {
        return Err(LoadError::parse(loc.clone(), format!("\"{what}\" needs at least {min} numbers")));
    }
    let mut out = [0.0f32; N];
    for (i, t) in toks.iter().take(N).enumerate() {
        let v: f32 =
            t.parse().map_err(|_| LoadError::parse(loc.clone(), format!("invalid number \"{t}\" in \"{what}\"")))?;
        if !v.is_finite() {
            return Err(LoadError::invalid(loc, format!("non-finite value \"{t}\" in \"{what}\"")));
        }
        out[i] = v;
    }
    Ok(out)
}

fn index(tok: &str, count: usize, loc: &Location, what: &str) -> Result<usize> {
    let i: i64 = tok.parse().map_err(|_| LoadError::parse(loc.clone(), format!("invalid {what} index \"{tok}\"")))?;
    let resolved = if i > 0 {
        i - 1
    } else if i < 0 {
        count as i64 + i
    } else {
        -1
    };
    if resolved < 0 || resolved as usize >= count {
        return Err(LoadError::invalid(loc, format!("{what} index {i} out of range ({count} defined so far)")));
    }
    Ok(resolved as usize)
}

/// Parses OBJ text; `file` names it in messages. `flip_tex_coords` maps v to 1 − v (Mitsuba's
/// default for OBJ).
pub fn parse_obj(text: &str, file: &Path, flip_tex_coords: bool) -> Result<TriangleMesh> {
    let (mut vs, mut vts, mut vns) = (Vec::<Vec3>::new(), Vec::<Vec2>::new(), Vec::<Vec3>::new());
    let mut map: HashMap<(usize, Option<usize>, Option<usize>), u32> = HashMap::new();
    let mut keys: Vec<(usize, Option<usize>, Option<usize>)> = Vec::new();
    let mut indices = Vec::new();
    let mut poly = Vec::new();
    for (ln, line) in text.lines().enumerate() {
        let loc = Location::new(file, ln as u32 + 1, 1);
        let line = line.split('#').next().unwrap_or("");
        let toks: Vec<&str> = line.split_whitespace().collect();
        let Some((&kw, rest)) = toks.split_first() else {
            continue;
        };
        match kw {
            "v" => {
                let [x, y, z] = floats::<3>(rest, 3, &loc, "v")?;
                vs.push(Vec3::new(x, y, z));
            }
            "vn" => {
                let [x, y, z] = floats::<3>(rest, 3, &loc, "vn")?;
                vns.push(Vec3::new(x, y, z));
            }
            "vt" => {
                let [u, v] = floats::<2>(rest, 1, &loc, "vt")?;
                vts.push(Vec2::new(u, if flip_tex_coords { 1.0 - v } else { v }));
            }
            "f" => {
                if rest.len() < 3 {
                    return Err(LoadError::parse(
                        loc,
                        format!("a face needs at least 3 vertices, found {}", rest.len()),
                    ));
                }
                poly.clear();
                for corner in rest {
                    let parts: Vec<&str> = corner.split('/').collect();
                    if parts.len() > 3 || parts[0].is_empty() {
                        return Err(LoadError::parse(loc, format!("invalid face vertex \"{corner}\"")));
                    }
                    let v = index(parts[0], vs.len(), &loc, "vertex")?;
                    let vt = match parts.get(1) {
                        Some(s) if !s.is_empty() => Some(index(s, vts.len(), &loc, "texture coordinate")?),
                        _ => None,
                    };
                    let vn = match parts.get(2) {
                        Some(s) if !s.is_empty() => Some(index(s, vns.len(), &loc, "normal")?),
                        _ => None,
                    };
                    let key = (v, vt, vn);
                    let id = *map.entry(key).or_insert_with(|| {
                        keys.push(key);
                        (keys.len() - 1) as u32
                    });
                    poly.push(id);
                }
                super::fan(&poly, &mut indices);
            }
            _ => {}
        }
    }
    if indices.is_empty() {
        return Err(LoadError::invalid(&Location::file(file), "the OBJ file has no faces"));
    }
    let positions = keys.iter().map(|k| vs[k.0]).collect();
    let normals = keys.iter().all(|k| k.2.is_some()).then(|| keys.iter().map(|k| vns[k.2.unwrap()]).collect());
    let uvs = keys.iter().all(|k| k.1.is_some()).then(|| keys.iter().map(|k| vts[k.1.unwrap()]).collect());
    Ok(TriangleMesh { positions, normals, uvs, indices, ..Default::default() })
}
