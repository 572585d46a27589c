//! A small reader of MATLAB 5 MAT files: enough to load a numeric matrix by name, real or
//! complex, stored plain or zlib-compressed (how MATLAB saves by default).
//!
//! Layout: a 128-byte header (text, then version 0x0100 and the endian mark "IM"), then data
//! elements, each an 8-byte tag (type, byte count) or a 4-byte "small" tag with the data in
//! the next 4 bytes, padded to 8 bytes. A matrix is a miMATRIX element holding array flags,
//! dimensions, name, the real part and, if complex, the imaginary part.

use flate2::read::ZlibDecoder;
use std::io::Read;
use std::path::Path;

const MI_INT8: u32 = 1;
const MI_UINT8: u32 = 2;
const MI_INT16: u32 = 3;
const MI_UINT16: u32 = 4;
const MI_INT32: u32 = 5;
const MI_UINT32: u32 = 6;
const MI_SINGLE: u32 = 7;
const MI_DOUBLE: u32 = 9;
const MI_MATRIX: u32 = 14;
const MI_COMPRESSED: u32 = 15;
/// Array-flags bit: the matrix has an imaginary part.
const COMPLEX: u32 = 0x0800;

/// A matrix read from a MAT file, column-major as MATLAB stores it.
#[derive(Clone, Debug, PartialEq)]
pub struct Matrix {
    /// Its name in the file.
    pub name: String,
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// Real parts, column-major.
    pub real: Vec<f64>,
    /// Empty for a real matrix.
    pub imag: Vec<f64>,
}

impl Matrix {
    /// Element (row, col) as (re, im).
    pub fn at(&self, row: usize, col: usize) -> (f64, f64) {
        let k = col * self.rows + row;
        (self.real[k], self.imag.get(k).copied().unwrap_or(0.0))
    }
}

/// Reads the matrix called `name` from the file.
pub fn read_matrix(path: &Path, name: &str) -> Result<Matrix, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    parse(&bytes, name).map_err(|e| format!("{}: {e}", path.display()))
}

/// Finds and decodes the matrix called `name` in MAT-file bytes.
pub fn parse(bytes: &[u8], name: &str) -> Result<Matrix, String> {
    if bytes.len() < 128 || &bytes[126..128] != b"IM" {
        return Err("not a little-endian MATLAB 5 MAT file".into());
    }
    let mut at = 128;
    while at < bytes.len() {
        let (kind, data, next) = element(bytes, at)?;
        at = next;
        let owned;
        let (kind, data) = if kind == MI_COMPRESSED {
            let mut out = Vec::new();
            ZlibDecoder::new(data).read_to_end(&mut out).map_err(|e| format!("compressed element: {e}"))?;
            owned = out;
            let (k, d, _) = element(&owned, 0)?;
            (k, d)
        } else {
            (kind, data)
        };
        if kind == MI_MATRIX
            && let Some(m) = matrix(data, name)?
        {
            return Ok(m);
        }
    }
    Err(format!("no matrix named '{name}'"))
}

/// The element at `at`: (type, data, offset of the next element).
fn element(bytes: &[u8], at: usize) -> Result<(u32, &[u8], usize), String> {
    let word = |k: usize| -> Result<u32, String> {
        bytes
            .get(k..k + 4)
            .map(|b| u32::from_le_bytes(b.try_into().expect("4 bytes")))
            .ok_or_else(|| format!("truncated at byte {k}"))
    };
    let first = word(at)?;
    if first >> 16 != 0 {
        // Small element: type and size share the first word, the data is the next 4 bytes.
        let (kind, size) = (first & 0xFFFF, (first >> 16) as usize);
        let data = bytes.get(at + 4..at + 4 + size).ok_or("truncated small element")?;
        return Ok((kind, data, at + 8));
    }
    let size = word(at + 4)? as usize;
    let data = bytes.get(at + 8..at + 8 + size).ok_or_else(|| format!("element at byte {at} runs past the end"))?;
    // Compressed elements are not padded; everything else is padded to 8 bytes.
    let padded = if first == MI_COMPRESSED { size } else { size.div_ceil(8) * 8 };
    Ok((first, data, at + 8 + padded))
}

/// Decodes a miMATRIX's contents if it is the one called `name`.
fn matrix(data: &[u8], name: &str) -> Result<Option<Matrix>, String> {
    let (_, flags, at) = element(data, 0)?;
    let flags = u32::from_le_bytes(flags.get(..4).ok_or("short array flags")?.try_into().expect("4 bytes"));
    let (_, dims, at) = element(data, at)?;
    let dims: Vec<usize> =
        dims.chunks_exact(4).map(|c| i32::from_le_bytes(c.try_into().expect("4 bytes")) as usize).collect();
    let (_, found, at) = element(data, at)?;
    if found != name.as_bytes() {
        return Ok(None);
    }
    if dims.len() != 2 {
        return Err(format!("'{name}' has {} dimensions; only matrices are read", dims.len()));
    }
    let (kind, real, at) = element(data, at)?;
    let real = numbers(kind, real)?;
    let imag = if flags & COMPLEX != 0 {
        let (kind, imag, _) = element(data, at)?;
        numbers(kind, imag)?
    } else {
        Vec::new()
    };
    let n = dims[0] * dims[1];
    if real.len() != n || !(imag.is_empty() || imag.len() == n) {
        return Err(format!("'{name}': {}×{} but {} values", dims[0], dims[1], real.len()));
    }
    Ok(Some(Matrix { name: name.into(), rows: dims[0], cols: dims[1], real, imag }))
}

fn numbers(kind: u32, data: &[u8]) -> Result<Vec<f64>, String> {
    Ok(match kind {
        MI_DOUBLE => data.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes"))).collect(),
        MI_SINGLE => data.chunks_exact(4).map(|c| f32::from_le_bytes(c.try_into().expect("4 bytes")) as f64).collect(),
        MI_INT8 => data.iter().map(|&b| b as i8 as f64).collect(),
        MI_UINT8 => data.iter().map(|&b| b as f64).collect(),
        MI_INT16 => data.chunks_exact(2).map(|c| i16::from_le_bytes([c[0], c[1]]) as f64).collect(),
        MI_UINT16 => data.chunks_exact(2).map(|c| u16::from_le_bytes([c[0], c[1]]) as f64).collect(),
        MI_INT32 => data.chunks_exact(4).map(|c| i32::from_le_bytes(c.try_into().expect("4 bytes")) as f64).collect(),
        MI_UINT32 => data.chunks_exact(4).map(|c| u32::from_le_bytes(c.try_into().expect("4 bytes")) as f64).collect(),
        other => return Err(format!("numeric type {other} is not read")),
    })
}
