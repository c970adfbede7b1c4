//! Study-file input: the shipped reference study reproduces MODEL.md §3 in SI, and every class of
//! bad input is refused with a one-line message naming file, line, key, value and allowed range.

use std::path::{Path, PathBuf};

use airlube::model::assist::AssistLaw;
use airlube::study::Policy;
use airlube::study::{
    load, parse, ControlMode, Economics, InputError, Objective, OptimiserSettings, ScenarioKind,
    Study,
};

/// The shipped reference study.
fn shipped_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/bulker60k.toml")
}

fn shipped_text() -> String {
    std::fs::read_to_string(shipped_path()).expect("studies/bulker60k.toml is readable")
}

fn shipped() -> Study {
    load(&shipped_path()).unwrap_or_else(|e| panic!("shipped study refused: {e}"))
}

/// `expected` to relative tolerance `rel` (absolute for expected 0).
#[track_caller]
fn close(what: &str, actual: f64, expected: f64, rel: f64) {
    let scale = expected.abs().max(f64::MIN_POSITIVE);
    let err = if expected == 0.0 {
        actual.abs()
    } else {
        (actual - expected).abs() / scale
    };
    assert!(
        err <= rel,
        "{what}: {actual:e} != {expected:e} (relative error {err:e} > {rel:e})"
    );
}

/// Exact conversions: equal to MODEL.md §3 up to the rounding of one multiplication.
const EXACT: f64 = 1e-14;

#[test]
fn shipped_study_reproduces_model_md_section_3() {
    let s = shipped();
    assert_eq!(s.name, "bulker60k");
    assert!(!s.description.is_empty());
    assert_eq!(s.path, shipped_path());
    let p = &s.plant;

    let e = &p.env;
    close("P_a", e.p_a, 101325.0, EXACT);
    close("T_a", e.t_a, 298.15, EXACT);
    close("T_w", e.t_w, 288.15, EXACT);
    close("g", e.g, 9.80665, EXACT);
    close("rho_w", e.rho_w, 1025.0, EXACT);
    close("nu_w", e.nu_w, 1.1883e-6, EXACT);
    close("rho_air_amb", e.rho_air_amb, 1.225, EXACT);

    let h = &p.hull;
    close("L_pp", h.l_pp, 192.0, EXACT);
    close("B", h.beam, 32.26, EXACT);
    close("C_A", h.c_a, 2.0e-4, EXACT);
    close("Fn_ref", h.fn_ref, 0.154, EXACT);
    close("C_DA", h.c_da, 0.8, EXACT);
    close("m_add", h.m_add, 0.08, EXACT);

    assert_eq!(p.conditions.len(), 2);
    let laden = p.condition("laden").expect("laden condition");
    close("T_laden", laden.draft, 13.0, EXACT);
    close("Cb_laden", laden.c_b, 0.855, EXACT);
    close("form_k_laden", laden.form_k, 0.30, EXACT);
    close("C_W_ref_laden", laden.c_w_ref, 1.0e-4, EXACT);
    close("A_T_laden", laden.a_t, 450.0, EXACT);
    close("w_laden", laden.wake, 0.35, EXACT);
    close("t_laden", laden.thrust_deduction, 0.20, EXACT);
    let ballast = p.condition("ballast").expect("ballast condition");
    close("T_ballast", ballast.draft, 7.0, EXACT);
    close("Cb_ballast", ballast.c_b, 0.820, EXACT);
    close("form_k_ballast", ballast.form_k, 0.25, EXACT);
    close("C_W_ref_ballast", ballast.c_w_ref, 0.6e-4, EXACT);
    close("A_T_ballast", ballast.a_t, 650.0, EXACT);
    close("w_ballast", ballast.wake, 0.38, EXACT);
    close("t_ballast", ballast.thrust_deduction, 0.22, EXACT);

    // MODEL.md §1.4.2: the regression fitted by hull::fit_condition.
    for (i, k) in [11993.4103, 6816.58810, 411.657541].into_iter().enumerate() {
        close(&format!("laden k{}", i + 1), laden.k[i], k, 1e-6);
    }
    for (i, k) in [6618.48696, 6378.32972, 164.976594].into_iter().enumerate() {
        close(&format!("ballast k{}", i + 1), ballast.k[i], k, 1e-6);
    }

    let a = &p.als_drag;
    close("A_cov", a.a_cov, 3700.0, EXACT);
    close("DR_max", a.dr_max, 0.60, EXACT);
    close("t_0", a.t_0, 0.005, EXACT);

    let pr = &p.propeller;
    close("D_p", pr.diameter, 6.30, EXACT);
    close("Z", pr.blades, 4.0, EXACT);
    close("EAR", pr.ear, 0.55, EXACT);
    close("PD", pr.pitch_ratio, 0.711, EXACT);
    close("eta_R", pr.eta_r, 1.0, EXACT);
    close("eta_s", pr.eta_s, 0.99, EXACT);
    close("I_e", pr.inertia, 1.2e5, EXACT);

    let en = &p.engine;
    close("z_c", en.cylinders, 6.0, EXACT);
    close("bore", en.bore, 0.50, EXACT);
    close("stroke", en.stroke, 2.00, EXACT);
    close("n_MCR", en.n_mcr, 1.75, EXACT);
    close("P_MCR", en.p_mcr, 6840.0e3, EXACT);
    close("IMEP_MCR", en.imep_mcr, 17.9e5, EXACT);
    close("LHV", en.lhv, 42.7e6, EXACT);
    close("eta_i0", en.eta_i0, 0.535, EXACT);
    close("FMEP_0", en.fmep_0, 0.50e5, EXACT);
    close("FMEP_n", en.fmep_n, 0.50e5, EXACT);
    close("FMEP_F", en.fmep_f, 0.30e5, EXACT);
    close("AFR_0", en.afr_0, 14.5, EXACT);
    close("AFR_s", en.afr_s, 6.0, EXACT);
    close("eta_c_min", en.eta_c_min, 0.05, EXACT);
    close("xi_w", en.xi_w, 0.08, EXACT);
    close("T_ref", en.t_ref, 298.15, EXACT);
    close("T_s", en.t_s, 318.15, EXACT);
    close("V_ar", en.v_ar, 9.0, EXACT);
    close("V_er", en.v_er, 6.0, EXACT);
    close("muA_e", en.mu_a_e, 0.03111, EXACT);
    close("muA_T", en.mu_a_t, 0.02840, EXACT);
    close("eta_ic", en.eta_ic, 0.82, EXACT);
    close("eta_iT", en.eta_it, 0.840, EXACT);
    close("dP_cool_MCR", en.dp_cool_mcr, 3000.0, EXACT);
    close("tau_tc", en.tau_tc, 3.0, EXACT);
    close("F_max", en.f_max, 1.10, EXACT);
    close("G_nom", en.g_nom, 14.44, EXACT);

    let air = &p.air;
    close("L_pipe", air.length, 160.0, EXACT);
    close("d_pipe", air.diameter, 0.30, EXACT);
    close("eps_pipe", air.roughness, 5.0e-5, EXACT);
    assert_eq!(air.nodes, 20);
    close("mu_v0", air.mu_v0, 0.65, EXACT);
    close("mu_v1", air.mu_v1, 0.20, EXACT);
    close("tau_v", air.tau_v, 1.0, EXACT);
    close("CdA_inj", air.cda_inj, 0.015, EXACT);

    let asst = &p.assist;
    close("W_as_max", asst.w_as_max, 800.0e3, EXACT);
    close("eta_el", asst.eta_el, 0.92, EXACT);
    close("SFOC_gen", asst.sfoc_gen, 5.5555556e-8, 1e-7);
    close("K_d", asst.k_d, 10.0, EXACT);
    close("K_pa", asst.k_pa, 20.0, EXACT);
    close("K_ia", asst.k_ia, 10.0, EXACT);

    let c = &p.controllers;
    close("K_pn", c.k_pn, 3.0, EXACT);
    close("K_in", c.k_in, 1.5, EXACT);
    close("K_dn", c.k_dn, 0.0, EXACT);
    close("tau_d", c.tau_d, 0.5, EXACT);
    close("T_aw", c.t_aw, 1.0, EXACT);
    close("K_pv", c.k_pv, 1.0, EXACT);
    close("K_iv", c.k_iv, 1.0, EXACT);
    close("K_pV", c.k_pvs, 1.0, EXACT);
    close("K_iV", c.k_ivs, 0.02, EXACT);
    close("n_min", c.n_min, 0.4375, EXACT);
    close("n_max", c.n_max, 1.8375, EXACT);
    assert!(!c.scavenge_limiter);

    let l = &p.limits;
    close("AFR_min", l.afr_min, 26.0, EXACT);
    close("T_exh_max", l.t_exh_max, 723.15, EXACT);
    close("dPs_max", l.dps_max, 0.40e5, EXACT);
    close("u_pipe_max", l.u_pipe_max, 35.0, EXACT);
    close("beta_lim", l.beta_lim, 0.20, EXACT);
    close("AFR_min_tr", l.afr_min_tr, 22.0, EXACT);
    close("dPs_max_tr", l.dps_max_tr, 0.50e5, EXACT);
    close("dn_max_tr", l.dn_max_tr, 0.03, EXACT);
    close("t_settle_max", l.t_settle_max, 180.0, EXACT);
    close("J_max", s.plant.limits.j_max, 0.75, EXACT);

    assert_eq!(s.fuel.name, "MDO");
    close("C_F", s.fuel.carbon_factor, 3.206, EXACT);
    assert_eq!(
        s.profile,
        Some(
            shipped_path()
                .parent()
                .expect("studies/")
                .join("../profiles/bulker60k_sample.toml")
        )
    );
}

#[test]
fn shipped_design_space_matches_model_md_bounds() {
    let d = shipped().design;
    let vars = [
        ("d_pipe", d.d_pipe, [0.30, 0.15, 0.50]),
        ("beta_lim", d.bleed_limit, [0.20, 0.0, 0.30]),
        ("W_as_max", d.assist_rating, [800.0e3, 0.0, 1.5e6]),
        ("K_d", d.droop_gain, [10.0, 1.0, 100.0]),
    ];
    for (name, var, [start, min, max]) in vars {
        close(&format!("{name} start"), var.start, start, EXACT);
        close(&format!("{name} min"), var.min, min, EXACT);
        close(&format!("{name} max"), var.max, max, EXACT);
        assert!(!var.fixed, "{name} is free");
    }
    assert_eq!(d.assist_law.start, AssistLaw::Droop);
    assert_eq!(
        d.assist_law.choices,
        vec![AssistLaw::Droop, AssistLaw::Astatic]
    );
}

#[test]
fn shipped_scenarios_are_the_six_of_model_md_4_5() {
    let s = shipped();
    let names: Vec<&str> = s.scenarios.iter().map(|x| x.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "on_n_droop",
            "on_n_astatic",
            "on_v_droop",
            "on_v_astatic",
            "onoff_n_droop",
            "onoff_v_droop"
        ]
    );
    for sc in &s.scenarios {
        assert_eq!(sc.condition, "laden");
        close("speed", sc.speed, 13.0 * 1852.0 / 3600.0, EXACT);
        close("beta", sc.bleed_fraction, 0.2, EXACT);
        close("t_on", sc.t_on, 20.0, EXACT);
        close("t_end", sc.t_end, 600.0, EXACT);
        let off = sc.name.starts_with("onoff");
        assert_eq!(
            sc.kind,
            if off {
                ScenarioKind::SwitchOff
            } else {
                ScenarioKind::SwitchOn
            }
        );
        assert_eq!(sc.t_off, off.then_some(320.0));
        let mode = if sc.name.contains("_n_") {
            ControlMode::EngineSpeed
        } else {
            ControlMode::ShipSpeed
        };
        assert_eq!(sc.mode, mode);
        let law = if sc.name.ends_with("astatic") {
            AssistLaw::Astatic
        } else {
            AssistLaw::Droop
        };
        assert_eq!(sc.assist, law);
    }
}

#[test]
fn shipped_economics_and_optimiser_settings() {
    let s = shipped();
    let e = &s.economics;
    close("fuel price", e.fuel_price_per_t, 650.0, EXACT);
    close("fixed cost", e.fixed_cost, 600000.0, EXACT);
    for (i, c) in [300.0, 2000.0, 8000.0].into_iter().enumerate() {
        close(&format!("pipe cost c{i}"), e.pipe_cost_per_m[i], c, EXACT);
    }
    close("assist cost per W", e.assist_cost_per_w, 0.35, EXACT);
    close("discount rate", e.discount_rate, 0.08, EXACT);
    close("life", e.life_yr, 15.0, EXACT);
    assert_eq!(
        s.optimiser,
        OptimiserSettings {
            objective: Objective::FuelSaving,
            policy: Policy::Reference,
            seed: 42,
            particles: 12,
            iterations: 12,
            nelder_mead_iterations: 60,
            surrogate_iterations: 15,
            map_points: 7,
            gain_candidates: 16,
            quantity: Objective::FuelSaving,
            quantile: 0.1,
        }
    );
    assert_eq!(s.optimiser.objective.name(), "fuel");
    assert_eq!(Objective::NetPresentValue.name(), "npv");
}

#[test]
fn npv_and_payback_of_the_shipped_economics_by_hand() {
    let e = shipped().economics;
    // Σ_{y=1..15} 1.08^-y = (1 - 1.08^-15) / 0.08.
    close("annuity factor", e.annuity_factor(), 8.559478, 1e-7);
    close(
        "annuity factor, closed form",
        e.annuity_factor(),
        (1.0 - 1.08f64.powi(-15)) / 0.08,
        1e-13,
    );
    // 600000 + 160 (300 + 2000·0.3 + 8000·0.09) + 0.35·800e3 = 600000 + 160·1620 + 280000.
    let capital = e.capital_cost(160.0, 0.30, 800.0e3);
    close("capital", capital, 1_139_200.0, 1e-14);
    // 100 t/yr at 650 USD/t = 65000 USD/yr.
    let payback = e
        .payback_yr(capital, 100.0)
        .expect("a positive saving pays back");
    close("payback", payback, 1_139_200.0 / 65_000.0, 1e-14);
    close("payback, years", payback, 17.526154, 1e-7);
    close(
        "NPV",
        e.npv(capital, 100.0),
        -1_139_200.0 + 65_000.0 * 8.559478687926,
        1e-12,
    );
    close("NPV, USD", e.npv(capital, 100.0), -582_833.885, 1e-9);
    assert_eq!(e.payback_yr(capital, 0.0), None);
    assert_eq!(e.payback_yr(capital, -5.0), None);
}

#[test]
fn undiscounted_annuity_factor_is_the_life() {
    let e = Economics {
        discount_rate: 0.0,
        ..shipped().economics
    };
    assert_eq!(e.annuity_factor(), 15.0);
    close(
        "NPV at r = 0",
        e.npv(1.0e6, 100.0),
        -1.0e6 + 65_000.0 * 15.0,
        1e-14,
    );
    let small = Economics {
        discount_rate: 1e-12,
        ..e.clone()
    };
    close(
        "annuity factor at r -> 0",
        small.annuity_factor(),
        15.0,
        1e-9,
    );
}

#[test]
fn npv_objective_and_best_bleed_policy_are_read() {
    let text = edit(
        &shipped_text(),
        "objective = \"fuel\"",
        "objective = \"npv\"",
    );
    let text = edit(&text, "policy = \"reference\"", "policy = \"best-bleed\"");
    let text = edit(&text, "seed = 42", "seed = 0");
    let o = parse(&text, Path::new("studies/npv.toml"))
        .expect("variant is valid")
        .optimiser;
    assert_eq!(o.objective, Objective::NetPresentValue);
    assert_eq!(o.policy, Policy::BestBleed);
    assert_eq!(o.seed, 0);
}

#[test]
fn design_start_values_feed_the_plant() {
    let text = edit(
        &shipped_text(),
        "d_pipe_m = { start = 0.30,",
        "d_pipe_m = { start = 0.40,",
    );
    let text = edit(
        &text,
        "assist_rating_kw = { start = 800.0,",
        "assist_rating_kw = { start = 1200.0,",
    );
    let text = edit(
        &text,
        "droop_gain_w_per_pa = { start = 10.0, min = 1.0, max = 100.0 }",
        "droop_gain_w_per_pa = { start = 25.0, min = 1.0, max = 100.0, fixed = true }",
    );
    let text = edit(
        &text,
        "bleed_limit = { start = 0.20,",
        "bleed_limit = { start = 0.25,",
    );
    let s = parse(&text, Path::new("studies/variant.toml")).expect("variant is valid");
    close("d_pipe", s.plant.air.diameter, 0.40, EXACT);
    close("W_as_max", s.plant.assist.w_as_max, 1.2e6, EXACT);
    close("K_d", s.plant.assist.k_d, 25.0, EXACT);
    assert!(s.design.droop_gain.fixed);
    close("beta_lim", s.plant.limits.beta_lim, 0.25, EXACT);
    assert_eq!(
        s.profile,
        Some(PathBuf::from("studies/../profiles/bulker60k_sample.toml"))
    );
}

#[test]
fn optional_keys_may_be_left_out() {
    let text = shipped_text();
    let text = drop_line(&text, "description = ");
    let text = drop_line(&text, "profile = ");
    let cut = text.find("# Transient scenarios").expect("scenario block");
    let s = parse(&text[..cut], Path::new("bare.toml")).expect("valid without optional keys");
    assert_eq!(s.description, "");
    assert_eq!(s.profile, None);
    assert!(s.scenarios.is_empty());
}

// ----- bad input ------------------------------------------------------------------------------

/// `text` with the single occurrence of `from` replaced by `to`.
#[track_caller]
fn edit(text: &str, from: &str, to: &str) -> String {
    assert_eq!(text.matches(from).count(), 1, "`{from}` must occur once");
    text.replacen(from, to, 1)
}

/// `text` without the single line that starts with `start`.
#[track_caller]
fn drop_line(text: &str, start: &str) -> String {
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines.iter().filter(|l| l.starts_with(start)).count(),
        1,
        "one line starts with `{start}`"
    );
    let kept: Vec<&str> = lines
        .into_iter()
        .filter(|l| !l.starts_with(start))
        .collect();
    kept.join("\n") + "\n"
}

/// 1-based line of the first line of `text` containing `needle`.
#[track_caller]
fn line_with(text: &str, needle: &str) -> usize {
    text.lines()
        .position(|l| l.contains(needle))
        .unwrap_or_else(|| panic!("`{needle}` not found"))
        + 1
}

/// The error of parsing `text` as `studies/bad.toml`.
#[track_caller]
fn refuse(text: &str) -> InputError {
    match parse(text, Path::new("studies/bad.toml")) {
        Ok(_) => panic!("bad input accepted"),
        Err(e) => e,
    }
}

/// Asserts the one-line message of `e` and its fields.
#[track_caller]
fn check(
    e: &InputError,
    line: Option<usize>,
    key: Option<&str>,
    value: Option<&str>,
    allowed: &str,
) {
    let msg = e.to_string();
    assert!(!msg.contains('\n'), "one line: {msg}");
    assert!(msg.contains("bad.toml"), "file in: {msg}");
    assert_eq!(e.line, line, "line of: {msg}");
    if let Some(line) = line {
        assert!(
            msg.contains(&format!("bad.toml:{line}: ")),
            "line in: {msg}"
        );
    }
    assert_eq!(e.key.as_deref(), key, "key of: {msg}");
    if let Some(key) = key {
        assert!(msg.contains(key), "key in: {msg}");
    }
    assert_eq!(e.value.as_deref(), value, "value of: {msg}");
    if let Some(value) = value {
        assert!(msg.contains(&format!(" = {value}: ")), "value in: {msg}");
    }
    assert!(msg.contains(allowed), "`{allowed}` in: {msg}");
}

/// Replaces `from` by `to` in the shipped study and checks the refusal at the line of `to`.
#[track_caller]
fn refuse_edit(from: &str, to: &str, key: &str, value: &str, allowed: &str) {
    let text = edit(&shipped_text(), from, to);
    let e = refuse(&text);
    check(
        &e,
        Some(line_with(&text, to)),
        Some(key),
        Some(value),
        allowed,
    );
}

#[test]
fn message_format_is_file_line_key_value_allowed() {
    let text = edit(&shipped_text(), "bore_m = 0.50", "bore_m = -0.5");
    let e = refuse(&text);
    let line = line_with(&text, "bore_m = -0.5");
    assert_eq!(
        e.to_string(),
        format!(
            "studies/bad.toml:{line}: engine.bore_m = -0.5: allowed: in [0.2, 1.1] m (cylinder bore)"
        )
    );
}

#[test]
fn unknown_key_is_named_with_the_keys_of_its_table() {
    let text = edit(
        &shipped_text(),
        "bore_m = 0.50",
        "bore_m = 0.50\nbore_mm = 500.0",
    );
    let e = refuse(&text);
    check(
        &e,
        Some(line_with(&text, "bore_mm")),
        Some("engine.bore_mm"),
        None,
        "a key of [engine]: cylinders, bore_m, stroke_m, mcr_speed_rpm",
    );
}

#[test]
fn unknown_table_is_named_with_the_top_level_tables() {
    let text = shipped_text() + "\n[ballast_water]\nvolume_m3 = 1.0\n";
    let e = refuse(&text);
    check(
        &e,
        Some(line_with(&text, "[ballast_water]")),
        Some("ballast_water"),
        None,
        "a key of the top level: study, environment, hull, condition",
    );
}

#[test]
fn unknown_key_in_a_design_variable_and_a_scenario() {
    let text = edit(
        &shipped_text(),
        "bleed_limit = { start = 0.20, min = 0.0, max = 0.30 }",
        "bleed_limit = { start = 0.20, min = 0.0, maximum = 0.30 }",
    );
    let e = refuse(&text);
    check(
        &e,
        Some(line_with(&text, "maximum")),
        Some("design.bleed_limit.maximum"),
        None,
        "a key of [design.bleed_limit]: start, min, max, fixed",
    );
    let text = edit(
        &shipped_text(),
        "name = \"on_v_droop\"",
        "name = \"on_v_droop\"\nspeed_m_per_s = 6.7",
    );
    let e = refuse(&text);
    check(
        &e,
        Some(line_with(&text, "speed_m_per_s")),
        Some("scenario[2].speed_m_per_s"),
        None,
        "a key of scenario[2]: name, kind, mode",
    );
}

#[test]
fn missing_key_is_reported_at_its_table() {
    let text = drop_line(&shipped_text(), "stroke_m = ");
    let e = refuse(&text);
    check(
        &e,
        Some(line_with(&text, "[engine]")),
        Some("engine.stroke_m"),
        None,
        "required key, missing from [engine]",
    );
}

#[test]
fn missing_table_is_reported_without_line() {
    let text = shipped_text();
    let start = text.find("\n[fuel]").expect("[fuel]");
    let end = text.find("\n[design]").expect("[design]");
    let text = format!("{}{}", &text[..start], &text[end..]);
    let e = refuse(&text);
    check(
        &e,
        None,
        Some("fuel"),
        None,
        "required key, missing from the top level",
    );
}

#[test]
fn missing_t_off_of_a_switch_off_scenario() {
    // Drops t_off_s of the first switch-off scenario, scenario[4].
    let text = shipped_text().replacen("t_off_s = 320.0\n", "", 1);
    let e = refuse(&text);
    check(
        &e,
        Some(line_with(&text, "kind = \"switch-off\"")),
        Some("scenario[4].t_off_s"),
        None,
        "required for kind = \"switch-off\": > t_on_s = 20 s",
    );
}

#[test]
fn wrong_type_names_the_expected_type() {
    refuse_edit(
        "bore_m = 0.50",
        "bore_m = \"half a metre\"",
        "engine.bore_m",
        "\"half a metre\"",
        "a number (found string",
    );
    refuse_edit(
        "scavenge_limiter = false",
        "scavenge_limiter = 0",
        "controllers.scavenge_limiter",
        "0",
        "true or false (found integer",
    );
    refuse_edit(
        "name = \"MDO\"",
        "name = 3",
        "fuel.name",
        "3",
        "a string (found integer",
    );
}

/// A number where a string belongs is echoed as the file wrote it, never in serde's full
/// rendering (1e-310 as 310 digits, found by the random-mutation run).
#[test]
fn wrong_type_number_is_not_expanded() {
    for value in ["1e-310", "-1e308", "5e-324"] {
        let text = edit(
            &shipped_text(),
            "name = \"MDO\"",
            &format!("name = {value}"),
        );
        let e = refuse(&text).to_string();
        assert!(
            e.ends_with(&format!(
                "fuel.name = {value}: allowed: a string (found floating point)"
            )),
            "{e}"
        );
    }
}

#[test]
fn negative_propeller_diameter() {
    refuse_edit(
        "diameter_m = 6.30",
        "diameter_m = -6.3",
        "propeller.diameter_m",
        "-6.3",
        "in [1, 12] m (propeller diameter)",
    );
}

#[test]
fn zero_bore() {
    refuse_edit(
        "bore_m = 0.50",
        "bore_m = 0.0",
        "engine.bore_m",
        "0.0",
        "in [0.2, 1.1] m (cylinder bore)",
    );
}

#[test]
fn efficiency_above_one() {
    refuse_edit(
        "compressor_efficiency = 0.82",
        "compressor_efficiency = 1.2",
        "engine.compressor_efficiency",
        "1.2",
        "in [0.3, 1] (compressor isentropic efficiency)",
    );
}

#[test]
fn pitch_ratio_outside_b_series() {
    refuse_edit(
        "pitch_ratio = 0.711",
        "pitch_ratio = 2.0",
        "propeller.pitch_ratio",
        "2.0",
        "in [0.5, 1.4] (pitch ratio P/D, Wageningen B-series range)",
    );
}

#[test]
fn area_ratio_outside_b_series() {
    refuse_edit(
        "expanded_area_ratio = 0.55",
        "expanded_area_ratio = 0.1",
        "propeller.expanded_area_ratio",
        "0.1",
        "in [0.3, 1.05]",
    );
}

#[test]
fn blade_number_must_be_a_whole_b_series_number() {
    refuse_edit(
        "blades = 4",
        "blades = 4.5",
        "propeller.blades",
        "4.5",
        "an integer in [2, 7]",
    );
}

#[test]
fn draft_deeper_than_a_tenth_of_the_length() {
    refuse_edit(
        "draft_m = 13.0",
        "draft_m = 25.0",
        "condition.laden.draft_m",
        "25.0",
        "in [1, 19.2] m (even-keel draft; at least 1 m and at most 0.1 length_pp_m",
    );
}

#[test]
fn too_few_pipe_nodes() {
    refuse_edit(
        "pipe_nodes = 20",
        "pipe_nodes = 2",
        "air_distribution.pipe_nodes",
        "2",
        "an integer in [3, 200]",
    );
}

#[test]
fn non_finite_numbers_are_refused() {
    refuse_edit(
        "beam_m = 32.26",
        "beam_m = nan",
        "hull.beam_m",
        "nan",
        "a finite number in [5, 80] m",
    );
    refuse_edit(
        "max_settling_time_s = 180.0",
        "max_settling_time_s = inf",
        "limits.max_settling_time_s",
        "inf",
        "a finite number in [1, 86400] s",
    );
}

#[test]
fn speed_references_must_bracket_mcr_speed() {
    refuse_edit(
        "min_speed_rpm = 26.25",
        "min_speed_rpm = 105.0",
        "controllers.min_speed_rpm",
        "105.0",
        "in [10.5, 105) rpm",
    );
    refuse_edit(
        "max_speed_rpm = 110.25",
        "max_speed_rpm = 100.0",
        "controllers.max_speed_rpm",
        "100.0",
        "in (105, 126] rpm",
    );
}

#[test]
fn design_start_outside_its_bounds() {
    refuse_edit(
        "d_pipe_m = { start = 0.30,",
        "d_pipe_m = { start = 0.60,",
        "design.d_pipe_m.start",
        "0.60",
        "in [0.15, 0.5] m (start value of the pipe diameter; between min and max)",
    );
}

#[test]
fn design_bounds_inside_the_physical_domain() {
    refuse_edit(
        "bleed_limit = { start = 0.20, min = 0.0, max = 0.30 }",
        "bleed_limit = { start = 0.20, min = 0.0, max = 1.0 }",
        "design.bleed_limit.max",
        "1.0",
        "in [0, 0.5]",
    );
    refuse_edit(
        "droop_gain_w_per_pa = { start = 10.0, min = 1.0,",
        "droop_gain_w_per_pa = { start = 10.0, min = 0.0,",
        "design.droop_gain_w_per_pa.min",
        "0.0",
        "in [0.01, 1000] W/Pa",
    );
    refuse_edit(
        "assist_rating_kw = { start = 800.0, min = 0.0, max = 1500.0 }",
        "assist_rating_kw = { start = 800.0, min = 900.0, max = 850.0 }",
        "design.assist_rating_kw.max",
        "850.0",
        "in [900, 20000] kW",
    );
}

#[test]
fn assist_law_start_must_be_a_choice() {
    refuse_edit(
        "assist_law = { start = \"droop\", choices = [\"droop\", \"astatic\"] }",
        "assist_law = { start = \"droop\", choices = [\"astatic\"] }",
        "design.assist_law.start",
        "\"droop\"",
        "one of \"astatic\"",
    );
    refuse_edit(
        "assist_law = { start = \"droop\", choices = [\"droop\", \"astatic\"] }",
        "assist_law = { start = \"droop\", choices = [] }",
        "design.assist_law.choices",
        "[]",
        "a non-empty array of assist laws",
    );
}

#[test]
fn scenario_with_unknown_condition() {
    let text = edit(
        &shipped_text(),
        "name = \"on_v_droop\"\nkind = \"switch-on\"\nmode = \"v\"\nassist = \"droop\"\ncondition = \"laden\"",
        "name = \"on_v_droop\"\nkind = \"switch-on\"\nmode = \"v\"\nassist = \"droop\"\ncondition = \"full\"",
    );
    let e = refuse(&text);
    check(
        &e,
        Some(line_with(&text, "condition = \"full\"")),
        Some("scenario[2].condition"),
        Some("\"full\""),
        "one of \"ballast\", \"laden\" (a loading condition of [condition])",
    );
}

#[test]
fn duplicate_scenario_name() {
    let text = edit(
        &shipped_text(),
        "name = \"on_n_astatic\"",
        "name = \"on_n_droop\"",
    );
    let second = text
        .lines()
        .enumerate()
        .filter(|(_, l)| *l == "name = \"on_n_droop\"")
        .nth(1)
        .map(|(i, _)| i + 1);
    let e = refuse(&text);
    check(
        &e,
        second,
        Some("scenario[1].name"),
        Some("\"on_n_droop\""),
        "a unique name (scenario[0] is also called \"on_n_droop\")",
    );
}

#[test]
fn scenario_times_must_be_ordered() {
    let text = shipped_text().replacen(
        "t_off_s = 320.0\nt_end_s = 600.0",
        "t_off_s = 320.0\nt_end_s = 300.0",
        1,
    );
    let e = refuse(&text);
    check(
        &e,
        Some(line_with(&text, "t_end_s = 300.0")),
        Some("scenario[4].t_end_s"),
        Some("300.0"),
        "in [321, 86400] s (end of the run; at least 1 s after t_off_s",
    );
    let text = edit(
        &shipped_text(),
        "name = \"on_n_droop\"\nkind = \"switch-on\"",
        "name = \"on_n_droop\"\nkind = \"switch-on\"\nt_off_s = 320.0",
    );
    let e = refuse(&text);
    check(
        &e,
        Some(line_with(&text, "t_off_s = 320.0")),
        Some("scenario[0].t_off_s"),
        Some("320.0"),
        "absent for kind = \"switch-on\"",
    );
}

#[test]
fn toml_syntax_error_has_the_line() {
    let text = edit(&shipped_text(), "bore_m = 0.50", "bore_m = 0.50 0.1");
    let e = refuse(&text);
    let msg = e.to_string();
    assert!(!msg.contains('\n'), "one line: {msg}");
    assert_eq!(e.line, Some(line_with(&text, "bore_m = 0.50 0.1")), "{msg}");
    assert!(
        msg.starts_with(&format!(
            "studies/bad.toml:{}: ",
            line_with(&text, "bore_m = 0.50 0.1")
        )),
        "{msg}"
    );
    assert!(msg.contains("allowed: TOML syntax ("), "{msg}");
}

#[test]
fn duplicate_key_is_a_syntax_error() {
    let text = edit(
        &shipped_text(),
        "bore_m = 0.50",
        "bore_m = 0.50\nbore_m = 0.60",
    );
    let e = refuse(&text);
    let msg = e.to_string();
    assert_eq!(e.line, Some(line_with(&text, "bore_m = 0.60")), "{msg}");
    assert!(
        msg.contains("allowed: TOML syntax (duplicate key)"),
        "{msg}"
    );
}

/// A fresh directory for the files of one test, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new(test: &str) -> Self {
        let dir =
            std::env::temp_dir().join(format!("airlube-study-input-{}-{test}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        Scratch(dir)
    }

    fn file(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        // Best effort: a left-over temp directory is harmless.
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

#[test]
fn modified_copy_on_disk_is_refused_by_load() {
    let dir = Scratch::new("on-disk");
    let path = dir.file("bad.toml");
    let text = edit(&shipped_text(), "pipe_nodes = 20", "pipe_nodes = 2");
    std::fs::write(&path, &text).expect("write");
    let e = load(&path).expect_err("refused");
    check(
        &e,
        Some(line_with(&text, "pipe_nodes = 2")),
        Some("air_distribution.pipe_nodes"),
        Some("2"),
        "an integer in [3, 200]",
    );
    assert_eq!(e.file, path);
}

#[test]
fn non_utf8_file() {
    let dir = Scratch::new("non-utf8");
    let path = dir.file("bad.toml");
    let text = shipped_text();
    let line = line_with(&text, "[engine]");
    let mut bytes = text.into_bytes();
    let at = String::from_utf8_lossy(&bytes)
        .find("[engine]")
        .expect("[engine]");
    bytes.splice(at..at, [b'#', 0xFF, b'\n']);
    std::fs::write(&path, &bytes).expect("write");
    let e = load(&path).expect_err("refused");
    check(&e, Some(line), None, None, "UTF-8 text (invalid byte 0xFF");
}

#[test]
fn empty_file() {
    let dir = Scratch::new("empty");
    let path = dir.file("bad.toml");
    std::fs::write(&path, "# nothing here\n\n").expect("write");
    let e = load(&path).expect_err("refused");
    check(
        &e,
        None,
        None,
        None,
        "a study file with the tables study, environment, hull",
    );
    assert!(e.to_string().contains("this file is empty"));
}

#[test]
fn missing_file() {
    let dir = Scratch::new("missing");
    let path = dir.file("bad.toml");
    let e = load(&path).expect_err("refused");
    check(
        &e,
        None,
        None,
        None,
        "a readable study file (cannot read it:",
    );
}

#[test]
fn at_least_one_loading_condition() {
    let text = shipped_text();
    let start = text.find("\n[condition.laden]").expect("[condition.laden]");
    let end = text.find("\n[als_drag]").expect("[als_drag]");
    let text = format!("{}\n[condition]\n{}", &text[..start], &text[end..]);
    let e = refuse(&text);
    check(
        &e,
        Some(line_with(&text, "[condition]")),
        Some("condition"),
        None,
        "at least one loading condition [condition.<name>]",
    );
}

#[test]
fn unknown_objective_lists_the_allowed_names() {
    refuse_edit(
        "objective = \"fuel\"",
        "objective = \"cost\"",
        "optimiser.objective",
        "\"cost\"",
        "one of \"fuel\", \"npv\", \"robust\" (fuel: annual net fuel saving, npv: net present value, robust: a quantile of either over the [uncertainty] samples)",
    );
    refuse_edit(
        "policy = \"reference\"",
        "policy = \"greedy\"",
        "optimiser.policy",
        "\"greedy\"",
        "one of \"reference\", \"best-bleed\" (operating policy of the profile evaluation)",
    );
}

#[test]
fn discount_rate_of_150_percent() {
    let text = edit(
        &shipped_text(),
        "discount_rate = 0.08",
        "discount_rate = 1.5",
    );
    let e = refuse(&text);
    let line = line_with(&text, "discount_rate = 1.5");
    assert_eq!(
        e.to_string(),
        format!(
            "studies/bad.toml:{line}: economics.discount_rate = 1.5: allowed: in [0, 0.3] \
             (discount rate per year)"
        )
    );
    check(
        &e,
        Some(line),
        Some("economics.discount_rate"),
        Some("1.5"),
        "in [0, 0.3] (discount rate per year)",
    );
}

#[test]
fn too_few_particles() {
    refuse_edit(
        "particles = 12",
        "particles = 2",
        "optimiser.particles",
        "2",
        "an integer in [4, 200] (particles of the particle swarm)",
    );
}

#[test]
fn optimiser_counts_must_be_whole_and_in_range() {
    refuse_edit(
        "iterations = 12",
        "iterations = 12.5",
        "optimiser.iterations",
        "12.5",
        "an integer in [1, 500] (particle-swarm generations)",
    );
    refuse_edit(
        "map_points = 7",
        "map_points = 41",
        "optimiser.map_points",
        "41",
        "an integer in [3, 40] (grid points per axis of the design maps)",
    );
    refuse_edit(
        "seed = 42",
        "seed = -1",
        "optimiser.seed",
        "-1",
        "an integer in [0, 1e15] (random seed of the search methods)",
    );
}

#[test]
fn zero_economic_life() {
    refuse_edit(
        "life_yr = 15.0",
        "life_yr = 0",
        "economics.life_yr",
        "0",
        "an integer in [1, 60] (economic life in whole years)",
    );
    refuse_edit(
        "life_yr = 15.0",
        "life_yr = 12.5",
        "economics.life_yr",
        "12.5",
        "an integer in [1, 60]",
    );
}

#[test]
fn negative_pipe_cost_coefficient() {
    refuse_edit(
        "per_m_diameter = 2000.0,",
        "per_m_diameter = -2000.0,",
        "economics.pipe_cost_usd_per_m.per_m_diameter",
        "-2000.0",
        "in [0, 1000000] USD/m2 (pipe cost per metre, term per m of diameter)",
    );
}

#[test]
fn unknown_key_in_the_optimiser_table() {
    let text = edit(
        &shipped_text(),
        "particles = 12",
        "particles = 12\nswarm_size = 24",
    );
    let e = refuse(&text);
    check(
        &e,
        Some(line_with(&text, "swarm_size")),
        Some("optimiser.swarm_size"),
        None,
        "a key of [optimiser]: objective, policy, seed, particles, iterations, \
         nelder_mead_iterations, surrogate_iterations, map_points",
    );
}

#[test]
fn missing_economics_key_and_table() {
    let text = drop_line(&shipped_text(), "fixed_cost_usd = ");
    let e = refuse(&text);
    check(
        &e,
        Some(line_with(&text, "[economics]")),
        Some("economics.fixed_cost_usd"),
        None,
        "required key, missing from [economics]",
    );
    let text = shipped_text();
    let start = text.find("\n[economics]").expect("[economics]");
    let end = text.find("\n[optimiser]").expect("[optimiser]");
    let text = format!("{}{}", &text[..start], &text[end..]);
    let e = refuse(&text);
    check(
        &e,
        None,
        Some("economics"),
        None,
        "required key, missing from the top level",
    );
}
