//! The README cannot go stale: its quoted outputs are produced again by the binary and compared
//! line by line, and its prose figures against the values they quote. The steady figures are
//! themselves pinned to MODEL.md §5.7/§5.8 (tests/steady_plant.rs, tests/model_revisions.rs).

mod common;

use common::root;

use std::path::Path;

fn readme() -> String {
    std::fs::read_to_string(root().join("README.md")).unwrap()
}

fn airlube(args: &[&str]) -> String {
    let out = common::airlube()
        .current_dir(root())
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// The lines of the first ```text block of `readme` that starts with `first`.
fn block<'a>(readme: &'a str, first: &str) -> Vec<&'a str> {
    let start = readme
        .find(&format!("```text\n{first}"))
        .unwrap_or_else(|| panic!("README has no block starting {first:?}"));
    let body = &readme[start + "```text\n".len()..];
    let end = body.find("```").unwrap();
    body[..end].lines().collect()
}

/// The optimisation summary quoted under "What it answers for the shipped study" is what
/// `airlube optimise studies/bulker60k.toml` prints, but for the wall time and the report path.
#[test]
fn the_quoted_optimum_is_what_optimise_prints() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("readme-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("bulker60k");
    let text = airlube(&[
        "optimise",
        "studies/bulker60k.toml",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    let readme = readme();
    // The limit prices quoted in the prose: no transient limit gains anything (the tightest,
    // the blower's mode-V switch-off settling time, keeps an 18.7 % margin), the scavenge
    // deficit 2.4 t/yr and a 10 % larger injector area 1.1 t/yr.
    let prices = summary["limit_prices"].as_array().unwrap();
    let price = |limit: &str| {
        prices
            .iter()
            .find(|p| p["limit"] == limit)
            .unwrap_or_else(|| panic!("no price for {limit}"))
    };
    let gain = |limit: &str| price(limit)["fuel_gain_t_per_yr"].as_f64().unwrap();
    assert!(gain("settling_time").abs() < 1e-9);
    let settling = price("settling_time");
    assert!(
        settling["where"]
            .as_str()
            .unwrap()
            .contains("blower_onoff_v/switch-off: margin 18.7 %"),
        "{settling}"
    );
    assert!(!prices.iter().any(|p| p["limit"] == "scavenge_dip"));
    assert_eq!(format!("{:.1}", gain("scavenge_deficit")), "2.4");
    assert_eq!(
        format!("{:.1}", gain("valve_pressure_proxy_injector_area")),
        "1.1"
    );
    assert!(readme.contains("a 10 % larger injector area would\ngain 1.1 t/yr"));
    // A price is good to the capital tie-break's tolerance of the optimum's saving.
    let tie = airlube::optimise::TIE_TOLERANCE * summary["fuel_saved_t_per_yr"].as_f64().unwrap();
    assert_eq!(format!("{tie:.2}"), "0.08");
    assert!(readme.contains("the capital tie-break's 0.05 % of the saving, 0.08 t/yr here"));
    assert_eq!(airlube::optimise::TIE_TOLERANCE, 5e-4);
    assert!(readme.contains("laden 14 kn would give 2.4 t/yr"));
    assert!(readme.contains("mode-V switch-off settling time, keeps an 18.7 % margin"));
    regulatory_prose_is_the_summary(&readme, &summary["regulatory_credit"]);
    // The prose's blower flow of the hybrid is the printed optimum's.
    assert!(text.contains("blower flow 0.1622, blower rating 175.0 kW"));
    assert!(readme.contains("(the hybrid's 0.1622)"));
    let quoted = block(&readme, "optimum (");
    let printed: Vec<&str> = text.lines().collect();
    assert_eq!(quoted.len(), printed.len(), "{printed:#?}");
    let n = quoted.len();
    for (q, p) in quoted[..n - 1].iter().zip(&printed[..n - 1]) {
        assert_eq!(q, p);
    }
    // "N designs evaluated in T s; report in DIR": N is compared, T and DIR are not.
    let head = |l: &str| l.split(" evaluated in ").next().unwrap().to_string();
    assert_eq!(head(quoted[n - 1]), head(printed[n - 1]));
    assert!(quoted[n - 1].ends_with("report in reports/bulker60k"));
    // The Benchmarks section's prose quotes the same count, with a thousands separator.
    let count: usize = head(printed[n - 1])
        .trim()
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    let prose = format!(
        "evaluates {},{:03}\ndesigns over the profile",
        count / 1000,
        count % 1000
    );
    assert!(readme.contains(&prose), "README lacks {prose:?}");
}

/// The figures of the README's "The regulatory credit" are those of the optimum's
/// summary.json `regulatory_credit`.
fn regulatory_prose_is_the_summary(readme: &str, c: &serde_json::Value) {
    let f = |v: &serde_json::Value| v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"));
    let e = &c["eexi"];
    let s = &c["eexi_sea_trial"];
    let cii = c["cii_path"].as_array().unwrap();
    let last = cii.last().unwrap();
    let fe = c["fueleu"].as_array().unwrap();
    let thousands = |x: f64| {
        let t = format!("{x:.0}");
        if t.len() > 3 {
            format!("{},{}", &t[..t.len() - 3], &t[t.len() - 3..])
        } else {
            t
        }
    };
    let fragments = [
        format!("V_ref {:.3} kn laden", f(&e["v_ref_kn"])),
        format!(
            "P_PeffAL {:.1} kW, P_bleed {:.1} kW",
            f(&e["propulsion_reduction_kw"]),
            f(&e["bleed_equivalent_kw"])
        ),
        format!(
            "P_AEeffAL {:.1} kW, P_eff {:.1} kW",
            f(&e["auxiliary_kw"]),
            f(&e["p_eff_kw"])
        ),
        format!(
            "from {:.4} to {:.4} g CO₂/(t·nm) (−{:.2} %) against a required {:.4}",
            f(&e["attained_without_g_per_t_nm"]),
            f(&e["attained_with_g_per_t_nm"]),
            f(&e["reduction_percent"]),
            f(&e["required_g_per_t_nm"])
        ),
        format!(
            "961.79 · DWT^−0.477 = {:.4}",
            f(&e["reference_line_g_per_t_nm"])
        ),
        format!(
            "(sea trial, {:.3} kn) P_eff is {:.1} kW",
            f(&s["v_ref_kn"]),
            f(&s["p_eff_kw"])
        ),
        format!(
            "({:.3} and {:.3} g CO₂/(t·nm) against an A|B",
            f(&last["attained_without_g_per_t_nm"]),
            f(&last["attained_with_g_per_t_nm"])
        ),
        format!(
            "boundary of {:.3} in 2030",
            f(&last["boundary_ab_g_per_t_nm"])
        ),
        format!(
            "MDO/MGO is {:.3} g CO₂e/MJ",
            f(&fe[0]["intensity_g_per_mj"])
        ),
        format!(
            "avoids {} EUR/yr of penalty in 2025–2029,",
            thousands(f(&fe[0]["penalty_avoided_eur_per_yr"]))
        ),
        format!(
            "{} from 2030 and {} from 2035",
            thousands(f(&fe[1]["penalty_avoided_eur_per_yr"])),
            thousands(f(&fe[2]["penalty_avoided_eur_per_yr"]))
        ),
    ];
    for fragment in &fragments {
        assert!(
            readme.contains(fragment.as_str()),
            "README lacks {fragment:?}"
        );
    }
    for y in cii {
        assert_eq!(
            (y["rating_without"].as_str(), y["rating_with"].as_str()),
            (Some("A"), Some("A"))
        );
    }
}

/// The steady example's lines appear verbatim in `airlube steady`'s table.
#[test]
fn the_quoted_steady_point_is_what_steady_prints() {
    let readme = readme();
    let quoted = block(&readme, "$ airlube steady");
    let command: Vec<&str> = quoted[0]
        .trim_start_matches("$ airlube ")
        .split_whitespace()
        .collect();
    let text = airlube(&command);
    let printed: Vec<&str> = text.lines().collect();
    for line in &quoted[1..] {
        if *line == "..." {
            continue;
        }
        assert!(printed.contains(line), "README line not printed: {line:?}");
    }
}

/// "With 20 % bleed and the droop-controlled assist the same speed needs 4557.8 kW, the assist
/// draws 308.8 kW …, P_s falls to 2.567 bar and the net fuel saving … is 3.25 %."
#[test]
fn the_quoted_als_point_is_what_steady_computes() {
    let json = airlube(&[
        "steady",
        "studies/bulker60k.toml",
        "--condition",
        "laden",
        "--speed-kn",
        "13",
        "--bleed-fraction",
        "0.2",
        "--assist",
        "droop",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let f = |k: &str| v[k].as_f64().unwrap();
    let sentence = format!(
        "With 20 % bleed and the droop-controlled assist the same speed needs {:.1} kW, the assist draws\n{:.1} kW from the turbocharger's electric motor, P_s falls to {:.3} bar and the net fuel saving\n(main engine + gensets against the baseline) is {:.2} %.",
        f("P_B") / 1e3,
        f("W_as") / 1e3,
        f("P_s") / 1e5,
        100.0 * f("net_saving")
    );
    assert!(readme().contains(&sentence), "README lacks:\n{sentence}");
}
