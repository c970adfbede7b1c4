//! The sweep's result rows (one per design and uncertain sample) as a polars table, written with
//! the report's table helpers (`report::table`) and read back exactly from Parquet by `merge`.

use std::path::Path;

use polars::prelude::{Column as PlColumn, DataFrame, ParquetReader, SerReader};

use super::spec::file_value;
use crate::design::{N_VARIABLES, VARIABLES};
use crate::report::table::write_table;
use crate::report::OutputError;

/// One design under one sample of the uncertain inputs. Design values in file units.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Design index in the sweep.
    pub design: u64,
    /// Uncertain-sample index.
    pub sample: u64,
    /// d_pipe_m, bleed_limit, assist_rating_kw, droop_gain_w_per_pa.
    pub values: [f64; N_VARIABLES],
    /// Assist law name.
    pub assist_law: String,
    /// DR_max of the sample [-].
    pub dr_max: f64,
    /// t_0 of the sample [m].
    pub t_0: f64,
    /// Factor on the profile hours [-].
    pub hours_scale: f64,
    /// Fuel price [USD/t].
    pub fuel_price_per_t: f64,
    /// Annual fuel saved [t/yr].
    pub fuel_saved_t: f64,
    /// Profile net saving [-].
    pub net_saving: f64,
    /// Hours per year with the ALS on [h].
    pub als_on_hours: f64,
    /// Capital cost [USD].
    pub capital_usd: f64,
    /// Net present value [USD].
    pub npv_usd: f64,
    /// Transient checks of the design at the nominal inputs: "passed", "failed: …",
    /// "not needed: the ALS never runs" or "not checked".
    pub transients: String,
}

impl Row {
    /// Whether the design may be chosen: its transient checks did not fail.
    pub fn feasible(&self) -> bool {
        !self.transients.starts_with("failed")
    }
}

/// Names of the scalar `f64` columns after the design values, in [`Row`] order.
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

fn f64_fields(r: &Row) -> [f64; 9] {
    [
        r.dr_max,
        r.t_0,
        r.hours_scale,
        r.fuel_price_per_t,
        r.fuel_saved_t,
        r.net_saving,
        r.als_on_hours,
        r.capital_usd,
        r.npv_usd,
    ]
}

/// The design values of `d` in file units, in [`VARIABLES`] order.
pub fn values_of(d: &crate::design::Design) -> [f64; N_VARIABLES] {
    std::array::from_fn(|i| file_value(d, i))
}

/// The rows as a table (columns: design, sample, the design values, assist_law, the inputs,
/// the results, transients).
pub fn frame(rows: &[Row]) -> Result<DataFrame, OutputError> {
    let mut cols = vec![
        PlColumn::new(
            "design".into(),
            rows.iter().map(|r| r.design).collect::<Vec<u64>>(),
        ),
        PlColumn::new(
            "sample".into(),
            rows.iter().map(|r| r.sample).collect::<Vec<u64>>(),
        ),
    ];
    for (i, var) in VARIABLES.iter().enumerate() {
        cols.push(PlColumn::new(
            var.column.into(),
            rows.iter().map(|r| r.values[i]).collect::<Vec<f64>>(),
        ));
    }
    cols.push(PlColumn::new(
        "assist_law".into(),
        rows.iter()
            .map(|r| r.assist_law.clone())
            .collect::<Vec<String>>(),
    ));
    for (i, name) in F64_COLUMNS.iter().enumerate() {
        cols.push(PlColumn::new(
            (*name).into(),
            rows.iter().map(|r| f64_fields(r)[i]).collect::<Vec<f64>>(),
        ));
    }
    cols.push(PlColumn::new(
        "transients".into(),
        rows.iter()
            .map(|r| r.transients.clone())
            .collect::<Vec<String>>(),
    ));
    DataFrame::new(rows.len(), cols).map_err(|e| OutputError::Frame {
        message: crate::report::atomic::one_line(&e.to_string()),
    })
}

/// Writes `rows` as `dir/stem.csv` and `dir/stem.parquet`.
pub fn write_rows(rows: &[Row], dir: &Path, stem: &str) -> Result<(), OutputError> {
    write_table(&mut frame(rows)?, dir, stem)
}

/// Largest partition read (bytes): far above [`super::MAX_ROWS`] rows of this schema.
const MAX_PARTITION_BYTES: u64 = 1 << 32;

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
    let file = std::fs::File::open(path).map_err(|e| at(&e))?;
    let df = ParquetReader::new(file).finish().map_err(|e| at(&e))?;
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
    let transients = strs("transients")?;
    Ok((0..df.height())
        .map(|i| Row {
            design: design[i],
            sample: sample[i],
            values: [values[0][i], values[1][i], values[2][i], values[3][i]],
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
        })
        .collect())
}
