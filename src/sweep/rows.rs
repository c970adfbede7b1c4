//! The sweep's result rows (one per design and uncertain sample) as a polars table, written with
//! the report's table helpers (`report::table`) and read back exactly from Parquet by `merge`.

use std::path::Path;

use polars::prelude::{DataFrame, ParquetReader, SerReader};
use serde::Serialize;

use crate::design::{VariableColumns, VARIABLES};
use crate::outdir::OutputError;
use crate::report::table::serialize::nullable_bool;
use crate::report::table::{frame_of, write_table_with_metadata};

/// One design under one sample of the uncertain inputs, declared once for the table: its fields
/// are the table's columns, under their serde names. Design values in file units.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Row {
    /// Design index in the sweep.
    pub design: u64,
    /// Uncertain-sample index.
    pub sample: u64,
    /// The design variables ([`VARIABLES`] order, file units).
    #[serde(flatten)]
    pub values: VariableColumns,
    /// Assist law name.
    pub assist_law: String,
    /// DR_max of the sample [-].
    #[serde(rename = "max_drag_reduction_frac")]
    pub dr_max: f64,
    /// t_0 of the sample \[m\].
    #[serde(rename = "saturation_thickness_m")]
    pub t_0: f64,
    /// Factor on the profile hours [-].
    #[serde(rename = "hours_scale_nd")]
    pub hours_scale: f64,
    /// Fuel price [USD/t].
    #[serde(rename = "fuel_price_usd_per_t")]
    pub fuel_price_per_t: f64,
    /// Annual fuel saved [t/yr].
    #[serde(rename = "fuel_saved_t_per_yr")]
    pub fuel_saved_t: f64,
    /// Profile net saving [-].
    #[serde(rename = "net_saving_frac")]
    pub net_saving: f64,
    /// Hours per year with the ALS on \[h\].
    #[serde(rename = "als_on_h_per_yr")]
    pub als_on_hours: f64,
    /// Capital cost \[USD\].
    pub capital_usd: f64,
    /// Net present value \[USD\].
    pub npv_usd: f64,
    /// Whether the design's transient checks at the nominal inputs held every limit; null
    /// where none were run (not asked for, or the ALS never runs).
    #[serde(serialize_with = "nullable_bool")]
    pub transients_passed: Option<bool>,
    /// The same in words: "passed", "failed: <run: limit; …>", "not needed: the ALS never
    /// runs" or "not checked".
    #[serde(rename = "transient_verdict")]
    pub transients: String,
}

impl Row {
    /// The name of the first column of the row holding a NaN or an infinity, if any.
    pub fn non_finite_column(&self) -> Option<&'static str> {
        let scalars = [
            self.dr_max,
            self.t_0,
            self.hours_scale,
            self.fuel_price_per_t,
            self.fuel_saved_t,
            self.net_saving,
            self.als_on_hours,
            self.capital_usd,
            self.npv_usd,
        ];
        VARIABLES
            .iter()
            .map(|v| v.column)
            .zip(self.values.0)
            .chain(F64_COLUMNS.into_iter().zip(scalars))
            .find(|(_, x)| !x.is_finite())
            .map(|(name, _)| name)
    }

    /// Whether the design may be chosen: its transient checks did not fail.
    pub fn feasible(&self) -> bool {
        self.transients_passed != Some(false)
    }
}

/// Names of the scalar `f64` columns after the design values, in [`Row`] order (the serde
/// names of its fields, which `read_rows` reads back).
const F64_COLUMNS: [&str; 9] = [
    "max_drag_reduction_frac",
    "saturation_thickness_m",
    "hours_scale_nd",
    "fuel_price_usd_per_t",
    "fuel_saved_t_per_yr",
    "net_saving_frac",
    "als_on_h_per_yr",
    "capital_usd",
    "npv_usd",
];

/// The rows as a table (columns: design, sample, the design values, assist_law, the inputs,
/// the results, transients: the fields of [`Row`]).
pub fn frame(rows: &[Row]) -> Result<DataFrame, OutputError> {
    frame_of(rows)
}

/// Writes `rows` as `dir/stem.csv` and `dir/stem.parquet`, the Parquet file with the key-value
/// metadata `meta` (the sweep's provenance, [`super::spec::SpecRecord::key_values`]).
pub fn write_rows(
    rows: &[Row],
    dir: &Path,
    stem: &str,
    meta: &[(String, String)],
) -> Result<(), OutputError> {
    write_table_with_metadata(&mut frame(rows)?, dir, stem, meta)
}

/// Largest partition read (bytes): far above [`super::MAX_ROWS`] rows of this schema.
pub const MAX_PARTITION_BYTES: u64 = 1 << 32;

/// Reads the rows of a partition written by [`write_rows`]; anything but a regular Parquet file
/// of at most 4 GiB with this schema is refused.
pub fn read_rows(path: &Path) -> Result<Vec<Row>, String> {
    let at = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let meta = std::fs::metadata(path).map_err(|e| at(&e))?;
    if !meta.is_file() || meta.len() > MAX_PARTITION_BYTES {
        return Err(at(&format!(
            "not a sweep partition (a regular file of at most {MAX_PARTITION_BYTES} bytes)"
        )));
    }
    let bytes = std::fs::read(path).map_err(|e| at(&e))?;
    rows_of(bytes, path)
}

/// The rows of the Parquet partition `bytes` (read from `path`, named in errors).
pub fn rows_of(bytes: Vec<u8>, path: &Path) -> Result<Vec<Row>, String> {
    let at = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let df = ParquetReader::new(std::io::Cursor::new(bytes))
        .finish()
        .map_err(|e| at(&e))?;
    let u64s = |name: &str| -> Result<Vec<u64>, String> {
        let c = df.column(name).map_err(|e| at(&e))?;
        let c = c.u64().map_err(|e| at(&e))?;
        c.iter()
            .map(|v| v.ok_or_else(|| at(&format!("column {name}: a null value"))))
            .collect()
    };
    let f64s = |name: &str| -> Result<Vec<f64>, String> {
        let c = df.column(name).map_err(|e| at(&e))?;
        let c = c.f64().map_err(|e| at(&e))?;
        c.iter()
            .map(|v| v.ok_or_else(|| at(&format!("column {name}: a null value"))))
            .collect()
    };
    let strs = |name: &str| -> Result<Vec<String>, String> {
        let c = df.column(name).map_err(|e| at(&e))?;
        let c = c.str().map_err(|e| at(&e))?;
        c.iter()
            .map(|v| {
                v.map(str::to_string)
                    .ok_or_else(|| at(&format!("column {name}: a null value")))
            })
            .collect()
    };
    let design = u64s("design")?;
    let sample = u64s("sample")?;
    let values: Vec<Vec<f64>> = VARIABLES
        .iter()
        .map(|v| f64s(v.column))
        .collect::<Result<_, _>>()?;
    let scalars: Vec<Vec<f64>> = F64_COLUMNS
        .iter()
        .map(|n| f64s(n))
        .collect::<Result<_, _>>()?;
    let law = strs("assist_law")?;
    let transients = strs("transient_verdict")?;
    let passed: Vec<Option<bool>> = {
        let c = df.column("transients_passed").map_err(|e| at(&e))?;
        c.bool().map_err(|e| at(&e))?.iter().collect()
    };
    Ok((0..df.height())
        .map(|i| Row {
            design: design[i],
            sample: sample[i],
            values: VariableColumns(std::array::from_fn(|k| values[k][i])),
            assist_law: law[i].clone(),
            dr_max: scalars[0][i],
            t_0: scalars[1][i],
            hours_scale: scalars[2][i],
            fuel_price_per_t: scalars[3][i],
            fuel_saved_t: scalars[4][i],
            net_saving: scalars[5][i],
            als_on_hours: scalars[6][i],
            capital_usd: scalars[7][i],
            npv_usd: scalars[8][i],
            transients: transients[i].clone(),
            transients_passed: passed[i],
        })
        .collect())
}
