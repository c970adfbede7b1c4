//! The engine-maker / shop-test load table read by `airlube calibrate` (MODEL.md §1.13): a strict
//! CSV parser that refuses anything it cannot use with the file, row, column, value and what is
//! allowed.
//!
//! The table is read here, not by polars' CSV reader (which reads the report's tables back in
//! the tests): a refusal must name the file's line, and polars reports neither the line of a bad
//! cell nor that of a skipped comment or blank line; it infers a column's type from its cells
//! (a typo turns a numeric column into text instead of a refusal at its cell); and a table of at
//! most [`MAX_ROWS`] rows of plain numbers needs none of its quoting or type machinery. A quoted
//! cell is refused with its line: as not a number, or, with a comma inside, as a row of the
//! wrong width.

use std::path::{Path, PathBuf};

use crate::outdir::atomic::clip;
use crate::params::spec::format_number;

/// Largest table file read \[bytes\]: a load table is a few hundred bytes.
pub const MAX_FILE_BYTES: u64 = 64 * 1024;
/// Fewest load points accepted: the fit needs a rating row and a load dependence.
pub const MIN_ROWS: usize = 3;
/// Most load points accepted: shop tests have 4–8, engine-maker tables rarely more than 20.
pub const MAX_ROWS: usize = 60;
/// Largest relative difference between a row's power and load_pct/100 × the 100 % row's power.
pub const LOAD_TOLERANCE: f64 = 0.02;

/// A measured column of the table, with the model quantity it is compared with (MODEL.md §1.13).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Measured {
    /// Specific fuel oil consumption G_f/P_B [g/kWh].
    Sfoc,
    /// Scavenge receiver pressure P_s [bar abs].
    ScavengePressure,
    /// Exhaust receiver temperature before the turbine T_exh \[K\].
    ExhaustTemperature,
    /// Engine air flow G_a [kg/s].
    AirFlow,
}

impl Measured {
    /// Every measured column, in table order.
    pub const ALL: [Measured; 4] = [
        Measured::Sfoc,
        Measured::ScavengePressure,
        Measured::ExhaustTemperature,
        Measured::AirFlow,
    ];

    /// The column name in the CSV header (units in the name).
    pub fn column(self) -> &'static str {
        match self {
            Measured::Sfoc => "sfoc_g_per_kwh",
            Measured::ScavengePressure => "scavenge_pressure_bar_abs",
            Measured::ExhaustTemperature => "exhaust_temperature_before_turbine_k",
            Measured::AirFlow => "air_flow_kg_per_s",
        }
    }

    /// Stated measurement uncertainty (one standard deviation, column units) that scales the
    /// column's residuals (MODEL.md §1.13): shop-test repeatability of SFOC 1 g/kWh (about 0.6 %,
    /// ISO 3046 fuel metering and LHV correction), scavenge pressure 0.02 bar, exhaust temperature
    /// 5 K (thermocouple in the receiver), air flow 0.25 kg/s (about 1.5 % at MCR, derived from the
    /// turbocharger map or a nozzle).
    pub fn sigma(self) -> f64 {
        match self {
            Measured::Sfoc => 1.0,
            Measured::ScavengePressure => 0.02,
            Measured::ExhaustTemperature => 5.0,
            Measured::AirFlow => 0.25,
        }
    }

    /// Accepted range of a value (column units): wider than any two-stroke engine's table.
    pub fn range(self) -> (f64, f64) {
        match self {
            Measured::Sfoc => (140.0, 300.0),
            Measured::ScavengePressure => (1.0, 6.0),
            Measured::ExhaustTemperature => (400.0, 900.0),
            Measured::AirFlow => (0.1, 500.0),
        }
    }
}

/// Required columns and their accepted ranges.
const LOAD: (&str, f64, f64) = ("load_pct", 10.0, 120.0);
const SPEED: (&str, f64, f64) = ("speed_rpm", 20.0, 1000.0);
const POWER: (&str, f64, f64) = ("power_kw", 100.0, 100_000.0);

/// One load point: the engine speed and power it was run at and what was measured there.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadPoint {
    /// Load in per cent of MCR [%].
    pub load_pct: f64,
    /// Engine speed [rev/s].
    pub n: f64,
    /// Brake power \[W\].
    pub p_b: f64,
    /// Measured values of the table's measured columns, in the order of [`EngineTable::measured`].
    pub values: Vec<f64>,
}

/// A validated load table.
#[derive(Debug, Clone, PartialEq)]
pub struct EngineTable {
    /// The file read.
    pub path: PathBuf,
    /// The measured columns present, in [`Measured::ALL`] order.
    pub measured: Vec<Measured>,
    /// The load points, in file order.
    pub rows: Vec<LoadPoint>,
}

impl EngineTable {
    /// The 100 % load row (the rating: MCR speed and power); [`parse`] refuses a table without.
    pub fn rating(&self) -> Option<&LoadPoint> {
        self.rows.iter().find(|r| r.load_pct == 100.0)
    }

    /// The measured values of column `m` (column units), one per row, if the table has it.
    pub fn column(&self, m: Measured) -> Option<Vec<f64>> {
        let k = self.measured.iter().position(|&c| c == m)?;
        Some(self.rows.iter().map(|r| r.values[k]).collect())
    }
}

/// Reads and validates the load table at `path` (bounded size; see [`parse`]).
pub fn load(path: &Path) -> Result<EngineTable, String> {
    let shown = path.display();
    let meta = std::fs::metadata(path).map_err(|e| format!("{shown}: cannot read: {e}"))?;
    if !meta.is_file() {
        return Err(format!("{shown}: not a regular file"));
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(format!(
            "{shown}: {} bytes (allowed: at most {MAX_FILE_BYTES} bytes, {MAX_ROWS} load points)",
            meta.len()
        ));
    }
    let text = std::fs::read_to_string(path).map_err(|e| format!("{shown}: cannot read: {e}"))?;
    parse(&text, path)
}

/// Parses a load table: a header naming `load_pct, speed_rpm, power_kw` (required) and any of
/// the [`Measured`] columns, then one line per load point, comma-separated plain numbers; empty
/// lines and lines starting with `#` are skipped. Refuses unknown, duplicate or missing columns,
/// non-numeric or out-of-range cells, rows of the wrong width, duplicate loads, a power that is not
/// load_pct/100 of the 100 % row's (±2 %), no 100 % row, and fewer than [`MIN_ROWS`] or more than
/// [`MAX_ROWS`] rows.
pub fn parse(text: &str, path: &Path) -> Result<EngineTable, String> {
    let shown = path.display().to_string();
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (header_line, header) = lines
        .next()
        .ok_or_else(|| format!("{shown}: empty table (needs a header and {MIN_ROWS} rows)"))?;
    let (names, required, measured) = columns(&shown, header_line, header)?;
    let index = |name: &str| names.iter().position(|n| *n == name);
    let mut rows = Vec::new();
    for (line, l) in lines {
        if rows.len() == MAX_ROWS {
            return Err(format!(
                "{shown}: line {line}: more than {MAX_ROWS} load points (allowed: {MIN_ROWS}–{MAX_ROWS})"
            ));
        }
        let cells: Vec<&str> = l.split(',').map(str::trim).collect();
        if cells.len() != names.len() {
            return Err(format!(
                "{shown}: line {line}: {} cells, the header has {} columns",
                cells.len(),
                names.len()
            ));
        }
        let cell = |k: usize, lo: f64, hi: f64| -> Result<f64, String> {
            let raw = cells[k];
            let v: f64 = raw.parse().map_err(|_| {
                format!(
                    "{shown}: line {line}, column `{}`: `{}` is not a number (allowed: {lo}–{hi})",
                    names[k],
                    clip(raw)
                )
            })?;
            if !(v.is_finite() && (lo..=hi).contains(&v)) {
                return Err(format!(
                    "{shown}: line {line}, column `{}`: {} is out of range (allowed: {lo}–{hi})",
                    names[k],
                    format_number(v)
                ));
            }
            Ok(v)
        };
        let load_pct = cell(required[0], LOAD.1, LOAD.2)?;
        let rpm = cell(required[1], SPEED.1, SPEED.2)?;
        let kw = cell(required[2], POWER.1, POWER.2)?;
        let mut values = Vec::with_capacity(measured.len());
        for m in &measured {
            let (lo, hi) = m.range();
            values.push(cell(index(m.column()).unwrap_or(0), lo, hi)?);
        }
        if rows
            .iter()
            .any(|r: &(usize, LoadPoint)| r.1.load_pct == load_pct)
        {
            return Err(format!(
                "{shown}: line {line}, column `load_pct`: load {load_pct} % appears twice"
            ));
        }
        rows.push((
            line,
            LoadPoint {
                load_pct,
                n: rpm / 60.0,
                p_b: kw * 1e3,
                values,
            },
        ));
    }
    if rows.len() < MIN_ROWS {
        return Err(format!(
            "{shown}: {} load points (allowed: {MIN_ROWS}–{MAX_ROWS})",
            rows.len()
        ));
    }
    check_loads(&shown, &rows)?;
    Ok(EngineTable {
        path: path.to_path_buf(),
        measured,
        rows: rows.into_iter().map(|(_, r)| r).collect(),
    })
}

/// The header's column names, the positions of `load_pct, speed_rpm, power_kw` among them, and
/// the measured columns present.
type Columns<'h> = (Vec<&'h str>, [usize; 3], Vec<Measured>);

/// The header's column names, the positions of the required columns and the measured columns
/// present; unknown, duplicate or missing required columns are refused.
fn columns<'h>(shown: &str, header_line: usize, header: &'h str) -> Result<Columns<'h>, String> {
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let allowed: Vec<&str> = [LOAD.0, SPEED.0, POWER.0]
        .into_iter()
        .chain(Measured::ALL.iter().map(|m| m.column()))
        .collect();
    for (k, name) in names.iter().enumerate() {
        if !allowed.contains(name) {
            return Err(format!(
                "{shown}: line {header_line}: unknown column `{}` (allowed: {})",
                clip(name),
                allowed.join(", ")
            ));
        }
        if names[..k].contains(name) {
            return Err(format!(
                "{shown}: line {header_line}: column `{}` appears twice",
                clip(name)
            ));
        }
    }
    let index = |name: &str| names.iter().position(|n| *n == name);
    let mut required = [0usize; 3];
    for (slot, (name, _, _)) in required.iter_mut().zip([LOAD, SPEED, POWER]) {
        *slot = index(name).ok_or_else(|| {
            format!("{shown}: line {header_line}: missing required column `{name}`")
        })?;
    }
    let measured: Vec<Measured> = Measured::ALL
        .into_iter()
        .filter(|m| index(m.column()).is_some())
        .collect();
    Ok((names, required, measured))
}

/// Refuses a table without a 100 % row, or a row whose power is not load_pct/100 of it within
/// [`LOAD_TOLERANCE`] (`rows` carry their line numbers).
fn check_loads(shown: &str, rows: &[(usize, LoadPoint)]) -> Result<(), String> {
    let rating = rows
        .iter()
        .find(|r| r.1.load_pct == 100.0)
        .map(|r| r.1.p_b)
        .ok_or_else(|| {
            format!("{shown}: no row with load_pct = 100 (the rating: MCR speed and power)")
        })?;
    for (line, r) in rows {
        let expected = rating * r.load_pct / 100.0;
        if ((r.p_b - expected) / expected).abs() > LOAD_TOLERANCE {
            return Err(format!(
                "{shown}: line {line}, column `power_kw`: {} kW is not {} % of the 100 % row's {} kW (allowed: {:.1}–{:.1} kW, ±{} %)",
                r.p_b / 1e3,
                r.load_pct,
                rating / 1e3,
                expected * (1.0 - LOAD_TOLERANCE) / 1e3,
                expected * (1.0 + LOAD_TOLERANCE) / 1e3,
                LOAD_TOLERANCE * 100.0
            ));
        }
    }
    Ok(())
}
