//! A minimal reader and writer for NumPy's `.npy` format (version 1–3, C order, little endian).

use super::{malformed, read_file};
use crate::{GeometryError, Point};
use std::io::Write;
use std::path::Path;

/// Element types affgrasp reads and writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NpyDtype {
    /// `u8` (`|u1`), e.g. occupancy grids and affordance labels.
    U8,
    /// Little-endian `u16` (`<u2`).
    U16,
    /// Little-endian `i64` (`<i8`).
    I64,
    /// Little-endian `f32` (`<f4`).
    F32,
    /// Little-endian `f64` (`<f8`).
    F64,
}

impl NpyDtype {
    fn descr(self) -> &'static str {
        match self {
            NpyDtype::U8 => "|u1",
            NpyDtype::U16 => "<u2",
            NpyDtype::I64 => "<i8",
            NpyDtype::F32 => "<f4",
            NpyDtype::F64 => "<f8",
        }
    }

    fn size(self) -> usize {
        match self {
            NpyDtype::U8 => 1,
            NpyDtype::U16 => 2,
            NpyDtype::F32 => 4,
            NpyDtype::I64 | NpyDtype::F64 => 8,
        }
    }

    fn parse(descr: &str) -> Option<Self> {
        Some(match descr {
            "|u1" | "<u1" | "u1" => NpyDtype::U8,
            "<u2" => NpyDtype::U16,
            "<i8" => NpyDtype::I64,
            "<f4" => NpyDtype::F32,
            "<f8" => NpyDtype::F64,
            _ => return None,
        })
    }
}

/// An array's raw little-endian bytes with its dtype and shape.
#[derive(Debug, Clone, PartialEq)]
pub struct NpyArray {
    /// The element type.
    pub dtype: NpyDtype,
    /// The size of each axis, outermost first (C order).
    pub shape: Vec<usize>,
    /// The elements' little-endian bytes in C order: `shape.iter().product() · dtype size` bytes.
    pub data: Vec<u8>,
}

impl NpyArray {
    /// An array of `u8`.
    pub fn from_u8(shape: Vec<usize>, values: &[u8]) -> Self {
        Self { dtype: NpyDtype::U8, shape, data: values.to_vec() }
    }

    /// An array of `f32`.
    pub fn from_f32(shape: Vec<usize>, values: &[f32]) -> Self {
        Self { dtype: NpyDtype::F32, shape, data: values.iter().flat_map(|v| v.to_le_bytes()).collect() }
    }

    /// An array of `i64`.
    pub fn from_i64(shape: Vec<usize>, values: &[i64]) -> Self {
        Self { dtype: NpyDtype::I64, shape, data: values.iter().flat_map(|v| v.to_le_bytes()).collect() }
    }
}

/// Writes `array` to `path` as a version-1.0 `.npy` file.
pub fn write_npy(path: impl AsRef<Path>, array: &NpyArray) -> Result<(), GeometryError> {
    let path = path.as_ref();
    let shape = match array.shape.len() {
        1 => format!("({},)", array.shape[0]),
        _ => format!("({})", array.shape.iter().map(|d| d.to_string()).collect::<Vec<_>>().join(", ")),
    };
    let mut header = format!("{{'descr': '{}', 'fortran_order': False, 'shape': {}, }}", array.dtype.descr(), shape);
    // Magic (6) + version (2) + length (2) + header + '\n' is padded to a multiple of 64 bytes.
    let unpadded = 10 + header.len() + 1;
    header.push_str(&" ".repeat((64 - unpadded % 64) % 64));
    header.push('\n');
    let io = |source| GeometryError::Io { path: path.to_path_buf(), source };
    let mut file = super::AtomicFile::create(path).map_err(io)?;
    file.write_all(b"\x93NUMPY\x01\x00").map_err(io)?;
    file.write_all(&(header.len() as u16).to_le_bytes()).map_err(io)?;
    file.write_all(header.as_bytes()).map_err(io)?;
    file.write_all(&array.data).map_err(io)?;
    file.commit().map_err(io)
}

/// Reads an `.npy` file.
pub fn read_npy(path: impl AsRef<Path>) -> Result<NpyArray, GeometryError> {
    let path = path.as_ref();
    parse_npy(&read_file(path)?, path)
}

/// Parses an `.npy` file's bytes; `path` names the file in error messages.
pub fn parse_npy(bytes: &[u8], path: &Path) -> Result<NpyArray, GeometryError> {
    let bad = |reason: &str| malformed(path, "NPY", reason);
    if bytes.len() < 10 || &bytes[..6] != b"\x93NUMPY" {
        return Err(bad("missing the \\x93NUMPY magic"));
    }
    let (header_len, start) = match bytes[6] {
        1 => (u16::from_le_bytes([bytes[8], bytes[9]]) as usize, 10),
        2 | 3 if bytes.len() >= 12 => (u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize, 12),
        v => return Err(bad(&format!("unsupported version {v}"))),
    };
    let header = bytes.get(start..start + header_len).ok_or_else(|| bad("truncated header"))?;
    let header = std::str::from_utf8(header).map_err(|_| bad("header is not text"))?;
    let descr = dict_value(header, "descr").ok_or_else(|| bad("header lacks 'descr'"))?;
    let descr = descr.trim_matches(|c| c == '\'' || c == '"');
    let dtype = NpyDtype::parse(descr).ok_or_else(|| bad(&format!("unsupported dtype {descr}")))?;
    if dict_value(header, "fortran_order").is_some_and(|v| v.starts_with("True")) {
        return Err(bad("Fortran-ordered arrays are not supported"));
    }
    let shape_text = dict_value(header, "shape").ok_or_else(|| bad("header lacks 'shape'"))?;
    let shape: Vec<usize> = shape_text
        .trim_start_matches('(')
        .split(')')
        .next()
        .unwrap_or("")
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| s.parse::<usize>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad(&format!("bad shape {shape_text}")))?;
    let data = &bytes[start + header_len..];
    let needed = shape.iter().try_fold(dtype.size(), |bytes, &axis| bytes.checked_mul(axis));
    match needed {
        Some(n) if n == data.len() => {}
        Some(n) if n < data.len() => {
            return Err(bad(&format!("{} bytes after the data of shape {shape:?} ({n} bytes)", data.len() - n)));
        }
        needs => {
            let needs = needs.map_or("more than 2^64".to_string(), |n| n.to_string());
            return Err(bad(&format!("truncated data: shape {shape:?} needs {needs} bytes, the file has {}", data.len())));
        }
    }
    Ok(NpyArray { dtype, shape, data: data.to_vec() })
}

/// Reads an N×3 float32/float64 `.npy` file as points.
pub fn read_npy_points(path: impl AsRef<Path>) -> Result<Vec<Point>, GeometryError> {
    let path = path.as_ref();
    points(read_npy(path)?, path)
}

/// The rows of an N×3 float array as points; `path` names its file in error messages.
pub(super) fn points(array: NpyArray, path: &Path) -> Result<Vec<Point>, GeometryError> {
    if array.shape.len() != 2 || array.shape[1] != 3 {
        return Err(GeometryError::Shape { shape: array.shape });
    }
    let values: Vec<f64> = match array.dtype {
        NpyDtype::F32 => array.data.chunks_exact(4).map(|c| f32::from_le_bytes(c.try_into().unwrap()) as f64).collect(),
        NpyDtype::F64 => array.data.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap())).collect(),
        other => return Err(malformed(path, "NPY", format!("points must be float32 or float64, not {other:?}"))),
    };
    Ok(values.chunks_exact(3).map(|c| Point::new(c[0], c[1], c[2])).collect())
}

/// The text after `'key':` up to the next top-level comma (shape tuples stay whole).
fn dict_value<'a>(header: &'a str, key: &str) -> Option<&'a str> {
    let pos = header.find(&format!("'{key}'")).or_else(|| header.find(&format!("\"{key}\"")))?;
    let rest = header[pos + key.len() + 2..].trim_start().strip_prefix(':')?.trim_start();
    let end = if rest.starts_with('(') { rest.find(')')? + 1 } else { rest.find([',', '}'])? };
    Some(rest[..end].trim())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_points() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("p.npy");
        write_npy(&path, &NpyArray::from_f32(vec![2, 3], &[1., 2., 3., 4., 5., 6.])).unwrap();
        let pts = read_npy_points(&path).unwrap();
        assert_eq!(pts, vec![Point::new(1., 2., 3.), Point::new(4., 5., 6.)]);
        let a = read_npy(&path).unwrap();
        assert_eq!(a.shape, vec![2, 3]);
    }
}
