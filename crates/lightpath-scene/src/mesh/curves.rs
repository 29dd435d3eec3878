//! Mitsuba 3's curve files (`bsplinecurve`, `linearcurve`): one control point per line as
//! `x y z radius`, an empty line ending a curve. A B-spline curve needs at least four
//! points (it has n − 3 segments), a linear one two (n − 1).

use crate::error::{LoadError, Location, Result};
use glam::DVec3;
use std::path::Path;

/// One curve's control points and their radii.
pub type ControlPoints = Vec<(DVec3, f32)>;

/// The curves of a file's `text`; `min_points` is what one curve needs (4 for B-splines).
pub fn parse_curves(text: &str, path: &Path, min_points: usize) -> Result<Vec<ControlPoints>> {
    let mut curves = Vec::new();
    let mut current: ControlPoints = Vec::new();
    let mut started = 1;
    let mut finish = |current: &mut ControlPoints, line: usize| -> Result<()> {
        if !current.is_empty() && current.len() < min_points {
            return Err(LoadError::parse(
                Location::new(path, line as u32, 1),
                format!("a curve needs at least {min_points} control points, this one has {}", current.len()),
            ));
        }
        if !current.is_empty() {
            curves.push(std::mem::take(current));
        }
        Ok(())
    };
    for (i, line) in text.lines().enumerate() {
        let n = i + 1;
        let fields: Vec<&str> = line.split_whitespace().collect();
        if fields.is_empty() {
            finish(&mut current, started)?;
            started = n + 1;
            continue;
        }
        let values: Option<Vec<f64>> = fields.iter().map(|f| f.parse::<f64>().ok()).collect();
        let at = || Location::new(path, n as u32, 1);
        match values.as_deref() {
            Some(&[x, y, z, r]) if [x, y, z, r].iter().all(|v| v.is_finite()) && r >= 0.0 => {
                current.push((DVec3::new(x, y, z), r as f32))
            }
            Some(&[_, _, _, _]) => {
                return Err(LoadError::parse(at(), "a control point needs finite coordinates and a radius ≥ 0"))
            }
            _ => return Err(LoadError::parse(at(), format!("expected \"x y z radius\", found \"{}\"", line.trim()))),
        }
    }
    finish(&mut current, started)?;
    if curves.is_empty() {
        return Err(LoadError::parse(Location::file(path), "the curve file has no control points"));
    }
    Ok(curves)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curves_end_at_empty_lines_and_errors_name_the_line() {
        let text =
            "0 0 0 0.1\n0 1 0 0.1\n0 2 0 0.2\n0 3 0 0.1\n\n\n1 0 0 0.1\n1 1 0 0.1\n1 2 0 0.1\n1 3 0 0.1\n1 4 0 0.3";
        let c = parse_curves(text, Path::new("c.txt"), 4).unwrap();
        assert_eq!(c.len(), 2);
        assert_eq!((c[0].len(), c[1].len()), (4, 5));
        assert_eq!(c[1][4], (DVec3::new(1.0, 4.0, 0.0), 0.3));
        let e = parse_curves("0 0 0 1\n0 1 0 1\n\n", Path::new("c.txt"), 4).unwrap_err();
        assert!(e.to_string().contains("c.txt:1") && e.to_string().contains("at least 4"), "{e}");
        assert!(parse_curves("0 0 0 1\n0 1 0 1\n", Path::new("c.txt"), 2).is_ok());
        let e = parse_curves("0 0 0 1\n0 1 nan 1\n", Path::new("c.txt"), 2).unwrap_err();
        assert!(e.to_string().contains("c.txt:2"), "{e}");
        let e = parse_curves("0 0 0\n", Path::new("c.txt"), 2).unwrap_err();
        assert!(e.to_string().contains("c.txt:1") && e.to_string().contains("x y z radius"), "{e}");
        assert!(parse_curves("\n\n", Path::new("c.txt"), 2).is_err());
    }
}
