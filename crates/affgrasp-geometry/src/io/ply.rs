//! PLY: read with ply-rs-bw (ASCII and binary); written by hand as binary little endian.

use super::{malformed, read_file};
use crate::{GeometryError, Point, Vector};
use ply_rs_bw::parser::Parser;
use ply_rs_bw::ply::{DefaultElement, Property};
use std::path::Path;

/// What a PLY file holds: vertices, and where present normals, per-vertex labels and faces.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlyData {
    /// Vertex positions (the `x`, `y`, `z` properties), in the file's units (metres in affgrasp's files).
    pub points: Vec<Point>,
    /// Per-vertex normals (`nx`, `ny`, `nz`), when the file has them.
    pub normals: Option<Vec<Vector>>,
    /// The per-vertex `label` property (affordance ids in affgrasp's files).
    pub labels: Option<Vec<u8>>,
    /// Triangles (polygons are fanned).
    pub faces: Option<Vec<[u32; 3]>>,
    /// Extra per-vertex float properties to write, by name (e.g. affordance scores).
    pub scalars: Vec<(String, Vec<f32>)>,
}

/// Reads a PLY file.
pub fn read_ply(path: impl AsRef<Path>) -> Result<PlyData, GeometryError> {
    let path = path.as_ref();
    parse_ply(&read_file(path)?, path)
}

/// Parses a PLY file's bytes; `path` names the file in error messages.
pub fn parse_ply(bytes: &[u8], path: &Path) -> Result<PlyData, GeometryError> {
    let ply = Parser::<DefaultElement>::new()
        .read_ply(&mut &bytes[..])
        .map_err(|e| malformed(path, "PLY", parser_error_sentence(&e.to_string())))?;
    let vertices = ply.payload.get("vertex").ok_or_else(|| malformed(path, "PLY", "no `vertex` element"))?;
    let mut out = PlyData::default();
    let scalar = |v: &DefaultElement, key: &str, i: usize| -> Result<Option<f64>, GeometryError> {
        match v.get(key) {
            None => Ok(None),
            Some(p) => match p.to_f32_lossy() {
                Some(_) => Ok(Some(as_f64(p))),
                None => Err(malformed(path, "PLY", format!("vertex {i}: property `{key}` is a list"))),
            },
        }
    };
    let has_normals = vertices.first().is_some_and(|v| v.contains_key("nx"));
    let has_labels = vertices.first().is_some_and(|v| v.contains_key("label"));
    let mut normals = Vec::new();
    let mut labels = Vec::new();
    for (i, v) in vertices.iter().enumerate() {
        let coord = |k| scalar(v, k, i)?.ok_or_else(|| malformed(path, "PLY", format!("vertex {i} lacks `{k}`")));
        out.points.push(Point::new(coord("x")?, coord("y")?, coord("z")?));
        if has_normals {
            let n = |k| scalar(v, k, i).map(|x| x.unwrap_or(0.0));
            normals.push(Vector::new(n("nx")?, n("ny")?, n("nz")?));
        }
        if has_labels {
            let l = scalar(v, "label", i)?.unwrap_or(0.0);
            if !(0.0..=255.0).contains(&l) || l.fract() != 0.0 {
                return Err(malformed(path, "PLY", format!("vertex {i}: label {l} is not a byte")));
            }
            labels.push(l as u8);
        }
    }
    out.normals = has_normals.then_some(normals);
    out.labels = has_labels.then_some(labels);
    if let Some(faces) = ply.payload.get("face") {
        let mut tris = Vec::with_capacity(faces.len());
        for (i, f) in faces.iter().enumerate() {
            let list = f
                .get("vertex_indices")
                .or_else(|| f.get("vertex_index"))
                .and_then(Property::to_u32_list)
                .ok_or_else(|| malformed(path, "PLY", format!("face {i} lacks a vertex_indices list")))?;
            if list.len() < 3 {
                return Err(malformed(path, "PLY", format!("face {i} has {} vertices", list.len())));
            }
            for k in 1..list.len() - 1 {
                tris.push([list[0], list[k], list[k + 1]]);
            }
        }
        out.faces = Some(tris);
    }
    Ok(out)
}

/// ply-rs-bw's error as one line: its `Line N: what.` summary, the offending line, and what the
/// parser expected instead of its grammar's debug dump (`ParseError { … ExpectedSet { … } }`).
fn parser_error_sentence(message: &str) -> String {
    let mut lines = message.lines().map(str::trim);
    let mut sentence = lines.next().unwrap_or("unreadable").trim_end_matches('.').to_string();
    for line in lines {
        if let Some(text) = line.strip_prefix("String: '") {
            let text = text.trim_end_matches('\'').trim();
            if !text.is_empty() {
                sentence.push_str(&format!(" (`{}`)", text.chars().take(80).collect::<String>()));
            }
        } else if let Some(detail) = line.strip_prefix("Error: ") {
            sentence.push_str(": ");
            sentence.push_str(&expected_set(detail).unwrap_or_else(|| detail.trim_end_matches('.').to_string()));
        }
    }
    if let Some(rest) = sentence.strip_prefix("Line ") {
        sentence = format!("line {rest}");
    }
    sentence
}

/// `expected one of a, b, c at column N` from the grammar's `ParseError { location: LineCol {
/// column: N, .. }, expected: ExpectedSet { expected: {"\"a\"", ..} } }`.
fn expected_set(detail: &str) -> Option<String> {
    let column = detail.split("column: ").nth(1)?.split(|c: char| !c.is_ascii_digit()).next()?;
    let set = detail.split("expected: {").nth(1)?.split('}').next()?;
    let items: Vec<String> = set
        .split(", ")
        .map(|item| item.trim_matches('"').trim_matches('\\').trim_matches('"').to_string())
        .filter(|i| !i.is_empty() && !i.starts_with('['))
        .collect();
    Some(format!("at column {column} expected one of {}", items.join(", ")))
}

fn as_f64(p: &Property) -> f64 {
    match p {
        Property::Double(v) => *v,
        other => other.to_f32_lossy().map(f64::from).unwrap_or(f64::NAN),
    }
}

/// Writes `data` as a binary little-endian PLY: float x y z, optional float nx ny nz, optional
/// uchar label, the named float scalars, and optional triangle faces.
pub fn write_ply(path: impl AsRef<Path>, data: &PlyData) -> Result<(), GeometryError> {
    let path = path.as_ref();
    let n = data.points.len();
    let check = |what: &str, len: usize| {
        if len == n {
            Ok(())
        } else {
            Err(GeometryError::Parameter { name: "ply", reason: format!("{len} {what} for {n} vertices") })
        }
    };
    if let Some(v) = &data.normals {
        check("normals", v.len())?;
    }
    if let Some(v) = &data.labels {
        check("labels", v.len())?;
    }
    for (name, v) in &data.scalars {
        check(name, v.len())?;
    }
    let mut header = format!("ply\nformat binary_little_endian 1.0\ncomment affgrasp, metres\nelement vertex {n}\n");
    header.push_str("property float x\nproperty float y\nproperty float z\n");
    if data.normals.is_some() {
        header.push_str("property float nx\nproperty float ny\nproperty float nz\n");
    }
    if data.labels.is_some() {
        header.push_str("property uchar label\n");
    }
    for (name, _) in &data.scalars {
        header.push_str(&format!("property float {name}\n"));
    }
    if let Some(f) = &data.faces {
        header.push_str(&format!("element face {}\nproperty list uchar uint vertex_indices\n", f.len()));
    }
    header.push_str("end_header\n");
    let mut buf = Vec::with_capacity(header.len() + n * 32);
    buf.extend_from_slice(header.as_bytes());
    for i in 0..n {
        let p = data.points[i];
        for c in [p.x, p.y, p.z] {
            buf.extend_from_slice(&(c as f32).to_le_bytes());
        }
        if let Some(normals) = &data.normals {
            for c in normals[i].iter() {
                buf.extend_from_slice(&(*c as f32).to_le_bytes());
            }
        }
        if let Some(labels) = &data.labels {
            buf.push(labels[i]);
        }
        for (_, v) in &data.scalars {
            buf.extend_from_slice(&v[i].to_le_bytes());
        }
    }
    if let Some(faces) = &data.faces {
        for f in faces {
            buf.push(3);
            for &v in f {
                buf.extend_from_slice(&v.to_le_bytes());
            }
        }
    }
    let io = |source| GeometryError::Io { path: path.to_path_buf(), source };
    super::write_atomically(path, &buf).map_err(io)
}
