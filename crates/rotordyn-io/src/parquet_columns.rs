//! Any Parquet file's columns as floats (measured signals: a data logger's or
//! pandas' file, not only the tables [`crate::Table`] writes): float64
//! columns as they are, float32 widened exactly, every other type kept as its
//! name and length only (a text or timestamp column the caller may not use).

use crate::IoError;
use arrow_array::{Array, Float32Array, Float64Array};
use arrow_schema::DataType;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use std::fs::File;
use std::path::Path;

/// One column of a Parquet file.
#[derive(Clone, Debug, PartialEq)]
pub struct FloatColumn {
    /// Column name as stored.
    pub name: String,
    /// The values (float64 or float32), or the type name of another column.
    pub values: Result<Vec<f64>, String>,
    /// Number of rows.
    pub len: usize,
}

/// Reads every column of a Parquet file. Errors name the file: not Parquet,
/// unreadable pages, a float column with nulls (a sample missing).
pub fn read_parquet_floats(path: &Path) -> Result<Vec<FloatColumn>, IoError> {
    let rd = |message: String| IoError::Read {
        path: path.to_path_buf(),
        message,
    };
    let file = File::open(path).map_err(|source| IoError::Os {
        path: path.to_path_buf(),
        source,
    })?;
    let builder = ParquetRecordBatchReaderBuilder::try_new(file)
        .map_err(|e| rd(format!("not a readable Parquet file: {e}")))?;
    let schema = builder.schema().clone();
    let reader = builder.build().map_err(|e| rd(e.to_string()))?;
    let mut cols: Vec<FloatColumn> = schema
        .fields()
        .iter()
        .map(|f| FloatColumn {
            name: f.name().clone(),
            values: match f.data_type() {
                DataType::Float64 | DataType::Float32 => Ok(Vec::new()),
                other => Err(other.to_string()),
            },
            len: 0,
        })
        .collect();
    for batch in reader {
        let batch = batch.map_err(|e| rd(e.to_string()))?;
        for (i, col) in cols.iter_mut().enumerate() {
            let a = batch.column(i);
            if let Ok(v) = &mut col.values {
                if a.null_count() > 0 {
                    return Err(rd(format!(
                        "column `{}`: {} null value(s) after row {}; a signal needs every sample",
                        col.name,
                        a.null_count(),
                        col.len
                    )));
                }
                let bad = || rd(format!("column `{}` does not match its schema", col.name));
                match a.data_type() {
                    DataType::Float64 => v.extend(
                        a.as_any()
                            .downcast_ref::<Float64Array>()
                            .ok_or_else(bad)?
                            .values()
                            .iter(),
                    ),
                    _ => v.extend(
                        a.as_any()
                            .downcast_ref::<Float32Array>()
                            .ok_or_else(bad)?
                            .values()
                            .iter()
                            .map(|&x| f64::from(x)),
                    ),
                }
            }
            col.len += a.len();
        }
    }
    Ok(cols)
}

#[cfg(test)]
mod tests {
    use super::*;
    use arrow_array::{ArrayRef, Float32Array, Float64Array, RecordBatch, StringArray};
    use parquet::arrow::ArrowWriter;
    use std::sync::Arc;

    fn write(path: &Path, cols: Vec<(&str, ArrayRef)>) {
        let batch = RecordBatch::try_from_iter(cols).unwrap();
        let mut w =
            ArrowWriter::try_new(File::create(path).unwrap(), batch.schema(), None).unwrap();
        w.write(&batch).unwrap();
        w.close().unwrap();
    }

    /// float32 widens exactly (0.1f32 is 0.100000001490116…, not 0.1), text
    /// columns keep their type name, a null in a float column is an error
    /// naming the file and column, text is not Parquet.
    #[test]
    fn float32_other_types_nulls() {
        let dir = std::env::temp_dir().join(format!("rotordyn-pqcols-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.parquet");
        write(
            &p,
            vec![
                (
                    "f32",
                    Arc::new(Float32Array::from(vec![0.1f32, -2.5, 3e38])) as ArrayRef,
                ),
                (
                    "f64",
                    Arc::new(Float64Array::from(vec![0.1, 2.0, 3.0])) as ArrayRef,
                ),
                (
                    "label",
                    Arc::new(StringArray::from(vec!["a", "b", "c"])) as ArrayRef,
                ),
            ],
        );
        let c = read_parquet_floats(&p).unwrap();
        assert_eq!(
            c[0].values,
            Ok(vec![f64::from(0.1f32), -2.5, f64::from(3e38f32)])
        );
        assert_ne!(c[0].values.as_ref().unwrap()[0], 0.1);
        assert_eq!(c[1].values, Ok(vec![0.1, 2.0, 3.0]));
        assert_eq!(c[2].values, Err("Utf8".to_string()));
        assert_eq!((c[2].len, c[2].name.as_str()), (3, "label"));
        write(
            &p,
            vec![(
                "x",
                Arc::new(Float64Array::from(vec![Some(1.0), None])) as ArrayRef,
            )],
        );
        let e = read_parquet_floats(&p).unwrap_err().to_string();
        assert!(
            e.contains("a.parquet") && e.contains("`x`") && e.contains("null"),
            "{e}"
        );
        std::fs::write(&p, "t,x\n0,1\n").unwrap();
        let e = read_parquet_floats(&p).unwrap_err().to_string();
        assert!(
            e.contains("a.parquet") && e.contains("not a readable Parquet"),
            "{e}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
