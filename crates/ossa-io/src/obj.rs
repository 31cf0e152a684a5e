//! Wavefront OBJ import: meshes without a skin, ready to be bound (`ossa bind`).
//!
//! - `v x y z` (extra numbers, such as a `w` or vertex colours, are ignored), `vn x y z`, and
//!   `f` with `v`, `v/vt`, `v//vn` or `v/vt/vn` corners (1-based, negative = relative to the end);
//!   polygons are triangulated as fans. `vt`, `s`, `usemtl`, `mtllib`, lines and points are
//!   skipped.
//! - Every `o` or `g` group with faces becomes its own mesh, named by the group (primitive 0);
//!   faces before any group make a mesh named after the file. Each mesh has its own vertices: one
//!   per distinct (position, normal) corner pair. Normals are kept when every corner of the mesh
//!   has one, else computed.
//! - A skeleton cannot be empty ([`ossa_model::skeleton::Skeleton`] refuses zero bones), so the
//!   document has one fixed bone, `root`, at the origin, and every mesh follows it rigidly (mesh
//!   space = world space) until it is bound.
//!
//! Errors name the file and the line. Counts are checked against [`MAX_OBJ_VALUES`] before they
//! grow, so a file cannot ask for more memory than its own size warrants.

use std::collections::HashMap;
use std::path::Path;

use glam::Vec3;
use ossa_model::document::Document;
use ossa_model::joint::Joint;
use ossa_model::mesh::{Geometry, SkinnedMesh};
use ossa_model::skeleton::{Bone, Skeleton};

use crate::IoError;

/// The most positions, normals or face corners an OBJ file may have (each).
pub const MAX_OBJ_VALUES: usize = 1 << 24;

/// The name of the one bone of an OBJ document.
pub const ROOT_BONE: &str = "root";

/// Loads the `.obj` file at `path`.
pub fn load(path: &Path) -> Result<Document, IoError> {
    let source = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| IoError::new(&source, format!("cannot read: {e}")))?;
    let name = path.file_stem().and_then(|s| s.to_str()).unwrap_or("obj");
    parse(&text, &source, name)
}

/// Parses OBJ `text`; `source` names the file in errors, `name` is the document's name (and the
/// name of a mesh outside any group).
pub fn parse(text: &str, source: &str, name: &str) -> Result<Document, IoError> {
    let mut reader = Reader::new(name);
    for (number, line) in text.lines().enumerate() {
        reader
            .line(line)
            .map_err(|e| IoError::new(source, format!("line {}: {e}", number + 1)))?;
    }
    let meshes = reader.finish().map_err(|e| IoError::new(source, e))?;
    let root = Bone::new(ROOT_BONE, None, Vec3::ZERO, Joint::Fixed);
    let skeleton = Skeleton::new(vec![root]).map_err(|e| IoError::new(source, e.to_string()))?;
    let mut doc = Document::new(name, skeleton);
    doc.meshes = meshes;
    Ok(doc)
}

/// A group's faces: corners as (position, normal) indices into the file's lists.
#[derive(Default)]
struct Group {
    name: String,
    corners: Vec<(usize, Option<usize>)>,
}

/// The state of a parse: the file's positions and normals and the groups so far.
struct Reader {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    groups: Vec<Group>,
    corner_count: usize,
}

impl Reader {
    fn new(name: &str) -> Reader {
        Reader {
            positions: Vec::new(),
            normals: Vec::new(),
            groups: vec![Group {
                name: name.to_string(),
                corners: Vec::new(),
            }],
            corner_count: 0,
        }
    }

    /// Reads one line.
    fn line(&mut self, line: &str) -> Result<(), String> {
        let line = line.split('#').next().unwrap_or("").trim();
        let mut words = line.split_whitespace();
        let Some(keyword) = words.next() else {
            return Ok(());
        };
        match keyword {
            "v" => push_checked(&mut self.positions, vector(words, "v")?),
            "vn" => push_checked(&mut self.normals, vector(words, "vn")?),
            "f" => self.face(words),
            "o" | "g" => {
                let name = line[keyword.len()..].trim();
                self.groups.push(Group {
                    name: if name.is_empty() {
                        "group".into()
                    } else {
                        name.into()
                    },
                    corners: Vec::new(),
                });
                Ok(())
            }
            "vt" | "vp" | "s" | "usemtl" | "mtllib" | "l" | "p" | "cstype" | "deg" | "curv"
            | "surf" | "parm" | "end" => Ok(()),
            other => Err(format!("unknown statement '{other}'")),
        }
    }

    /// Reads a face's corners and appends its fan triangles to the current group.
    fn face<'a>(&mut self, words: impl Iterator<Item = &'a str>) -> Result<(), String> {
        let corners = words
            .map(|w| self.corner(w))
            .collect::<Result<Vec<_>, String>>()?;
        if corners.len() < 3 {
            return Err(format!(
                "a face needs at least 3 corners, this one has {}",
                corners.len()
            ));
        }
        self.corner_count += 3 * (corners.len() - 2);
        if self.corner_count > MAX_OBJ_VALUES {
            return Err(format!(
                "more than {MAX_OBJ_VALUES} triangle corners (refused)"
            ));
        }
        let group = self.groups.last_mut().ok_or("no group")?;
        for k in 1..corners.len() - 1 {
            group
                .corners
                .extend_from_slice(&[corners[0], corners[k], corners[k + 1]]);
        }
        Ok(())
    }

    /// One face corner `v`, `v/vt`, `v//vn` or `v/vt/vn`.
    fn corner(&self, word: &str) -> Result<(usize, Option<usize>), String> {
        let mut parts = word.split('/');
        let v = resolve(parts.next().unwrap_or(""), self.positions.len(), "position")?;
        let _texture = parts.next();
        let n = match parts.next() {
            Some(n) if !n.is_empty() => Some(resolve(n, self.normals.len(), "normal")?),
            _ => None,
        };
        Ok((v, n))
    }

    /// The meshes of the groups that have faces.
    fn finish(self) -> Result<Vec<SkinnedMesh>, String> {
        self.groups
            .iter()
            .filter(|g| !g.corners.is_empty())
            .map(|g| {
                SkinnedMesh::rigid(&g.name, 0, 0, self.geometry(g))
                    .map_err(|e| format!("mesh '{}': {e}", g.name))
            })
            .collect()
    }

    /// The group's own vertex list (one vertex per distinct corner) and triangles.
    fn geometry(&self, group: &Group) -> Geometry {
        let mut index_of: HashMap<(usize, Option<usize>), u32> = HashMap::new();
        let mut corners: Vec<(usize, Option<usize>)> = Vec::new();
        let indices = group
            .corners
            .iter()
            .map(|&c| {
                *index_of.entry(c).or_insert_with(|| {
                    corners.push(c);
                    (corners.len() - 1) as u32
                })
            })
            .collect();
        let normals = corners
            .iter()
            .map(|&(_, n)| n.map(|n| self.normals[n]))
            .collect::<Option<Vec<Vec3>>>();
        Geometry {
            positions: corners.iter().map(|&(v, _)| self.positions[v]).collect(),
            normals,
            indices,
        }
    }
}

/// Appends `value`, refusing to grow past [`MAX_OBJ_VALUES`].
fn push_checked(list: &mut Vec<Vec3>, value: Vec3) -> Result<(), String> {
    if list.len() >= MAX_OBJ_VALUES {
        return Err(format!("more than {MAX_OBJ_VALUES} vectors (refused)"));
    }
    list.push(value);
    Ok(())
}

/// Three finite numbers (more are ignored).
fn vector<'a>(mut words: impl Iterator<Item = &'a str>, what: &str) -> Result<Vec3, String> {
    let mut c = [0.0f32; 3];
    for (k, slot) in c.iter_mut().enumerate() {
        let word = words
            .next()
            .ok_or_else(|| format!("'{what}' needs 3 numbers, found {k}"))?;
        *slot = word
            .parse::<f32>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| format!("'{word}' is not a finite number"))?;
    }
    Ok(Vec3::from(c))
}

/// A 1-based (or negative, relative) OBJ index into a list of `len` entries, 0-based.
fn resolve(word: &str, len: usize, what: &str) -> Result<usize, String> {
    let i: i64 = word
        .parse()
        .map_err(|_| format!("'{word}' is not a {what} index"))?;
    let resolved = if i > 0 {
        Some(i as usize - 1)
    } else if i < 0 {
        len.checked_sub(i.unsigned_abs() as usize)
    } else {
        None
    };
    resolved
        .filter(|&r| r < len)
        .ok_or_else(|| format!("{what} index {i} is out of range (there are {len} so far)"))
}

#[cfg(test)]
mod tests {
    use super::*;

    const QUAD: &str = "# a quad and a triangle\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\n\
        o quad\nf 1//1 2//1 3//1 4//1\ng tri\nf -4 -3 -1\n";

    #[test]
    fn groups_become_meshes_and_polygons_fans() {
        let doc = parse(QUAD, "q.obj", "q").unwrap();
        assert_eq!(doc.skeleton.len(), 1);
        assert_eq!(doc.skeleton.bones()[0].name, ROOT_BONE);
        assert_eq!(doc.meshes.len(), 2);
        let quad = &doc.meshes[0];
        assert_eq!((quad.name.as_str(), quad.vertex_count()), ("quad", 4));
        assert_eq!(quad.indices(), &[0, 1, 2, 0, 2, 3]);
        assert!(!quad.computed_normals());
        assert!(!quad.is_skinned());
        let tri = &doc.meshes[1];
        assert_eq!(tri.name, "tri");
        assert_eq!(tri.positions(), &[Vec3::ZERO, Vec3::X, Vec3::Y]);
        assert!(tri.computed_normals());
    }

    #[test]
    fn bad_lines_are_named() {
        let cases = [
            ("v 0 0\n", "line 1: 'v' needs 3 numbers, found 2"),
            (
                "v 0 0 0\nv 1 0 0\nf 1 2 3\n",
                "line 3: position index 3 is out of range",
            ),
            (
                "v 0 0 0\nf 1 1\n",
                "line 2: a face needs at least 3 corners",
            ),
            ("v 0 nan 0\n", "line 1: 'nan' is not a finite number"),
            (
                "v 0 0 0\n\nf 0 1 1\n",
                "line 3: position index 0 is out of range",
            ),
            ("bogus 1\n", "line 1: unknown statement 'bogus'"),
            (
                "v 0 0 0\nf 1/1/x 1 1\n",
                "line 2: 'x' is not a normal index",
            ),
        ];
        for (text, expected) in cases {
            let e = parse(text, "bad.obj", "bad").unwrap_err();
            assert_eq!(e.file, "bad.obj");
            assert!(e.message.starts_with(expected), "{text:?}: {}", e.message);
        }
    }
}
