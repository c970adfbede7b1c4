//! `airlube steady` (one steady operating point, MODEL.md §1.12) and `airlube resistance` (the
//! resistance breakdown at one speed, or the speed–power table; §1.4, §4.6).

use std::path::Path;
use std::process::ExitCode;

use super::args::{ResistanceArgs, SteadyArgs, SupplyArg};
use super::output::{emit, json_out, CliError};
use super::{claim_out, EXIT_COMPUTE};
use crate::model::assist::AssistLaw;
use crate::outdir::{OutDir, Publish};
use crate::params::blower::{BLOWER_FLOW_FRAC, BLOWER_RATING_KW};
use crate::params::spec::Ranged;
use crate::plant::steady::{
    solve_blower_pair, solve_pair, BlowerPoint, Limit, Mode, PointRequest, SteadyPoint,
};
use crate::plant::Ship;
use crate::report::provenance::Provenance;
use crate::speed_power as sp;
use crate::study::input::format_number as num;
use crate::study::overrides::Override;
use crate::study::Study;
use crate::units::kn_to_mps;

/// Largest `--speed-kn` accepted: beyond any merchant ship (the resistance method's own validity
/// is checked by the solver).
const MAX_SPEED_KN: f64 = 40.0;
/// Largest `--engine-rpm` accepted: beyond any low- or medium-speed propulsion engine (the
/// engine's own n_max is checked by the solver).
const MAX_ENGINE_RPM: f64 = 1000.0;

/// The checked arguments of `steady`: the point to solve on the condition's ship.
struct SteadyRun<'s> {
    /// The ship in the requested condition.
    ship: Ship<'s>,
    /// Mode, bleed fraction and assist law of the point.
    req: PointRequest,
    /// The blower's flow set point β_bl when the blower supplies the air (MODEL.md §7.2).
    blower: Option<f64>,
}

/// The ship of `condition` in `study` (read from `path`), refused as input when unknown.
fn ship_of<'s>(study: &'s Study, condition: &str, path: &Path) -> Result<Ship<'s>, CliError> {
    Ship::new(&study.plant, condition)
        .map_err(|e| CliError::Input(format!("{}: --condition: {e}", path.display())))
}

/// Checks the arguments of `steady` against `study`: the condition, the speed or engine speed,
/// the bleed fraction, the engine's envelope.
fn check_steady<'s>(a: &SteadyArgs, study: &'s Study) -> Result<SteadyRun<'s>, CliError> {
    let ship = ship_of(study, &a.condition, &a.study)?;
    let mode = match (a.speed_kn, a.engine_rpm) {
        (Some(v), _) if v > 0.0 && v <= MAX_SPEED_KN => Mode::ShipSpeed(kn_to_mps(v)),
        (Some(v), _) => {
            return Err(CliError::Input(format!(
                "--speed-kn {}: allowed: 0 < V ≤ {MAX_SPEED_KN} kn",
                num(v)
            )))
        }
        (None, Some(r)) if r > 0.0 && r <= MAX_ENGINE_RPM => Mode::EngineSpeed(r / 60.0),
        (None, Some(r)) => {
            return Err(CliError::Input(format!(
                "--engine-rpm {}: allowed: 0 < n ≤ {MAX_ENGINE_RPM} 1/min",
                num(r)
            )))
        }
        (None, None) => return Err(CliError::input("give --speed-kn or --engine-rpm")),
    };
    let beta = a.bleed_fraction;
    if !(0.0..1.0).contains(&beta) {
        return Err(CliError::Input(format!(
            "--bleed-fraction {}: allowed: 0 ≤ β < 1",
            num(beta)
        )));
    }
    within_envelope(&ship, mode)
        .map_err(|e| CliError::Input(format!("{}: {e}", a.study.display())))?;
    let law: AssistLaw = a.assist.into();
    let blower =
        match a.air_supply {
            SupplyArg::Bleed => None,
            SupplyArg::Blower if beta != 0.0 => return Err(CliError::input(
                "--bleed-fraction: not with --air-supply blower (the blower bleeds no air; give \
                 --blower-flow-frac)",
            )),
            SupplyArg::Blower => Some(study.plant.blower.flow_frac),
        };
    Ok(SteadyRun {
        ship,
        req: PointRequest { mode, beta, law },
        blower,
    })
}

/// `study` with the blower's flow set point and rating of `--blower-flow-frac` and
/// `--blower-rating-kw` (each within its design variable's domain, only with
/// `--air-supply blower`).
fn with_blower_args(a: &SteadyArgs, mut study: Study) -> Result<Study, CliError> {
    let given = a.blower_flow_frac.is_some() || a.blower_rating_kw.is_some();
    if given && a.air_supply != SupplyArg::Blower {
        return Err(CliError::input(
            "--blower-flow-frac, --blower-rating-kw: only with --air-supply blower",
        ));
    }
    let b = &mut study.plant.blower;
    for (flag, value, spec, field) in [
        (
            "--blower-flow-frac",
            a.blower_flow_frac,
            &BLOWER_FLOW_FRAC,
            &mut b.flow_frac,
        ),
        (
            "--blower-rating-kw",
            a.blower_rating_kw,
            &BLOWER_RATING_KW,
            &mut b.rating,
        ),
    ] {
        let Some(v) = value else { continue };
        if !(v.is_finite() && v >= spec.lo && v <= spec.hi) {
            return Err(CliError::Input(format!(
                "{flag} {}: allowed: {}",
                num(v),
                spec.allowed()
            )));
        }
        *field = spec.to_si(v);
    }
    study
        .plant
        .blower
        .validate()
        .map_err(|e| CliError::Input(e.to_string()))?;
    Ok(study)
}

/// The `--json` output of a solved steady point: its §4.1 fields, then the condition's sea
/// margin [-] (in `R_t`).
#[derive(serde::Serialize)]
struct PointJson<'a> {
    #[serde(flatten)]
    point: &'a SteadyPoint,
    sea_margin: f64,
}

/// The `--json` output of a steady point that did not solve: what was asked and why.
#[derive(serde::Serialize)]
struct Unsolved<'a> {
    cond: &'a str,
    mode: &'static str,
    assist: &'static str,
    beta: f64,
    feasible: bool,
    violated: [Limit; 1],
    status: String,
}

/// The `--json` output of a blower point that did not solve: what was asked and why.
#[derive(serde::Serialize)]
struct BlowerUnsolved<'a> {
    cond: &'a str,
    mode: &'static str,
    air_supply: &'static str,
    beta_bl: f64,
    feasible: bool,
    violated: [Limit; 1],
    status: String,
}

/// Runs `airlube steady`. A point that does not solve is exit 3: with `--json`, after printing
/// an object that says so.
pub(super) fn steady_cmd(a: &SteadyArgs, sets: &[Override]) -> Result<ExitCode, CliError> {
    let study = with_blower_args(a, super::load_study(&a.study, sets)?)?;
    let run = check_steady(a, &study)?;
    if let Some(beta_bl) = run.blower {
        return blower_cmd(a, &run, beta_bl);
    }
    match solve_pair(&run.ship, &run.req, None) {
        Ok(pair) => {
            let margin = run.ship.cond.sea_margin;
            let text = if a.json {
                json_out(&PointJson {
                    point: &pair.point,
                    sea_margin: margin,
                })?
            } else if margin > 0.0 {
                // R_t above is the margined resistance (MODEL.md §7.1): say so.
                steady_table(&pair.point).replacen(
                    "\nresistance ratio C_r",
                    &format!(
                        "\n{:<28} {:>22} %\nresistance ratio C_r",
                        "sea margin m_sea (in R_t)",
                        format!("{:.1}", 100.0 * margin)
                    ),
                    1,
                )
            } else {
                steady_table(&pair.point)
            };
            emit(&text)?;
            Ok(ExitCode::SUCCESS)
        }
        Err(e) if a.json => {
            emit(&json_out(&Unsolved {
                cond: &a.condition,
                mode: run.req.mode.label(),
                assist: run.req.law.name(),
                beta: run.req.beta,
                feasible: false,
                violated: [Limit::Converged],
                status: e.to_string(),
            })?)?;
            Ok(ExitCode::from(EXIT_COMPUTE))
        }
        Err(e) => Err(CliError::Point(e)),
    }
}

/// `steady --air-supply blower`: the blower point at flow set point `beta_bl` (MODEL.md §7.2).
fn blower_cmd(a: &SteadyArgs, run: &SteadyRun<'_>, beta_bl: f64) -> Result<ExitCode, CliError> {
    match solve_blower_pair(&run.ship, run.req.mode, beta_bl) {
        Ok(pair) => {
            let text = if a.json {
                json_out(&pair.point)?
            } else {
                blower_table(&pair.point)
            };
            emit(&text)?;
            Ok(ExitCode::SUCCESS)
        }
        Err(e) if a.json => {
            emit(&json_out(&BlowerUnsolved {
                cond: &a.condition,
                mode: run.req.mode.label(),
                air_supply: "blower",
                beta_bl,
                feasible: false,
                violated: [Limit::Converged],
                status: e.to_string(),
            })?)?;
            Ok(ExitCode::from(EXIT_COMPUTE))
        }
        Err(e) => Err(CliError::Point(e)),
    }
}

/// The checked arguments of `resistance`.
struct ResistanceRun<'s> {
    /// The ship in the requested condition.
    ship: Ship<'s>,
    /// The speeds [kn]: one for the breakdown, several for the table.
    speeds_kn: Vec<f64>,
    /// The claimed output folder (`--out`, with `--speeds` only).
    out: Option<OutDir>,
    /// The ship in the `--compare` condition.
    compare: Option<Ship<'s>>,
}

/// Checks the arguments of `resistance` against `study`: the condition, the speeds (within the
/// condition's method), `--out` (with `--speeds` only) and its folder.
fn check_resistance<'s>(
    a: &ResistanceArgs,
    study: &'s Study,
) -> Result<ResistanceRun<'s>, CliError> {
    let ship = ship_of(study, &a.condition, &a.study)?;
    let speeds_kn = match (a.speed_kn, a.speeds.as_deref()) {
        (Some(v), _) if v > 0.0 && v <= MAX_SPEED_KN => vec![v],
        (Some(v), _) => {
            return Err(CliError::Input(format!(
                "--speed-kn {}: allowed: 0 < V ≤ {MAX_SPEED_KN} kn",
                num(v)
            )))
        }
        (None, Some(spec)) => sp::parse_speeds(spec, MAX_SPEED_KN).map_err(CliError::input)?,
        (None, None) => return Err(CliError::input("give --speed-kn or --speeds")),
    };
    if let Some(e) = speeds_kn
        .iter()
        .find_map(|&v| sp::method_range(&ship, kn_to_mps(v)).err())
    {
        return Err(CliError::Input(format!("{}: {e}", a.study.display())));
    }
    if a.out.is_some() && a.speeds.is_none() {
        return Err(CliError::input(
            "--out: allowed only with --speeds (the speed–power table and figure)",
        ));
    }
    let compare = match &a.compare {
        Some(_) if a.speeds.is_none() => {
            return Err(CliError::input(
                "--compare: allowed only with --speeds (the comparison table)",
            ))
        }
        Some(name) => {
            let other = ship_of(study, name, &a.study)?;
            if let Some(e) = speeds_kn
                .iter()
                .find_map(|&v| sp::method_range(&other, kn_to_mps(v)).err())
            {
                return Err(CliError::Input(format!("{}: {e}", a.study.display())));
            }
            Some(other)
        }
        None => None,
    };
    let out = claim_out(a.out.as_deref(), &[&a.study], "resistance")?;
    Ok(ResistanceRun {
        ship,
        speeds_kn,
        out,
        compare,
    })
}

/// Runs `airlube resistance`: the breakdown of the condition's resistance method at
/// `--speed-kn`, or the speed–power table at the speeds of `--speeds` (`a:b:step`), also written
/// into `--out`.
pub(super) fn resistance_cmd(a: &ResistanceArgs, sets: &[Override]) -> Result<ExitCode, CliError> {
    let study = super::load_study(&a.study, sets)?;
    let mut run = check_resistance(a, &study)?;
    let ship = &run.ship;
    let text = if a.speeds.is_some() {
        let rows = sp::table(ship, &run.speeds_kn);
        if let Some(dir) = run.out.as_mut() {
            let meta = Provenance::collect(None, &[("study", a.study.as_path())]).key_values();
            dir.publish(Publish::Replace, |stage| {
                sp::write_outputs(ship, &rows, stage, &meta)
            })
            .map_err(CliError::Write)?;
        }
        match (&run.compare, a.json) {
            (Some(other), true) => json_out(&sp::comparison_json(ship, other, &run.speeds_kn))?,
            (Some(other), false) => sp::comparison_text(ship, other, &run.speeds_kn),
            (None, true) => json_out(&sp::table_json(&rows))?,
            (None, false) => sp::table_text(ship, &rows),
        }
    } else {
        let v = kn_to_mps(run.speeds_kn[0]);
        let b = sp::at(ship, v);
        if a.json {
            json_out(&sp::breakdown_json(ship, &b, v))?
        } else {
            sp::breakdown_text(ship, &b, v)
        }
    };
    emit(&text)?;
    Ok(ExitCode::SUCCESS)
}

/// Refuses, in the user's terms, a requested speed the model cannot stand behind: a ship speed
/// outside the condition's resistance method (its regression range, table or Froude limit), an
/// engine speed above the engine's highest speed n_max (MODEL.md §4.3 item 5).
fn within_envelope(ship: &Ship<'_>, mode: Mode) -> Result<(), String> {
    match mode {
        Mode::ShipSpeed(v) => crate::speed_power::method_range(ship, v),
        Mode::EngineSpeed(n) if n > ship.plant.controllers.n_max * (1.0 + 1e-12) => Err(format!(
            "the engine cannot reach {} rpm: its highest speed n_max is {} rpm",
            num(n * 60.0),
            num(ship.plant.controllers.n_max * 60.0)
        )),
        Mode::EngineSpeed(_) => Ok(()),
    }
}

/// A readable table of one steady point in the units a designer reads (kn, 1/min, kN, kW,
/// bar, °C, kg/h of fuel; `--json` keeps SI).
pub fn steady_table(p: &SteadyPoint) -> String {
    table_text(point_rows(p))
}

/// Rows of [`steady_table`] that belong to the bleed (valve, assist) and not to a blower point.
const BLEED_ROWS: [&str; 4] = [
    "bleed fraction β",
    "assist power W_as (el.)",
    "valve outlet P_bp",
    "valve opening u_v",
];

/// A readable table of one blower point (MODEL.md §7.2), with units: the engine rows of
/// [`steady_table`] and the blower's air side in place of the valve and the assist.
pub fn blower_table(b: &BlowerPoint) -> String {
    let p = &b.point;
    let mut rows: Vec<(&str, String, &str)> = point_rows(p)
        .into_iter()
        .filter(|(name, _, _)| !BLEED_ROWS.contains(name))
        .collect();
    let at = rows
        .iter()
        .position(|(name, _, _)| *name == "ALS air flow G_als")
        .map_or(rows.len(), |i| i + 1);
    let blower_rows: Vec<(&str, String, &str)> = vec![
        ("air supply", "blower".into(), ""),
        (
            "blower flow set point β_bl",
            format!("{:.4}", b.beta_bl),
            "-",
        ),
        ("blower outlet P_bl", format!("{:.4}", b.P_bl / 1e5), "bar"),
        (
            "blower pressure ratio",
            format!("{:.4}", b.pressure_ratio),
            "-",
        ),
        (
            "blower power W_bl (el.)",
            format!("{:.1} ({:.1})", b.W_bl / 1e3, p.W_el / 1e3),
            "kW",
        ),
        ("blower saturated", b.blower_saturated.to_string(), ""),
    ];
    rows.splice(at..at, blower_rows);
    table_text(rows)
}

/// The rows of a point's table: name, value, unit.
fn point_rows(p: &SteadyPoint) -> Vec<(&'static str, String, &'static str)> {
    let fmt_u = |u: Option<f64>| {
        u.map_or("none (no opening passes the flow)".to_string(), |u| {
            format!("{u:.4}")
        })
    };
    let bar = |pa: f64| format!("{:.4}", pa / 1e5);
    let rows: Vec<(&str, String, &str)> = vec![
        ("condition", p.cond.clone(), ""),
        (
            "mode / assist",
            format!("{} / {}", p.mode.label(), p.assist.name()),
            "",
        ),
        ("status", p.status.to_string(), ""),
        ("bleed fraction β", format!("{:.4}", p.beta), "-"),
        ("ALS air flow G_als", format!("{:.4}", p.G_als), "kg/s"),
        ("ship speed", format!("{:.4}", p.V_kn), "kn"),
        ("engine speed", format!("{:.3}", p.rpm), "1/min"),
        ("advance ratio J", format!("{:.5}", p.J), "-"),
        ("K_T / K_Q", format!("{:.6} / {:.7}", p.K_T, p.K_Q), "-"),
        ("thrust T_p", format!("{:.1}", p.T_p / 1e3), "kN"),
        ("resistance R_t", format!("{:.1}", p.R_t / 1e3), "kN"),
        ("resistance ratio C_r", format!("{:.6}", p.C_r), "-"),
        ("air layer t_a", format!("{:.3}", p.t_a * 1e3), "mm"),
        ("engine torque Q_e", format!("{:.1}", p.Q_e / 1e3), "kN m"),
        ("brake power P_B", format!("{:.2}", p.P_B / 1e3), "kW"),
        ("load P_B/P_MCR", format!("{:.2}", p.load * 100.0), "%"),
        ("fuel rack F_p", format!("{:.6}", p.F_p), "-"),
        ("scavenge pressure P_s", bar(p.P_s), "bar"),
        ("compressor outlet P_c", bar(p.P_c), "bar"),
        ("exhaust receiver P_exh", bar(p.P_exh), "bar"),
        (
            "exhaust temperature T_exh",
            format!("{:.1}", p.T_exh - 273.15),
            "°C",
        ),
        (
            "air flow G_a / G_c",
            format!("{:.4} / {:.4}", p.G_a, p.G_c),
            "kg/s",
        ),
        ("fuel flow G_f", format!("{:.1}", p.G_f * 3600.0), "kg/h"),
        ("air-fuel ratio AFR", format!("{:.3}", p.AFR), "-"),
        (
            "turbine / compressor power",
            format!("{:.1} / {:.1}", p.W_T / 1e3, p.W_c / 1e3),
            "kW",
        ),
        (
            "assist power W_as (el.)",
            format!("{:.1} ({:.1})", p.W_as / 1e3, p.W_el / 1e3),
            "kW",
        ),
        ("SFOC", format!("{:.3}", p.SFOC), "g/kWh"),
        (
            "genset fuel G_gen",
            format!("{:.1}", p.G_gen * 3600.0),
            "kg/h",
        ),
        (
            "total fuel FOC",
            format!("{:.1}", p.FOC_total * 3600.0),
            "kg/h",
        ),
        ("valve outlet P_bp", bar(p.P_bp), "bar"),
        ("pipe outlet P_N", bar(p.P_N), "bar"),
        ("valve opening u_v", fmt_u(p.u_v), "-"),
        (
            "pipe outlet velocity",
            format!("{:.2}", p.u_pipe_max),
            "m/s",
        ),
        (
            "net fuel saving",
            format!("{:.3}", p.net_saving * 100.0),
            "%",
        ),
        ("feasible", p.feasible.to_string(), ""),
        (
            "violated",
            if p.violated.is_empty() {
                "-".into()
            } else {
                Limit::names(&p.violated).join(", ")
            },
            "",
        ),
    ];
    rows
}

/// Rows as aligned text lines.
fn table_text(rows: Vec<(&str, String, &str)>) -> String {
    let mut out = String::new();
    for (name, value, unit) in rows {
        let line = format!("{name:<28} {value:>22} {unit}");
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The typed `--json` objects of an unsolved point write what the `json!` objects they
    /// replace wrote, byte for byte.
    #[test]
    fn unsolved_objects_keep_their_keys_and_order() {
        let bleed = Unsolved {
            cond: "laden",
            mode: Mode::ShipSpeed(6.0).label(),
            assist: AssistLaw::Droop.name(),
            beta: 0.1,
            feasible: false,
            violated: [Limit::Converged],
            status: "no root".into(),
        };
        let was = serde_json::json!({
            "cond": "laden",
            "mode": Mode::ShipSpeed(6.0).label(),
            "assist": AssistLaw::Droop.name(),
            "beta": 0.1,
            "feasible": false,
            "violated": [Limit::Converged],
            "status": "no root",
        });
        assert_eq!(json_out(&bleed).unwrap(), format!("{was}\n"));
        let blower = BlowerUnsolved {
            cond: "ballast",
            mode: Mode::EngineSpeed(1.5).label(),
            air_supply: "blower",
            beta_bl: 0.25,
            feasible: false,
            violated: [Limit::Converged],
            status: "no root".into(),
        };
        let was = serde_json::json!({
            "cond": "ballast",
            "mode": Mode::EngineSpeed(1.5).label(),
            "air_supply": "blower",
            "beta_bl": 0.25,
            "feasible": false,
            "violated": [Limit::Converged],
            "status": "no root",
        });
        assert_eq!(json_out(&blower).unwrap(), format!("{was}\n"));
        let nan = Unsolved {
            beta: f64::NAN,
            ..bleed
        };
        let e = json_out(&nan).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("standard output: key beta is NaN"),
            "{e}"
        );
    }
}
