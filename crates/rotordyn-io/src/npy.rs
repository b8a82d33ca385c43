//! NumPy `.npy` format version 1.0 for little-endian f64 matrices
//! (`'<f8'`, C order). The format is a 10-byte preamble, a Python-dict header
//! padded with spaces to a multiple of 64 bytes and ending in `\n`, then the
//! raw data. Written here (40 lines) rather than pulling an array crate in.
//!
//! Reading ([`read_npy`]) accepts what NumPy writes for float arrays (any
//! header version, either byte order, C or Fortran order, float64 or float32)
//! and goes through `npyz`, already built as a dependency of faer: a reader
//! has to parse the Python-literal header NumPy writes, which the writer here
//! never needs.

use crate::IoError;
use std::path::Path;

/// A float array read from a `.npy` file.
#[derive(Clone, Debug, PartialEq)]
pub struct NpyArray {
    /// Shape, as stored (1 or more axes).
    pub shape: Vec<usize>,
    /// Values in row-major (C) order, float32 widened exactly.
    pub data: Vec<f64>,
}

/// Reads a float64 or float32 `.npy` file. Errors name the file: not a `.npy`
/// file, another dtype, truncated data.
pub fn read_npy(path: &Path) -> Result<NpyArray, IoError> {
    let rd = |message: String| IoError::Read {
        path: path.to_path_buf(),
        message,
    };
    let bytes = std::fs::read(path).map_err(|source| IoError::Os {
        path: path.to_path_buf(),
        source,
    })?;
    let file =
        npyz::NpyFile::new(&bytes[..]).map_err(|e| rd(format!("not a readable .npy file: {e}")))?;
    let shape: Vec<usize> = file.shape().iter().map(|&d| d as usize).collect();
    let fortran = matches!(file.order(), npyz::Order::Fortran);
    let dtype = file.dtype().descr();
    let data: Vec<f64> = match dtype
        .trim_matches('\'')
        .trim_start_matches(['<', '>', '|', '='])
    {
        "f8" => file.into_vec::<f64>(),
        "f4" => file
            .into_vec::<f32>()
            .map(|v| v.into_iter().map(f64::from).collect()),
        _ => {
            return Err(rd(format!(
                "dtype {dtype}: a signal array must be float64 or float32"
            )))
        }
    }
    .map_err(|e| rd(format!("cannot read the {dtype} data: {e}")))?;
    let expected = shape.iter().try_fold(1usize, |a, &d| a.checked_mul(d));
    if expected != Some(data.len()) {
        return Err(rd(format!("{} values for shape {shape:?}", data.len())));
    }
    let data = match (fortran, shape.as_slice()) {
        (true, &[rows, cols]) => {
            // column-major → row-major
            let mut c = vec![0.0; rows * cols];
            for j in 0..cols {
                for i in 0..rows {
                    c[i * cols + j] = data[j * rows + i];
                }
            }
            c
        }
        (true, s) if s.len() > 2 => {
            return Err(rd(format!(
                "Fortran-ordered array of shape {shape:?}: only 1-D and 2-D are read"
            )))
        }
        _ => data,
    };
    Ok(NpyArray { shape, data })
}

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

    /// What the writer writes, the reader reads back bit for bit; a file
    /// cut inside its data or with a text header is an error naming it.
    #[test]
    fn read_back_and_malformed() {
        let dir = std::env::temp_dir().join(format!("rotordyn-npy-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.npy");
        let v = [1.0, -2.5e-300, 3.0, f64::MAX, 5.0, 0.1];
        write_npy(&p, &v, 3, Some(2)).unwrap();
        let a = read_npy(&p).unwrap();
        assert_eq!(a.shape, vec![3, 2]);
        assert_eq!(a.data, v);
        let b = npy_bytes(&v, 3, Some(2)).unwrap();
        std::fs::write(&p, &b[..b.len() - 4]).unwrap();
        let e = read_npy(&p).unwrap_err().to_string();
        assert!(e.contains("a.npy"), "{e}");
        std::fs::write(&p, b"time,x\n0,1\n").unwrap();
        let e = read_npy(&p).unwrap_err().to_string();
        assert!(
            e.contains("a.npy") && e.contains("not a readable .npy"),
            "{e}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
