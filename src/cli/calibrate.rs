//! `airlube calibrate STUDY --engine-data FILE.csv --out NEW.toml [--design-point C:V:L]
//! [--report DIR] [--json]`: the engine's TU parameters fitted to a load table and the pitch ratio
//! to a design point (MODEL.md §1.13), written as a new study file.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use super::args::CalibrateArgs;
use super::claim_out;
use super::output::{emit, message, CliError};
use crate::calibrate::pitch::{parse_design_point, DesignPoint};
use crate::calibrate::study_file::calibrated_text;
use crate::calibrate::table::{self, EngineTable};
use crate::calibrate::{calibrate, Calibration, Outcome};
use crate::outdir::atomic::OutputError;
use crate::outdir::{resolved_path, sha256_of_file};
use crate::outdir::{write_new, OutDir, Publish};
use crate::profile::Profile;
use crate::report::figure::{self, Colour, Draw, Figure, Panel, Series, SeriesStyle};
use crate::study::{self, Study};

/// The checked inputs of `calibrate`: the study, the load table, the design point (with the
/// study's profile, whose speeds the pitch must keep within J_max), the claimed report folder and
/// the table's hash.
struct CalibrateRun {
    /// The study.
    study: Study,
    /// The shop-test load table.
    table: EngineTable,
    /// `--design-point`, parsed.
    design: Option<DesignPoint>,
    /// The study's profile, read when a design point is given.
    profile: Option<Profile>,
    /// The claimed `--report` folder.
    report: Option<OutDir>,
    /// SHA-256 of the load table.
    sha: String,
}

/// Reads and checks the inputs of `calibrate` and claims its report folder; the new study file
/// must not exist.
fn check(a: &CalibrateArgs) -> Result<CalibrateRun, CliError> {
    let study = super::load_study(&a.study, &[])?;
    let table = table::load(&a.engine_data).map_err(CliError::input)?;
    let design = a
        .design_point
        .as_deref()
        .map(parse_design_point)
        .transpose()
        .map_err(CliError::input)?;
    if std::fs::symlink_metadata(&a.out).is_ok() {
        return Err(CliError::Input(format!(
            "{}: already exists; calibrate writes a new study file and never replaces one",
            a.out.display()
        )));
    }
    let profile = match (&design, &study.profile) {
        (Some(_), Some(p)) => Some(crate::profile::load(p, &study.plant)?),
        _ => None,
    };
    if let Some(report) = &a.report {
        refuse_study_in_report(&a.out, report)?;
    }
    let mut inputs: Vec<&Path> = vec![a.study.as_path(), a.engine_data.as_path()];
    if profile.is_some() {
        inputs.extend(study.profile.as_deref());
    }
    let report = claim_out(a.report.as_deref(), &inputs, "calibrate")?;
    let (_, sha) = sha256_of_file(&a.engine_data)
        .map_err(|e| CliError::Input(format!("{}: {e}", a.engine_data.display())))?;
    Ok(CalibrateRun {
        study,
        table,
        design,
        profile,
        report,
        sha,
    })
}

/// Refuses a new study file `out` inside the report folder `report`: the report's publish would
/// replace it (`calibration.json`) or a later run refuse the folder for holding it.
fn refuse_study_in_report(out: &Path, report: &Path) -> Result<(), CliError> {
    if resolved_path(out).starts_with(resolved_path(report)) {
        return Err(CliError::Input(format!(
            "--out {} lies inside --report {}: the report folder holds only the report; write the calibrated study elsewhere",
            out.display(),
            report.display()
        )));
    }
    Ok(())
}

/// Runs `airlube calibrate`.
pub(super) fn calibrate_cmd(a: &CalibrateArgs) -> Result<ExitCode, CliError> {
    let mut run = check(a)?;
    let study = &run.study;
    let cal = calibrate(
        &study.plant,
        &run.table,
        run.design.as_ref(),
        run.profile.as_ref(),
        study.plant.limits.j_max,
    )?;
    let text = std::fs::read_to_string(&a.study)
        .map_err(|e| CliError::Input(format!("{}: {e}", a.study.display())))?;
    let name = a
        .engine_data
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let profile_rel = study
        .profile
        .as_deref()
        .and_then(|p| relative_path(p, &a.out));
    let new_text = calibrated_text(&text, &cal, &name, &run.sha, profile_rel.as_deref())
        .map_err(|e| CliError::Input(format!("{}: {e}", a.study.display())))?;
    // The written study must load as it stands (profile path relative to its own folder).
    study::parse(&new_text, &a.out)
        .map_err(|e| CliError::Compute(format!("the calibrated study would not load: {e}")))?;
    // Serialised before anything is written, so a failure leaves no new study behind.
    let json = crate::outdir::atomic::json_text(Path::new("calibration.json"), &cal)
        .map_err(CliError::Write)?;
    write_new(&a.out, new_text.as_bytes())
        .map_err(|e| CliError::Output(format!("{}: {e}", a.out.display())))?;
    if let Some(dir) = run.report.as_mut() {
        dir.publish(Publish::Replace, |stage| {
            write_report(&cal, &name, stage)?;
            let path = stage.join("calibration.json");
            crate::outdir::atomic::write_atomic(&path, json.as_bytes())
                .map_err(|source| OutputError::Io { path, source })
        })
        .map_err(CliError::Write)?;
    }
    if let (Some(w), true) = (&cal.quality.warning, a.json) {
        message(format!("warning: {w}"));
    }
    let out = if a.json {
        json + "\n"
    } else {
        summary_text(&cal, &a.out)
    };
    emit(&out)?;
    Ok(ExitCode::SUCCESS)
}

/// The path of `target` as seen from the folder of the new file `file` ('/'-separated), if both
/// resolve.
fn relative_path(target: &Path, file: &Path) -> Option<String> {
    let target = target.canonicalize().ok()?;
    let parent = match file.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let base = parent.canonicalize().ok()?;
    let (t, b): (Vec<_>, Vec<_>) = (target.components().collect(), base.components().collect());
    let common = t.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let mut parts: Vec<String> = vec!["..".to_string(); b.len() - common];
    parts.extend(
        t[common..]
            .iter()
            .map(|c| c.as_os_str().to_string_lossy().into_owned()),
    );
    Some(parts.join("/"))
}

/// Axis label of a measured column.
fn axis_label(m: &str) -> &'static str {
    match m {
        "sfoc_g_per_kwh" => "SFOC [g/kWh]",
        "scavenge_pressure_bar_abs" => "scavenge pressure [bar abs]",
        "exhaust_temperature_before_turbine_k" => "exhaust temperature before turbine [K]",
        _ => "engine air flow [kg/s]",
    }
}

/// `calibration.png/svg`: measured against model, one panel per measured column.
fn write_report(cal: &Calibration, table_name: &str, dir: &Path) -> Result<(), OutputError> {
    let panels: Vec<Panel> = cal
        .columns
        .iter()
        .map(|c| Panel {
            title: format!("{} (σ = {})", axis_label(c.column), c.sigma),
            x_label: "engine load [% MCR]".into(),
            y_label: axis_label(c.column).into(),
            series: vec![
                Series {
                    label: format!("measured ({table_name})"),
                    x: cal.load_pct.clone(),
                    y: c.measured.clone(),
                    style: SeriesStyle {
                        draw: Draw::Points,
                        colour: Colour::Palette(1),
                    },
                },
                Series {
                    label: "calibrated model".into(),
                    x: cal.load_pct.clone(),
                    y: c.model.clone(),
                    style: SeriesStyle {
                        draw: Draw::LineAndPoints,
                        colour: Colour::Palette(0),
                    },
                },
            ],
            y_range: None,
            x_range: None,
        })
        .collect();
    let cols = if panels.len() > 1 { 2 } else { 1 };
    let rows = panels.len().div_ceil(cols);
    let fig = Figure {
        title: format!("Engine calibration: measured vs model ({table_name})"),
        panels,
        layout: (rows, cols),
        size: (1200, 450 * rows as u32),
    };
    figure::render(&fig, dir, "calibration")
}

/// The human-readable summary.
fn summary_text(cal: &Calibration, out: &Path) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "calibrated study written: {}", out.display());
    let _ = writeln!(
        s,
        "fit: Σ((model − measured)/σ)² = {:.4}, {} degrees of freedom, s² = {:.4}, {} iterations",
        cal.cost, cal.dof, cal.s2, cal.iterations
    );
    let q = &cal.quality;
    let _ = writeln!(
        s,
        "fit quality: s² = {:.3} (warn above {}), largest residual {:+.3} = {:+.2} σ ({} at {:.0} % load; warn beyond {} σ)",
        q.s2,
        crate::calibrate::S2_WARN,
        q.residual,
        q.residual_sigmas,
        q.column,
        q.load_pct,
        crate::calibrate::RESIDUAL_SIGMAS_WARN
    );
    if let Some(w) = &q.warning {
        let _ = writeln!(s, "warning: {w}");
    }
    let _ = writeln!(
        s,
        "\n{:<34} {:>14} {:>14} {:>12}  outcome",
        "parameter", "study", "fitted", "std. error"
    );
    for e in &cal.estimates {
        let se = e.standard_error.map_or("-".into(), |v| format!("{v:.3e}"));
        let outcome = match &e.outcome {
            Outcome::Fitted => "fitted".to_string(),
            Outcome::AtBound => "fitted, at a bound".to_string(),
            Outcome::Held { reason } => format!("held: {reason}"),
        };
        let _ = writeln!(
            s,
            "{:<34} {:>14.6} {:>14.6} {:>12}  {outcome}",
            e.key, e.start, e.value, se
        );
    }
    let _ = writeln!(s, "\nderived");
    for d in &cal.derived {
        let _ = writeln!(
            s,
            "{:<34} {:>14.6} {:>14.6}  {}",
            d.key, d.start, d.value, d.rule
        );
    }
    if !cal.correlation_keys.is_empty() {
        let _ = writeln!(s, "\ncorrelation");
        for (k, row) in cal.correlation_keys.iter().zip(&cal.correlation) {
            let cells: Vec<String> = row.iter().map(|v| format!("{v:>6.3}")).collect();
            let _ = writeln!(s, "{k:<34} {}", cells.join(" "));
        }
    }
    for c in &cal.columns {
        let _ = writeln!(s, "\n{} (σ = {})", c.column, c.sigma);
        for ((l, m), v) in cal.load_pct.iter().zip(&c.measured).zip(&c.model) {
            let _ = writeln!(
                s,
                "  {l:>6.1} %  measured {m:>10.3}  model {v:>10.3}  residual {:>+8.3}",
                v - m
            );
        }
    }
    if let Some(p) = &cal.pitch {
        let _ = writeln!(
            s,
            "\npitch ratio {:.4} (study {}): design point {} at {:.2} rpm (propeller curve {:.2} rpm), {:.0} kW = {:.1} % MCR, J = {:.4}",
            p.value, p.start, p.design_point, p.rpm, p.target_rpm, p.power_kw, p.power_pct_mcr, p.j
        );
        let jmax = p.profile.iter().map(|a| a.j).fold(0.0, f64::max);
        let _ = writeln!(
            s,
            "profile: {} speeds, largest J = {jmax:.4} (limit {})",
            p.profile.len(),
            p.j_max
        );
    }
    s
}
