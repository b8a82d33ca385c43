//! Named columnar tables written as Parquet (typed, with key–value metadata)
//! or CSV. Column names carry units in brackets where not dimensionless,
//! e.g. `node4.y [m]`.

use crate::atomic::write_with;
use crate::IoError;
use arrow_array::builder::{Float64Builder, ListBuilder};
use arrow_array::{
    Array, ArrayRef, BooleanArray, Float64Array, Int64Array, ListArray, RecordBatch, StringArray,
};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::arrow::ArrowWriter;
use parquet::basic::{Compression, Encoding};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use parquet::schema::types::ColumnPath;
use serde::{Deserialize, Serialize};
use std::fs::File;
use std::path::Path;
use std::sync::Arc;

/// Values of one column.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum ColumnData {
    /// 64-bit floats.
    F64(Vec<f64>),
    /// 64-bit integers.
    I64(Vec<i64>),
    /// Booleans.
    Bool(Vec<bool>),
    /// UTF-8 strings.
    Str(Vec<String>),
    /// A list of floats per row (e.g. the Poincaré points of a sweep point).
    ListF64(Vec<Vec<f64>>),
}

impl ColumnData {
    /// Number of rows.
    pub fn len(&self) -> usize {
        match self {
            ColumnData::F64(v) => v.len(),
            ColumnData::I64(v) => v.len(),
            ColumnData::Bool(v) => v.len(),
            ColumnData::Str(v) => v.len(),
            ColumnData::ListF64(v) => v.len(),
        }
    }

    /// True when the column has no row.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn cell(&self, row: usize) -> String {
        match self {
            ColumnData::F64(v) => format_f64(v[row]),
            ColumnData::I64(v) => v[row].to_string(),
            ColumnData::Bool(v) => v[row].to_string(),
            ColumnData::Str(v) => v[row].clone(),
            ColumnData::ListF64(v) => v[row]
                .iter()
                .map(|x| format_f64(*x))
                .collect::<Vec<_>>()
                .join(";"),
        }
    }
}

/// Shortest round-trip text of an f64 as a person reads it: plain decimals
/// for magnitudes in [1e-5, 1e16) (`4500`, `0.3`, `75.0313`), the exponent
/// form outside (`1.5e-7`, `1e300`); zero as `0` (also −0). The same rule as
/// `rotordyn_model::fmt_num`, which this crate does not depend on.
fn format_f64(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 {
        "0".to_string()
    } else if !x.is_finite() || (1e-5..1e16).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// One named column.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Column {
    /// Column name, with unit in brackets where applicable.
    pub name: String,
    /// Values.
    pub data: ColumnData,
}

/// A table: equal-length named columns plus key–value metadata.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Table {
    /// Table name (for error messages).
    pub name: String,
    /// Columns in order.
    pub columns: Vec<Column>,
    /// Metadata stored in the Parquet footer (program version, model hash, settings).
    pub metadata: Vec<(String, String)>,
}

impl Table {
    /// Empty table with a name.
    pub fn new(name: impl Into<String>) -> Self {
        Table {
            name: name.into(),
            ..Default::default()
        }
    }

    /// Adds a column (builder style).
    pub fn with(mut self, name: impl Into<String>, data: ColumnData) -> Self {
        self.columns.push(Column {
            name: name.into(),
            data,
        });
        self
    }

    /// Adds a metadata entry (builder style).
    pub fn meta(mut self, key: impl Into<String>, value: impl Into<String>) -> Self {
        self.metadata.push((key.into(), value.into()));
        self
    }

    /// Number of rows (0 for a table without columns).
    pub fn rows(&self) -> usize {
        self.columns.first().map(|c| c.data.len()).unwrap_or(0)
    }

    /// Column by name.
    pub fn column(&self, name: &str) -> Option<&ColumnData> {
        self.columns
            .iter()
            .find(|c| c.name == name)
            .map(|c| &c.data)
    }

    fn check(&self) -> Result<(), IoError> {
        let n = self.rows();
        for c in &self.columns {
            if c.data.len() != n {
                return Err(IoError::Table {
                    table: self.name.clone(),
                    message: format!(
                        "column `{}` has {} rows, expected {n}",
                        c.name,
                        c.data.len()
                    ),
                });
            }
        }
        Ok(())
    }

    fn record_batch(&self) -> Result<RecordBatch, IoError> {
        self.check()?;
        let mut fields = Vec::new();
        let mut arrays: Vec<ArrayRef> = Vec::new();
        for c in &self.columns {
            let (dt, arr): (DataType, ArrayRef) = match &c.data {
                ColumnData::F64(v) => (DataType::Float64, Arc::new(Float64Array::from(v.clone()))),
                ColumnData::I64(v) => (DataType::Int64, Arc::new(Int64Array::from(v.clone()))),
                ColumnData::Bool(v) => (DataType::Boolean, Arc::new(BooleanArray::from(v.clone()))),
                ColumnData::Str(v) => (DataType::Utf8, Arc::new(StringArray::from(v.clone()))),
                ColumnData::ListF64(v) => {
                    let mut b = ListBuilder::new(Float64Builder::new());
                    for row in v {
                        b.values().append_slice(row);
                        b.append(true);
                    }
                    let arr = b.finish();
                    (arr.data_type().clone(), Arc::new(arr))
                }
            };
            fields.push(Field::new(&c.name, dt, false));
            arrays.push(arr);
        }
        RecordBatch::try_new(Arc::new(Schema::new(fields)), arrays).map_err(|e| IoError::Table {
            table: self.name.clone(),
            message: e.to_string(),
        })
    }

    /// Writes the table as a Snappy-compressed Parquet file, atomically.
    pub fn write_parquet(&self, path: &Path) -> Result<(), IoError> {
        let batch = self.record_batch()?;
        let enc = |e: parquet::errors::ParquetError| IoError::Encode {
            path: path.to_path_buf(),
            format: "Parquet",
            message: e.to_string(),
        };
        let kv: Vec<KeyValue> = self
            .metadata
            .iter()
            .map(|(k, v)| KeyValue::new(k.clone(), v.clone()))
            .collect();
        // No dictionary pages: the columns are mostly computed floats, almost
        // all distinct, where hashing every value only costs time. Float
        // columns are byte-stream split (byte k of every value, then byte
        // k + 1 …) before Snappy: the sign/exponent bytes of a smooth signal
        // repeat, so a run's probes shrink to about 57 % of the plain
        // encoding's size (9.4 → 5.4 MB on `run paper`) at the same speed.
        let mut props = WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            .set_dictionary_enabled(false)
            .set_key_value_metadata(if kv.is_empty() { None } else { Some(kv) });
        for c in &self.columns {
            if matches!(c.data, ColumnData::F64(_)) {
                props = props.set_column_encoding(
                    ColumnPath::from(c.name.as_str()),
                    Encoding::BYTE_STREAM_SPLIT,
                );
            }
        }
        let props = props.build();
        write_with(path, |tmp| {
            let file = File::create(tmp).map_err(|source| IoError::Os {
                path: tmp.to_path_buf(),
                source,
            })?;
            let mut w = ArrowWriter::try_new(file, batch.schema(), Some(props)).map_err(enc)?;
            w.write(&batch).map_err(enc)?;
            w.close().map_err(enc)?;
            Ok(())
        })
    }

    /// Writes the table as CSV with a header row, atomically. List cells are
    /// `;`-separated. Metadata is not written.
    pub fn write_csv(&self, path: &Path) -> Result<(), IoError> {
        self.check()?;
        let mut out = String::new();
        let header: Vec<String> = self.columns.iter().map(|c| csv_escape(&c.name)).collect();
        out.push_str(&header.join(","));
        out.push('\n');
        for r in 0..self.rows() {
            let row: Vec<String> = self
                .columns
                .iter()
                .map(|c| csv_escape(&c.data.cell(r)))
                .collect();
            out.push_str(&row.join(","));
            out.push('\n');
        }
        crate::write_atomic(path, out.as_bytes())
    }

    /// Reads a Parquet file written by [`Table::write_parquet`] (the column
    /// types it writes; other types are an error).
    pub fn read_parquet(path: &Path) -> Result<Table, IoError> {
        let rd = |message: String| IoError::Read {
            path: path.to_path_buf(),
            message,
        };
        let file = File::open(path).map_err(|source| IoError::Os {
            path: path.to_path_buf(),
            source,
        })?;
        let builder =
            ParquetRecordBatchReaderBuilder::try_new(file).map_err(|e| rd(e.to_string()))?;
        let metadata = builder
            .metadata()
            .file_metadata()
            .key_value_metadata()
            .map(|kv| {
                kv.iter()
                    .filter(|k| k.key != "ARROW:schema")
                    .map(|k| (k.key.clone(), k.value.clone().unwrap_or_default()))
                    .collect()
            })
            .unwrap_or_default();
        let schema = builder.schema().clone();
        let reader = builder.build().map_err(|e| rd(e.to_string()))?;
        let mut columns: Vec<Column> = schema
            .fields()
            .iter()
            .map(|f| {
                let data = match f.data_type() {
                    DataType::Float64 => Ok(ColumnData::F64(vec![])),
                    DataType::Int64 => Ok(ColumnData::I64(vec![])),
                    DataType::Boolean => Ok(ColumnData::Bool(vec![])),
                    DataType::Utf8 => Ok(ColumnData::Str(vec![])),
                    DataType::List(_) => Ok(ColumnData::ListF64(vec![])),
                    other => Err(rd(format!(
                        "column `{}` has unsupported type {other}",
                        f.name()
                    ))),
                }?;
                Ok(Column {
                    name: f.name().clone(),
                    data,
                })
            })
            .collect::<Result<_, IoError>>()?;
        for batch in reader {
            let batch = batch.map_err(|e| rd(e.to_string()))?;
            for (i, col) in columns.iter_mut().enumerate() {
                let a = batch.column(i);
                let bad = || rd(format!("column `{}` does not match its schema", col.name));
                match &mut col.data {
                    ColumnData::F64(v) => v.extend(
                        a.as_any()
                            .downcast_ref::<Float64Array>()
                            .ok_or_else(bad)?
                            .values()
                            .iter(),
                    ),
                    ColumnData::I64(v) => v.extend(
                        a.as_any()
                            .downcast_ref::<Int64Array>()
                            .ok_or_else(bad)?
                            .values()
                            .iter(),
                    ),
                    ColumnData::Bool(v) => {
                        let b = a.as_any().downcast_ref::<BooleanArray>().ok_or_else(bad)?;
                        v.extend((0..b.len()).map(|k| b.value(k)));
                    }
                    ColumnData::Str(v) => {
                        let s = a.as_any().downcast_ref::<StringArray>().ok_or_else(bad)?;
                        v.extend((0..s.len()).map(|k| s.value(k).to_string()));
                    }
                    ColumnData::ListF64(v) => {
                        let l = a.as_any().downcast_ref::<ListArray>().ok_or_else(bad)?;
                        for k in 0..l.len() {
                            let inner = l.value(k);
                            let f = inner
                                .as_any()
                                .downcast_ref::<Float64Array>()
                                .ok_or_else(bad)?;
                            v.push(f.values().to_vec());
                        }
                    }
                }
            }
        }
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        Ok(Table {
            name,
            columns,
            metadata,
        })
    }
}

fn csv_escape(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Table {
        Table::new("t")
            .with("t [s]", ColumnData::F64(vec![0.0, 0.5, 1.0 / 3.0]))
            .with("n", ColumnData::I64(vec![1, 2, 3]))
            .with("ok", ColumnData::Bool(vec![true, false, true]))
            .with(
                "verdict",
                ColumnData::Str(vec!["period-1".into(), "chaos".into(), "a,b".into()]),
            )
            .with(
                "pts",
                ColumnData::ListF64(vec![vec![1.0], vec![], vec![2.0, 3.0]]),
            )
            .meta("model_hash", "abc")
    }

    #[test]
    fn parquet_round_trips_bit_exactly() {
        let dir = std::env::temp_dir().join(format!("rotordyn-io-pq-{}", std::process::id()));
        let p = dir.join("t.parquet");
        let t = sample();
        t.write_parquet(&p).unwrap();
        let back = Table::read_parquet(&p).unwrap();
        assert_eq!(back.columns, t.columns);
        assert_eq!(back.metadata, t.metadata);
        // Determinism: the same table gives the same bytes.
        let first = std::fs::read(&p).unwrap();
        t.write_parquet(&p).unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), first);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn split_float_columns_round_trip_every_bit_pattern() {
        // the byte-stream-split encoding of float columns must give back
        // every value bit for bit: signed zeros, NaN payloads, infinities,
        // subnormals and a smooth signal long enough to span several pages
        let mut v: Vec<f64> = (0..300_000)
            .map(|i| 1e-4 * (i as f64 * 6.1359e-3).sin())
            .collect();
        v.extend([
            0.0,
            -0.0,
            f64::NAN,
            f64::from_bits(0x7ff8_0000_dead_beef),
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MIN_POSITIVE / 3.0,
            f64::MAX,
        ]);
        let dir = std::env::temp_dir().join(format!("rotordyn-io-bss-{}", std::process::id()));
        let p = dir.join("t.parquet");
        let t = Table::new("t").with("node4.y [m]", ColumnData::F64(v.clone()));
        t.write_parquet(&p).unwrap();
        let back = Table::read_parquet(&p).unwrap();
        let Some(ColumnData::F64(w)) = back.column("node4.y [m]") else {
            panic!("column lost: {:?}", back.columns);
        };
        assert_eq!(w.len(), v.len());
        assert!(v.iter().zip(w).all(|(a, b)| a.to_bits() == b.to_bits()));
        // and the column is written split (the encoding is in the metadata)
        let file = File::open(&p).unwrap();
        let meta = parquet::file::reader::SerializedFileReader::new(file).unwrap();
        let col = parquet::file::reader::FileReader::metadata(&meta)
            .row_group(0)
            .column(0)
            .clone();
        assert!(
            col.encodings().any(|e| e == Encoding::BYTE_STREAM_SPLIT),
            "{:?}",
            col.encodings().collect::<Vec<_>>()
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn csv_quotes_and_ragged_tables_are_rejected() {
        let dir = std::env::temp_dir().join(format!("rotordyn-io-csv-{}", std::process::id()));
        let p = dir.join("t.csv");
        sample().write_csv(&p).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "t [s],n,ok,verdict,pts");
        assert_eq!(lines[3], "0.3333333333333333,3,true,\"a,b\",2;3");
        // every number reads back as the same f64, short where it can be
        for x in [
            1.0 / 3.0,
            75.0313003535549,
            1e-7,
            1.5e300,
            -2.5e-6,
            1e-5,
            0.1 + 0.2,
        ] {
            let t = format_f64(x);
            assert_eq!(t.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{t}");
            assert!(
                t.len() <= 24 && (!t.contains('e') || !(1e-5..1e16).contains(&x.abs())),
                "{t}"
            );
        }
        assert_eq!(format_f64(-0.0), "0");
        assert_eq!(format_f64(10.0), "10");
        let bad = Table::new("bad")
            .with("a", ColumnData::F64(vec![1.0]))
            .with("b", ColumnData::F64(vec![]));
        assert!(bad.write_csv(&p).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
