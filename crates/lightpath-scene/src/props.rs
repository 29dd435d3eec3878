//! Typed plugin parameters (`<integer>`, `<float>`, `<rgb>`, `<transform>`, …) with Mitsuba's
//! rule that every given parameter must be used: leftovers are "unknown parameter" errors.

use crate::error::{LoadError, Location, Result};
use crate::spectrum::Spectrum;
use crate::xml::{Attr, Elem};
use glam::{DMat4, DVec3};
use std::cell::Cell;

/// A parameter value.
#[derive(Clone, Debug)]
pub enum Value {
    Integer(i64),
    Float(f64),
    Boolean(bool),
    String(String),
    Rgb([f64; 3]),
    Spectrum(Spectrum),
    Point(DVec3),
    Vector(DVec3),
    Transform(DMat4),
}

impl Value {
    /// The tag name of the value's type, for messages.
    pub fn kind(&self) -> &'static str {
        match self {
            Value::Integer(_) => "integer",
            Value::Float(_) => "float",
            Value::Boolean(_) => "boolean",
            Value::String(_) => "string",
            Value::Rgb(_) => "rgb",
            Value::Spectrum(_) => "spectrum",
            Value::Point(_) => "point",
            Value::Vector(_) => "vector",
            Value::Transform(_) => "transform",
        }
    }
}

/// One named parameter.
#[derive(Debug)]
pub struct Prop {
    pub name: String,
    pub value: Value,
    pub loc: Location,
    /// Location of the `value` attribute (for value errors).
    pub value_loc: Location,
    used: Cell<bool>,
}

/// The parameters of one plugin element.
#[derive(Debug)]
pub struct Props {
    /// e.g. `bsdf "diffuse"`, for messages.
    pub owner: String,
    pub list: Vec<Prop>,
}

/// Splits a number list on commas and/or whitespace.
pub fn split_numbers(s: &str) -> Vec<&str> {
    s.split(|c: char| c == ',' || c.is_whitespace()).filter(|t| !t.is_empty()).collect()
}

/// Parses one finite float.
pub fn parse_float(s: &str, loc: &Location, what: &str) -> Result<f64> {
    let t = s.trim();
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(LoadError::invalid(loc, format!("{what}: non-finite number \"{t}\""))),
        Err(_) => Err(LoadError::invalid(loc, format!("{what}: invalid number \"{t}\""))),
    }
}

/// Parses a list of floats of one of the allowed lengths.
pub fn parse_floats(a: &Attr, counts: &[usize], what: &str) -> Result<Vec<f64>> {
    let toks = split_numbers(&a.value);
    if !counts.contains(&toks.len()) {
        let want: Vec<String> = counts.iter().map(|c| c.to_string()).collect();
        return Err(LoadError::invalid(
            &a.loc,
            format!("{what}: expected {} number(s), found {} in \"{}\"", want.join(" or "), toks.len(), a.value),
        ));
    }
    toks.iter().map(|t| parse_float(t, &a.loc, what)).collect()
}

/// A 3-vector given as `value="x, y, z"` or as `x`/`y`/`z` attributes (missing ones `default`).
pub fn parse_xyz(e: &Elem, default: f64, allow_single: bool) -> Result<DVec3> {
    let what = format!("<{}>", e.tag);
    if let Some(a) = e.attr("value") {
        if e.attr("x").is_some() || e.attr("y").is_some() || e.attr("z").is_some() {
            return Err(LoadError::invalid(&e.loc, format!("{what}: give either \"value\" or x/y/z, not both")));
        }
        let v = parse_floats(a, if allow_single { &[1, 3] } else { &[3] }, &what)?;
        return Ok(if v.len() == 1 { DVec3::splat(v[0]) } else { DVec3::new(v[0], v[1], v[2]) });
    }
    let c = |n: &str| -> Result<f64> {
        match e.attr(n) {
            Some(a) => parse_float(&a.value, &a.loc, &format!("{what} attribute \"{n}\"")),
            None => Ok(default),
        }
    };
    Ok(DVec3::new(c("x")?, c("y")?, c("z")?))
}

impl Props {
    pub fn new(owner: String) -> Props {
        Props { owner, list: Vec::new() }
    }

    pub fn insert(&mut self, name: String, value: Value, loc: Location, value_loc: Location) -> Result<()> {
        if let Some(p) = self.list.iter().find(|p| p.name == name) {
            return Err(LoadError::invalid(
                &loc,
                format!("parameter \"{name}\" of {} is given twice (first at line {})", self.owner, p.loc.line),
            ));
        }
        self.list.push(Prop { name, value, loc, value_loc, used: Cell::new(false) });
        Ok(())
    }

    pub fn get(&self, name: &str) -> Option<&Prop> {
        let p = self.list.iter().find(|p| p.name == name)?;
        p.used.set(true);
        Some(p)
    }

    pub fn has(&self, name: &str) -> bool {
        self.list.iter().any(|p| p.name == name)
    }

    fn wrong_type(&self, p: &Prop, want: &str) -> LoadError {
        LoadError::invalid(
            &p.loc,
            format!(
                "parameter \"{}\" of {} has the wrong type: expected {want}, found <{}>",
                p.name,
                self.owner,
                p.value.kind()
            ),
        )
    }

    pub fn int(&self, name: &str) -> Result<Option<i64>> {
        match self.get(name) {
            None => Ok(None),
            Some(p) => match &p.value {
                Value::Integer(v) => Ok(Some(*v)),
                _ => Err(self.wrong_type(p, "<integer>")),
            },
        }
    }

    /// A non-negative integer that fits in u32.
    pub fn uint(&self, name: &str, default: u32) -> Result<u32> {
        match self.int(name)? {
            None => Ok(default),
            Some(v) => u32::try_from(v).map_err(|_| {
                let p = self.get(name).unwrap();
                LoadError::invalid(
                    &p.value_loc,
                    format!("parameter \"{name}\" of {} must be a non-negative integer, found {v}", self.owner),
                )
            }),
        }
    }

    pub fn float(&self, name: &str) -> Result<Option<f64>> {
        match self.get(name) {
            None => Ok(None),
            Some(p) => match &p.value {
                Value::Float(v) => Ok(Some(*v)),
                Value::Integer(v) => Ok(Some(*v as f64)),
                _ => Err(self.wrong_type(p, "<float>")),
            },
        }
    }

    pub fn float_or(&self, name: &str, default: f64) -> Result<f64> {
        Ok(self.float(name)?.unwrap_or(default))
    }

    pub fn bool_or(&self, name: &str, default: bool) -> Result<bool> {
        match self.get(name) {
            None => Ok(default),
            Some(p) => match &p.value {
                Value::Boolean(v) => Ok(*v),
                _ => Err(self.wrong_type(p, "<boolean>")),
            },
        }
    }

    pub fn string(&self, name: &str) -> Result<Option<(&str, &Prop)>> {
        match self.get(name) {
            None => Ok(None),
            Some(p) => match &p.value {
                Value::String(s) => Ok(Some((s.as_str(), p))),
                _ => Err(self.wrong_type(p, "<string>")),
            },
        }
    }

    pub fn point(&self, name: &str) -> Result<Option<DVec3>> {
        match self.get(name) {
            None => Ok(None),
            Some(p) => match &p.value {
                Value::Point(v) | Value::Vector(v) => Ok(Some(*v)),
                _ => Err(self.wrong_type(p, "<point>")),
            },
        }
    }

    pub fn transform(&self, name: &str) -> Result<Option<DMat4>> {
        match self.get(name) {
            None => Ok(None),
            Some(p) => match &p.value {
                Value::Transform(m) => Ok(Some(*m)),
                _ => Err(self.wrong_type(p, "<transform>")),
            },
        }
    }

    /// Errors on the first parameter nobody asked for.
    pub fn finish(&self, accepted: &[&str]) -> Result<()> {
        if let Some(p) = self.list.iter().find(|p| !p.used.get()) {
            return Err(LoadError::invalid(
                &p.loc,
                format!(
                    "unknown parameter \"{}\" for {} (accepted: {})",
                    p.name,
                    self.owner,
                    if accepted.is_empty() { "none".to_string() } else { accepted.join(", ") }
                ),
            ));
        }
        Ok(())
    }
}
