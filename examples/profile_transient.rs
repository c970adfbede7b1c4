//! Developer aid: one 600 s transient per mode (the scenarios of `benches/transient.rs`: laden
//! 13 kn, β 0 → 0.2 at 20 s, droop), for instruction-count profiling and for comparing key
//! figures across changes of the integrator. Speed itself is measured by
//! `cargo bench --bench transient`.
//!
//! `cargo run --release --example profile_transient` prints the work counters and every key
//! figure to 17 significant digits.

use std::path::PathBuf;

use airlube::model::assist::AssistLaw;
use airlube::model::control::ControlMode;
use airlube::plant::Ship;
use airlube::study;
use airlube::transient::{run, ScenarioSpec};
use airlube::units::kn_to_mps;

/// Runs the bench's four scenarios once (or those named in `AIRLUBE_SCENARIOS`, e.g. `on_n`)
/// and prints their counters and key figures.
fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let s = study::load(&root.join("studies/bulker60k.toml")).expect("shipped study");
    let ship = Ship::new(&s.plant, "laden").expect("laden");
    let only = std::env::var("AIRLUBE_SCENARIOS").unwrap_or_default();
    for (kind, t_off) in [("on", None), ("on_off", Some(320.0))] {
        for (label, mode) in [
            ("n", ControlMode::EngineSpeed),
            ("v", ControlMode::ShipSpeed),
        ] {
            let name = format!("{kind}_{label}");
            if !only.is_empty() && !only.split(',').any(|o| o == name) {
                continue;
            }
            let spec = ScenarioSpec {
                name,
                mode,
                law: AssistLaw::Droop,
                speed: kn_to_mps(13.0),
                beta: 0.2,
                t_on: 20.0,
                t_off,
                t_end: 600.0,
            };
            let r = run(&ship, &spec).expect("transient");
            let st = r.stats;
            println!(
                "{}: rhs {} (jac {}) jac {} lu {} steps {} accepted {} rejected {}",
                spec.name,
                st.n_rhs + st.n_rhs_jac,
                st.n_rhs_jac,
                st.n_jac,
                st.n_lu,
                st.n_steps,
                st.n_accepted,
                st.n_rejected
            );
            let f = &r.figures;
            for (k, x) in [
                ("P_s_min", f.P_s_min),
                ("P_s_max", f.P_s_max),
                ("P_s_dip", f.P_s_dip),
                ("AFR_min", f.AFR_min),
                ("W_as_peak", f.W_as_peak),
                ("dV_final_kn", f.dV_final_kn),
                ("dn_final", f.dn_final),
                ("max_dn_rel", f.max_dn_rel),
                ("valve_saturated_s", f.valve_saturated_s),
            ] {
                println!("  {k} {x:.17e}");
            }
            match f.t_settle {
                Some(t) => println!("  t_settle {t:.17e}"),
                None => println!("  t_settle not settled"),
            }
            let y: Vec<String> = r.y_final.iter().map(|v| format!("{v:.17e}")).collect();
            println!("  y_final {}", y.join(" "));
        }
    }
}
