//! Reads Mitsuba XML into an owned element tree: `<include>` is expanded in place, `<default>`
//! and `<path>` are consumed, and `$name` references in attribute values are substituted.
//! Every element and attribute keeps its file, line and column for error messages.

use crate::error::{ErrorKind, LoadError, Location, Result};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// An attribute with its (substituted) value.
#[derive(Clone, Debug)]
pub struct Attr {
    pub name: String,
    pub value: String,
    pub loc: Location,
}

/// An element of the scene tree.
#[derive(Clone, Debug)]
pub struct Elem {
    pub tag: String,
    pub attrs: Vec<Attr>,
    pub children: Vec<Elem>,
    pub loc: Location,
    /// Folder of the file the element came from (relative file names resolve here first).
    pub dir: PathBuf,
}

impl Elem {
    pub fn attr(&self, name: &str) -> Option<&Attr> {
        self.attrs.iter().find(|a| a.name == name)
    }
    pub fn attr_value(&self, name: &str) -> Option<&str> {
        self.attr(name).map(|a| a.value.as_str())
    }
    /// The attribute, or an error naming the element.
    pub fn require(&self, name: &str) -> Result<&Attr> {
        self.attr(name)
            .ok_or_else(|| LoadError::invalid(&self.loc, format!("<{}> is missing the \"{name}\" attribute", self.tag)))
    }
    /// Errors on any attribute not in `allowed`.
    pub fn check_attrs(&self, allowed: &[&str]) -> Result<()> {
        for a in &self.attrs {
            if !allowed.contains(&a.name.as_str()) {
                return Err(LoadError::invalid(
                    &a.loc,
                    format!(
                        "unexpected attribute \"{}\" on <{}> (allowed: {})",
                        a.name,
                        self.tag,
                        if allowed.is_empty() { "none".to_string() } else { allowed.join(", ") }
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// The parsed scene: the root `<scene>`'s children with includes spliced in.
pub struct Tree {
    pub root: Elem,
    /// Search folders from `<path>` elements, in order.
    pub paths: Vec<PathBuf>,
    pub warnings: Vec<String>,
}

struct Builder {
    defines: HashMap<String, String>,
    used_defines: std::collections::HashSet<String>,
    params: HashMap<String, String>,
    include_stack: Vec<PathBuf>,
    paths: Vec<PathBuf>,
    warnings: Vec<String>,
}

/// Line and column of byte offsets in a document's text, from its line starts found once
/// (roxmltree's own `text_pos_at` scans the text from its start on every call, which made
/// loading quadratic in the file's size: 2 s for 3000 shapes).
struct Lines<'a> {
    text: &'a str,
    starts: Vec<usize>,
}

impl<'a> Lines<'a> {
    fn new(text: &'a str) -> Lines<'a> {
        let starts = std::iter::once(0).chain(text.match_indices('\n').map(|(i, _)| i + 1)).collect();
        Lines { text, starts }
    }

    /// The location of byte `pos`: 1-based line, and 1-based column in characters (as
    /// roxmltree counts them).
    fn loc(&self, file: &Path, pos: usize) -> Location {
        let pos = pos.min(self.text.len());
        let line = self.starts.partition_point(|&s| s <= pos);
        let start = self.starts[line - 1];
        let col = self.text.get(start..pos).map_or(pos - start, |t| t.chars().count());
        Location::new(file, line as u32, col as u32 + 1)
    }
}

/// Parses XML text; `file` names it in messages, `dir` is where relative names resolve.
pub fn parse_tree(text: &str, file: &Path, dir: &Path, defines: &[(String, String)]) -> Result<Tree> {
    let mut b = Builder {
        defines: defines.iter().cloned().collect(),
        used_defines: Default::default(),
        params: HashMap::new(),
        include_stack: vec![file.to_path_buf()],
        paths: Vec::new(),
        warnings: Vec::new(),
    };
    let doc = parse_doc(text, file)?;
    let lines = Lines::new(text);
    let root = doc.root_element();
    let root_loc = lines.loc(file, root.range().start);
    if root.tag_name().name() != "scene" {
        return Err(LoadError::invalid(
            &root_loc,
            format!("the root element must be <scene>, found <{}>", root.tag_name().name()),
        ));
    }
    let mut scene = b.convert_shallow(&lines, root, file, dir)?;
    check_version(&scene)?;
    scene.children = b.convert_children(&lines, root, file, dir)?;
    for (k, _) in defines {
        if !b.used_defines.contains(k) && !b.params_declared(k) {
            b.warnings.push(format!(
                "parameter \"{k}\" was given but the scene has no <default name=\"{k}\"> and never uses ${k}"
            ));
        }
    }
    Ok(Tree { root: scene, paths: b.paths, warnings: b.warnings })
}

fn check_version(scene: &Elem) -> Result<()> {
    let v = scene.require("version")?;
    let ok = v.value.split('.').count() == 3 && v.value.split('.').all(|p| p.parse::<u32>().is_ok());
    if !ok {
        return Err(LoadError::invalid(
            &v.loc,
            format!("invalid scene version \"{}\" (expected e.g. \"3.0.0\")", v.value),
        ));
    }
    Ok(())
}

fn parse_doc<'a>(text: &'a str, file: &Path) -> Result<roxmltree::Document<'a>> {
    roxmltree::Document::parse(text).map_err(|e| {
        let p = e.pos();
        LoadError::parse(Location::new(file, p.row, p.col), format!("malformed XML: {e}"))
    })
}

impl Builder {
    fn params_declared(&self, k: &str) -> bool {
        self.params.contains_key(k)
    }

    fn substitute(&mut self, value: &str, loc: &Location) -> Result<String> {
        if !value.contains('$') {
            return Ok(value.to_string());
        }
        let mut out = String::new();
        let mut rest = value;
        while let Some(i) = rest.find('$') {
            out.push_str(&rest[..i]);
            let after = &rest[i + 1..];
            let n = after.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).unwrap_or(after.len());
            if n == 0 {
                return Err(LoadError::invalid(loc, format!("stray '$' in \"{value}\" (expected $name)")));
            }
            let name = &after[..n];
            let v = if let Some(v) = self.defines.get(name) {
                self.used_defines.insert(name.to_string());
                v.clone()
            } else if let Some(v) = self.params.get(name) {
                v.clone()
            } else {
                return Err(LoadError::invalid(
                    loc,
                    format!("undefined parameter \"${name}\" (declare it with <default name=\"{name}\" value=\"...\"/> or pass it as a define)"),
                ));
            };
            out.push_str(&v);
            rest = &after[n..];
        }
        out.push_str(rest);
        Ok(out)
    }

    fn convert_shallow(&mut self, lines: &Lines, node: roxmltree::Node, file: &Path, dir: &Path) -> Result<Elem> {
        let loc = lines.loc(file, node.range().start);
        let mut attrs = Vec::new();
        for a in node.attributes() {
            let aloc = lines.loc(file, a.range().start);
            let value = self.substitute(a.value(), &aloc)?;
            attrs.push(Attr { name: a.name().to_string(), value, loc: aloc });
        }
        Ok(Elem { tag: node.tag_name().name().to_string(), attrs, children: Vec::new(), loc, dir: dir.to_path_buf() })
    }

    fn convert_children(&mut self, lines: &Lines, node: roxmltree::Node, file: &Path, dir: &Path) -> Result<Vec<Elem>> {
        let mut out = Vec::new();
        for child in node.children() {
            if child.is_text() {
                let t = child.text().unwrap_or("");
                if !t.trim().is_empty() {
                    let loc = lines.loc(file, child.range().start);
                    return Err(LoadError::invalid(
                        &loc,
                        format!("unexpected text \"{}\" inside <{}>", t.trim(), node.tag_name().name()),
                    ));
                }
                continue;
            }
            if !child.is_element() {
                continue;
            }
            let mut e = self.convert_shallow(lines, child, file, dir)?;
            match e.tag.as_str() {
                "default" => {
                    e.check_attrs(&["name", "value"])?;
                    let name = e.require("name")?.value.clone();
                    let value = e.require("value")?.value.clone();
                    if !child.children().all(|c| !c.is_element()) {
                        return Err(LoadError::invalid(&e.loc, "<default> cannot have children"));
                    }
                    self.params.insert(name, value);
                }
                "path" => {
                    e.check_attrs(&["value"])?;
                    let v = e.require("value")?.value.clone();
                    let p = Path::new(&v);
                    let p = if p.is_absolute() { p.to_path_buf() } else { dir.join(p) };
                    self.paths.push(p);
                }
                "include" => {
                    e.check_attrs(&["filename"])?;
                    let fa = e.require("filename")?.clone();
                    let included = self.include(&fa, dir)?;
                    out.extend(included);
                }
                _ => {
                    e.children = self.convert_children(lines, child, file, dir)?;
                    out.push(e);
                }
            }
        }
        Ok(out)
    }

    fn include(&mut self, fa: &Attr, dir: &Path) -> Result<Vec<Elem>> {
        let path = resolve_path(&fa.value, &[dir.to_path_buf()], &self.paths).ok_or_else(|| {
            LoadError::new(ErrorKind::Io, Some(fa.loc.clone()), format!("included file \"{}\" not found", fa.value))
        })?;
        let canon = path.canonicalize().unwrap_or_else(|_| path.clone());
        if self.include_stack.iter().any(|p| p.canonicalize().unwrap_or_else(|_| p.clone()) == canon) {
            return Err(LoadError::invalid(&fa.loc, format!("recursive <include> of \"{}\"", path.display())));
        }
        let text = std::fs::read_to_string(&path).map_err(|e| LoadError::io(Some(fa.loc.clone()), &path, &e))?;
        let doc = parse_doc(&text, &path)?;
        let lines = Lines::new(&text);
        let root = doc.root_element();
        if root.tag_name().name() != "scene" {
            let loc = lines.loc(&path, root.range().start);
            return Err(LoadError::invalid(
                &loc,
                format!("an included file's root element must be <scene>, found <{}>", root.tag_name().name()),
            ));
        }
        let sub_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        self.include_stack.push(path.clone());
        let r = self.convert_children(&lines, root, &path, &sub_dir);
        self.include_stack.pop();
        r
    }
}

/// Resolves a file name: absolute as is; otherwise the first of `dirs`, then `paths`, in which
/// it exists.
pub fn resolve_path(name: &str, dirs: &[PathBuf], paths: &[PathBuf]) -> Option<PathBuf> {
    let p = Path::new(name);
    if p.is_absolute() {
        return p.exists().then(|| p.to_path_buf());
    }
    dirs.iter().chain(paths.iter()).map(|d| d.join(p)).find(|c| c.exists())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every character's line and column are roxmltree's own.
    #[test]
    fn line_index_matches_roxmltree() {
        let text = "<scene version=\"3.0.0\">\r\n  <!-- é ü 中 -->\n\n\t<shape type=\"sphere\"/>é\n</scene>";
        let doc = roxmltree::Document::parse(text).unwrap();
        let lines = Lines::new(text);
        for (pos, _) in text.char_indices().chain([(text.len(), ' ')]) {
            let want = doc.text_pos_at(pos);
            let got = lines.loc(Path::new("f"), pos);
            assert_eq!((got.line, got.column), (want.row, want.col), "at byte {pos}");
        }
    }
}
