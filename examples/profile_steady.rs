//! Developer aid for the cost of the steady solve (MODEL.md §1.12), in a form an instruction
//! counter can read, and a record of a fixed set of points for comparing two builds bit for bit.
//! Speed itself is measured by `cargo bench --bench steady` and `--bench points`.
//!
//! `cargo run --release --example profile_steady -- CASE`, CASE one of:
//!
//! * `cold-v`, `warm-v`, `cold-n`, `warm-n`, `als`: solve the cases of `benches/steady.rs` and
//!   `benches/points.rs` `STEADY_COST_N` times (default 100); run under
//!   `valgrind --tool=callgrind --toggle-collect='*solve_point*'` and divide the instruction
//!   count by the number of points solved.
//! * `record FILE`: writes every field of a few hundred points (modes V and N, every assist law,
//!   both conditions, β up to 1, where the continuation may find no connected solution), the
//!   engine state as bits, to FILE; two builds agree when their files are equal.

use std::fmt::Write as _;
use std::path::PathBuf;

use airlube::model::assist::AssistLaw;
use airlube::plant::steady::{solve_point, Mode, PointRequest, SteadyPoint};
use airlube::plant::Ship;
use airlube::study::{self, Study};
use airlube::units::kn_to_mps;

fn reference() -> Study {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("studies/bulker60k.toml");
    study::load(&path).expect("shipped study loads")
}

fn repeats() -> usize {
    std::env::var("STEADY_COST_N")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(100)
}

fn baseline(ship: &Ship, mode: Mode) -> SteadyPoint {
    let req = PointRequest {
        mode,
        beta: 0.0,
        law: AssistLaw::None,
    };
    solve_point(ship, &req, None, None).expect("baseline")
}

/// The β = 0 point of `benches/steady.rs`, cold (`warm` false) or from its neighbour's state.
fn cost_baseline(mode: Mode, neighbour: Mode, warm: bool) {
    let s = reference();
    let ship = Ship::new(&s.plant, "laden").unwrap();
    let start = warm.then(|| baseline(&ship, neighbour).engine_state);
    let req = PointRequest {
        mode,
        beta: 0.0,
        law: AssistLaw::None,
    };
    for _ in 0..repeats() {
        let p = solve_point(&ship, &req, None, start.as_ref()).expect("point");
        assert!(p.feasible);
    }
}

/// The 1,000 ALS points of `benches/points.rs` (laden and ballast, 10–14 kn, droop law, β 0.015 to
/// 0.3, each from its baseline's state), solved `STEADY_COST_N / 100` times (at least once).
fn cost_als_points() {
    let s = reference();
    let ships = [
        Ship::new(&s.plant, "laden").unwrap(),
        Ship::new(&s.plant, "ballast").unwrap(),
    ];
    let bases: Vec<(usize, f64, SteadyPoint)> = (0..50)
        .map(|i| {
            let (k, speed) = (i / 25, kn_to_mps(10.0 + 4.0 * ((i % 25) as f64 / 24.0)));
            (k, speed, baseline(&ships[k], Mode::ShipSpeed(speed)))
        })
        .collect();
    for _ in 0..(repeats() / 100).max(1) {
        let mut solved = 0;
        for (k, speed, base) in &bases {
            for j in 1..=20 {
                let req = PointRequest {
                    mode: Mode::ShipSpeed(*speed),
                    beta: 0.015 * f64::from(j),
                    law: AssistLaw::Droop,
                };
                let p = solve_point(&ships[*k], &req, Some(base.P_s), Some(&base.engine_state));
                solved += usize::from(p.is_ok());
            }
        }
        assert!(solved > 900, "{solved} of 1000 ALS points solved");
    }
}

/// One line per point: the request, then the serialised record (shortest round-trip decimals, so
/// equal lines are equal bits) and the engine state's bits, or the error.
fn record_line(ship: &Ship, req: &PointRequest, base: &SteadyPoint) -> String {
    let mut line = format!("{} {:?} {:?} ", ship.cond.name, req.mode, req.law);
    let p_ref = (req.beta > 0.0).then_some(base.P_s);
    let warm = Some(&base.engine_state);
    match solve_point(ship, req, p_ref, warm) {
        Ok(p) => {
            let x = p.engine_state;
            let bits = [x.f_p, x.p_s, x.p_exh, x.w_as].map(f64::to_bits);
            let json = serde_json::to_string(&p).unwrap();
            write!(line, "{json} {bits:x?}").unwrap();
        }
        Err(e) => write!(line, "β = {}: {e}", req.beta).unwrap(),
    }
    line
}

fn record_points(out: &str) {
    let s = reference();
    let mut text = String::new();
    for cond in ["laden", "ballast"] {
        let ship = Ship::new(&s.plant, cond).unwrap();
        let modes = (0..9)
            .map(|i| Mode::ShipSpeed(kn_to_mps(8.0 + 0.75 * f64::from(i))))
            .chain((0..9).map(|i| Mode::EngineSpeed(1.0 + 0.08 * f64::from(i))));
        for mode in modes {
            let Ok(base) = solve_point(
                &ship,
                &PointRequest {
                    mode,
                    beta: 0.0,
                    law: AssistLaw::None,
                },
                None,
                None,
            ) else {
                writeln!(text, "{cond} {mode:?}: no baseline").unwrap();
                continue;
            };
            for law in [AssistLaw::None, AssistLaw::Droop, AssistLaw::Astatic] {
                let betas = (0..=12).map(|j| 0.025 * f64::from(j) + 0.0013 * f64::from(j % 3));
                for beta in betas.chain([0.45, 0.7, 1.0]) {
                    let req = PointRequest { mode, beta, law };
                    writeln!(text, "{}", record_line(&ship, &req, &base)).unwrap();
                }
            }
        }
    }
    std::fs::write(out, text).unwrap();
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (v, near) = (kn_to_mps(13.0), kn_to_mps(12.5));
    let (n, n_near) = (Mode::EngineSpeed(1.55), Mode::EngineSpeed(1.50));
    match args.iter().map(String::as_str).collect::<Vec<_>>()[..] {
        ["cold-v"] => cost_baseline(Mode::ShipSpeed(v), Mode::ShipSpeed(near), false),
        ["warm-v"] => cost_baseline(Mode::ShipSpeed(v), Mode::ShipSpeed(near), true),
        ["cold-n"] => cost_baseline(n, n_near, false),
        ["warm-n"] => cost_baseline(n, n_near, true),
        ["als"] => cost_als_points(),
        ["record", file] => record_points(file),
        _ => {
            eprintln!("usage: profile_steady cold-v|warm-v|cold-n|warm-n|als|record FILE");
            std::process::exit(2);
        }
    }
}
