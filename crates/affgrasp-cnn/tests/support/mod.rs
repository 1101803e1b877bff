//! Shared helpers for the integration tests: fixture paths and a minimal `.npy` reader.
#![allow(dead_code)] // each test binary uses a different subset

use std::path::PathBuf;

pub fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures").join(name)
}

/// A parsed `.npy` array: its dtype descriptor (`|u1`, `<f4`), shape and raw little-endian data.
pub struct Npy {
    pub descr: String,
    pub shape: Vec<usize>,
    pub data: Vec<u8>,
}

pub fn read_npy(name: &str) -> Npy {
    let bytes = std::fs::read(fixture(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(&bytes[..6], b"\x93NUMPY", "{name} is not an npy file");
    let (header_len, start) = match bytes[6] {
        1 => (u16::from_le_bytes([bytes[8], bytes[9]]) as usize, 10),
        _ => (u32::from_le_bytes(bytes[8..12].try_into().unwrap()) as usize, 12),
    };
    let header = std::str::from_utf8(&bytes[start..start + header_len]).unwrap();
    assert!(header.contains("'fortran_order': False"), "{name}: {header}");
    let field = |key: &str| {
        let at = header.find(key).unwrap_or_else(|| panic!("{name}: no {key}")) + key.len();
        header[at..].trim_start_matches([':', ' ']).to_string()
    };
    let descr = field("'descr'").trim_start_matches('\'').split('\'').next().unwrap().to_string();
    let shape_text = field("'shape'");
    let shape = shape_text[1..shape_text.find(')').unwrap()]
        .split(',')
        .filter(|s| !s.trim().is_empty())
        .map(|s| s.trim().parse().unwrap())
        .collect();
    Npy { descr, shape, data: bytes[start + header_len..].to_vec() }
}

/// The binary grids of `<fixture>.inputs.npy` (stored with `np.packbits` along z), each `n³`
/// bytes indexed `(x·n + y)·n + z`.
pub fn input_grids(fixture_name: &str) -> Vec<Vec<u8>> {
    let npy = read_npy(&format!("{fixture_name}.inputs.npy"));
    assert_eq!(npy.descr, "|u1");
    let [count, n, n2, packed] = npy.shape[..] else { panic!("inputs must be 4-D") };
    assert_eq!(n, n2);
    (0..count)
        .map(|g| {
            let mut grid = Vec::with_capacity(n * n * n);
            for row in npy.data[g * n * n * packed..(g + 1) * n * n * packed].chunks(packed) {
                grid.extend((0..n).map(|z| (row[z / 8] >> (7 - z % 8)) & 1));
            }
            grid
        })
        .collect()
}

/// PyTorch's probabilities for one head: `[grid][label]` flattened, and the label count.
pub fn expected(fixture_name: &str, head: &str) -> (Vec<f32>, usize) {
    let npy = read_npy(&format!("{fixture_name}.expected.{head}.npy"));
    assert_eq!(npy.descr, "<f4");
    let values = npy.data.chunks_exact(4).map(|b| f32::from_le_bytes(b.try_into().unwrap())).collect();
    (values, npy.shape[1])
}

pub fn max_abs_diff(a: &[f32], b: &[f32]) -> f32 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f32::max)
}
