//! NumPy `.npy` format version 1.0 for little-endian f64 matrices
//! (`'<f8'`, C order). The format is a 10-byte preamble, a Python-dict header
//! padded with spaces to a multiple of 64 bytes and ending in `\n`, then the
//! raw data. Written here (40 lines) rather than pulling an array crate in.

use crate::IoError;
use std::path::Path;

/// Encodes a row-major `rows × cols` f64 matrix (or a vector when `cols` is
/// `None`) as `.npy` bytes.
pub fn npy_bytes(data: &[f64], rows: usize, cols: Option<usize>) -> Result<Vec<u8>, IoError> {
    let expected = rows * cols.unwrap_or(1);
    if data.len() != expected {
        return Err(IoError::Table {
            table: "npy".into(),
            message: format!(
                "{} values for shape {rows}×{}",
                data.len(),
                cols.unwrap_or(1)
            ),
        });
    }
    let shape = match cols {
        Some(c) => format!("({rows}, {c})"),
        None => format!("({rows},)"),
    };
    let mut header = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': {shape}, }}");
    let unpadded = 10 + header.len() + 1;
    header.push_str(&" ".repeat((64 - unpadded % 64) % 64));
    header.push('\n');
    let mut out = Vec::with_capacity(10 + header.len() + 8 * data.len());
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    for v in data {
        out.extend_from_slice(&v.to_le_bytes());
    }
    Ok(out)
}

/// Writes a row-major f64 matrix to a `.npy` file atomically.
pub fn write_npy(
    path: &Path,
    data: &[f64],
    rows: usize,
    cols: Option<usize>,
) -> Result<(), IoError> {
    let bytes = npy_bytes(data, rows, cols)?;
    crate::write_atomic(path, &bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_is_aligned_and_data_follows() {
        let b = npy_bytes(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0], 2, Some(3)).unwrap();
        let hlen = u16::from_le_bytes([b[8], b[9]]) as usize;
        assert_eq!((10 + hlen) % 64, 0);
        let header = std::str::from_utf8(&b[10..10 + hlen]).unwrap();
        assert!(header.contains("'shape': (2, 3)"));
        assert!(header.ends_with('\n'));
        let first = f64::from_le_bytes(b[10 + hlen..18 + hlen].try_into().unwrap());
        assert_eq!(first, 1.0);
        assert_eq!(b.len(), 10 + hlen + 48);
        assert!(npy_bytes(&[1.0], 2, None).is_err());
    }
}
