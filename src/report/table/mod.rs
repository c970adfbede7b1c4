//! Report tables: building a polars [`DataFrame`] from `Serialize` rows ([`serialize`]) or named
//! columns, and writing it as CSV and Parquet, each file atomically.

pub mod serialize;

use std::path::Path;

use serde::Serialize;

use polars::prelude::{
    Column as PlColumn, CompatLevel, CsvWriter, DataFrame, KeyValueMetadata, ParquetWriter,
    PlSmallStr, SchemaExt, SerWriter,
};

use crate::outdir::atomic::{one_line, output_path, write_atomic, OutputError};

/// One named column of a report table.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    /// Floating-point values (SI or the unit named in the column name, e.g. `"speed_kn"`).
    F64(String, Vec<f64>),
    /// Unsigned integers (indices, counts).
    U64(String, Vec<u64>),
    /// Text values.
    Str(String, Vec<String>),
    /// Flags.
    Bool(String, Vec<bool>),
    /// A nullable `f64` column: `None` is written as an empty CSV field / a Parquet null, so a
    /// value that does not exist (e.g. the opening of a valve that cannot pass the flow) is never
    /// a NaN or a silent zero.
    OptF64(String, Vec<Option<f64>>),
    /// A nullable flag column (`None`: the record does not exist, e.g. a bin without an ALS
    /// point).
    OptBool(String, Vec<Option<bool>>),
}

impl Column {
    /// The column's name.
    fn name(&self) -> &str {
        match self {
            Column::F64(n, _)
            | Column::U64(n, _)
            | Column::Str(n, _)
            | Column::Bool(n, _)
            | Column::OptF64(n, _)
            | Column::OptBool(n, _) => n,
        }
    }

    /// The number of rows.
    fn len(&self) -> usize {
        match self {
            Column::F64(_, v) => v.len(),
            Column::U64(_, v) => v.len(),
            Column::Str(_, v) => v.len(),
            Column::Bool(_, v) => v.len(),
            Column::OptF64(_, v) => v.len(),
            Column::OptBool(_, v) => v.len(),
        }
    }

    /// The polars column.
    fn into_polars(self) -> PlColumn {
        match self {
            Column::F64(n, v) => PlColumn::new(n.into(), v),
            Column::U64(n, v) => PlColumn::new(n.into(), v),
            Column::Str(n, v) => PlColumn::new(n.into(), v),
            Column::Bool(n, v) => PlColumn::new(n.into(), v),
            Column::OptF64(n, v) => PlColumn::new(n.into(), v),
            Column::OptBool(n, v) => PlColumn::new(n.into(), v),
        }
    }
}

/// Builds a [`DataFrame`] from `cols`, in order. All columns must have the same number of rows
/// and distinct names; no columns gives an empty table.
pub fn frame(cols: Vec<Column>) -> Result<DataFrame, OutputError> {
    let height = cols.first().map_or(0, Column::len);
    if let Some(bad) = cols.iter().find(|c| c.len() != height) {
        return Err(OutputError::Frame {
            message: format!(
                "column {:?} has {} rows but column {:?} has {height}",
                bad.name(),
                bad.len(),
                cols[0].name()
            ),
        });
    }
    for (i, c) in cols.iter().enumerate() {
        if cols[..i].iter().any(|d| d.name() == c.name()) {
            return Err(OutputError::Frame {
                message: format!("column name {:?} appears twice", c.name()),
            });
        }
    }
    let columns = cols.into_iter().map(Column::into_polars).collect();
    // polars 0.55: `DataFrame::new` takes the height explicitly.
    DataFrame::new(height, columns).map_err(|e| OutputError::Frame {
        message: one_line(&e.to_string()),
    })
}

/// The table of `rows`: one column per field of the row type ([`serialize::columns`]).
pub fn frame_of<T: Serialize + Default>(rows: &[T]) -> Result<DataFrame, OutputError> {
    frame(serialize::columns(rows)?)
}

/// Writes `df` as `dir/stem.csv` (with a header row) and `dir/stem.parquet` (zstd). Both are
/// serialised in memory first, so a serialisation failure writes nothing; each file is then
/// replaced atomically.
pub fn write_table(df: &mut DataFrame, dir: &Path, stem: &str) -> Result<(), OutputError> {
    write_table_with_metadata(df, dir, stem, &[])
}

/// [`write_table`] with key-value metadata `meta` in the Parquet file (e.g. the report's
/// provenance), both as file-level key-value metadata and as the Arrow schema's metadata. The
/// CSV file has no metadata.
///
/// The Parquet footer's `ARROW:schema` entry (the Arrow types a reader restores) is written with
/// the oldest Arrow types — text as `large_string`, not polars' default `string_view` — so every
/// Arrow reader (pyarrow ≥ 10, pandas, polars) reads the file; the Parquet column types
/// (UTF-8 byte arrays, booleans, doubles) are the same either way.
pub fn write_table_with_metadata(
    df: &mut DataFrame,
    dir: &Path,
    stem: &str,
    meta: &[(String, String)],
) -> Result<(), OutputError> {
    let csv_path = output_path(dir, stem, "csv")?;
    let parquet_path = output_path(dir, stem, "parquet")?;

    let mut csv = Vec::new();
    CsvWriter::new(&mut csv)
        .include_header(true)
        .finish(df)
        .map_err(|e| OutputError::Serialise {
            path: csv_path.clone(),
            message: one_line(&e.to_string()),
        })?;
    let mut parquet = Vec::new();
    // The metadata goes into the Arrow schema too (what `pyarrow.parquet.read_table(f).schema
    // .metadata` and polars' `read_parquet_schema` show), not only into the Parquet footer.
    let mut schema = df.schema().to_arrow(CompatLevel::oldest());
    schema.metadata_mut().extend(
        meta.iter()
            .map(|(k, v)| (PlSmallStr::from(k.as_str()), PlSmallStr::from(v.as_str()))),
    );
    let arrow = polars_parquet::write::schema_to_metadata_key(&schema);
    let mut entries: Vec<(String, String)> =
        arrow.value.map(|v| (arrow.key, v)).into_iter().collect();
    entries.extend_from_slice(meta);
    let kv = Some(KeyValueMetadata::from_static(entries));
    ParquetWriter::new(&mut parquet)
        .with_key_value_metadata(kv)
        .finish(df)
        .map_err(|e| OutputError::Serialise {
            path: parquet_path.clone(),
            message: one_line(&e.to_string()),
        })?;

    for (path, bytes) in [(csv_path, csv), (parquet_path, parquet)] {
        write_atomic(&path, &bytes).map_err(|source| OutputError::Io { path, source })?;
    }
    Ok(())
}
