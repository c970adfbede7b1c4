//! The written study of `airlube new`: every key of MODEL.md §3 with a comment saying where its
//! value comes from. Source letters as in the reference study: P = the particulars file,
//! D = derived by the stated relation, R = the reference study's value (`R ×k`: scaled by the
//! stated law), C = a choice. Tables the new ship shares with the reference study
//! (environment, limits, fuel, economics, optimiser) are copied from it line by line.
//!
//! The text is written here line by line rather than built as a `toml_edit` document: what it
//! adds to the values is the layout of the reference study (each key's source comment at
//! column 48, section comments, blank lines), which `toml_edit` would need set key by key as
//! decor strings — the same lines, written less directly. Values go through the TOML crate's own
//! formatting where it matters (strings by [`toml::Value`], floats always with a point), and
//! the tests read every written study back with the study loader.

use std::fmt::Write as _;

use super::derive::{
    depth_per_draft, rudder_area, transverse_area, Derived, APPENDAGE_FORM_FACTOR, BULB_AREA_RATIO,
    BULB_HEIGHT_PER_TF, EXPANDED_AREA_RATIO, LWL_PER_LPP_BALLAST, LWL_PER_LPP_LADEN,
};
use super::{Draft, Particulars, REFERENCE_PATH, REFERENCE_STUDY};
use crate::model::resistance::holtrop_mennen::{self as hm, HmHull};
use crate::study::input::format_number;
use crate::study::Study;
use crate::units::mps_to_kn;

/// Column of the `#` comments (as in the reference study).
const COMMENT_COLUMN: usize = 48;

/// `x` to 6 significant digits, printed shortest, as a TOML float (`225.0`, not `225`).
fn num(x: f64) -> String {
    float(super::derive::round_sig(x, 6))
}

/// `x` printed shortest as a TOML float.
fn float(x: f64) -> String {
    let s = format_number(x);
    if s.contains(['.', 'e', 'n', 'i']) {
        s
    } else {
        s + ".0"
    }
}

/// A TOML basic string.
fn quoted(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

/// The study text being built.
struct Out(String);

impl Out {
    /// `line` padded to the comment column, then `# comment`.
    fn with_comment(&mut self, line: &str, comment: &str) {
        if comment.is_empty() {
            let _ = writeln!(self.0, "{line}");
        } else if line.chars().count() >= COMMENT_COLUMN {
            let _ = writeln!(self.0, "{line}  # {comment}");
        } else {
            let _ = writeln!(self.0, "{line:<COMMENT_COLUMN$}# {comment}");
        }
    }

    /// `key = value  # comment`.
    fn key(&mut self, key: &str, value: &str, comment: &str) {
        self.with_comment(&format!("{key} = {value}"), comment);
    }

    /// A table header with its comment, after a blank line.
    fn table(&mut self, name: &str, comment: &str) {
        self.0.push('\n');
        self.with_comment(&format!("[{name}]"), comment);
    }

    /// The whole table `name` of the reference study, as written there.
    fn copy_table(&mut self, name: &str) {
        self.0.push('\n');
        self.0.push_str(&reference_table(name));
    }

    /// `key` of table `table` with the reference study's value, marked R with the reference's
    /// comment (less its derived parts in parentheses, which hold for the reference only).
    fn copy_key(&mut self, table: &str, key: &str) {
        if let Some((value, comment)) = reference_value(table, key) {
            let comment = match comment.split_once(" (D ") {
                Some((head, _)) => head.to_string(),
                None => comment,
            };
            let comment = comment.trim_start_matches("TU ").trim_start_matches("T ");
            let comment = comment.trim_start_matches("C ");
            self.key(key, &value, format!("R {comment}").trim_end());
        }
    }

    /// `key` of table `table` with the reference study's value and the comment `comment`.
    fn copy_value(&mut self, table: &str, key: &str, comment: &str) {
        if let Some((value, _)) = reference_value(table, key) {
            self.key(key, &value, comment);
        }
    }
}

/// The value text and comment of `key` in table `[table]` of [`REFERENCE_STUDY`].
fn reference_value(table: &str, key: &str) -> Option<(String, String)> {
    let block = reference_table(table);
    let prefix = format!("{key} = ");
    let line = block.lines().find(|l| l.starts_with(&prefix))?;
    let rest = &line[prefix.len()..];
    // Values of the copied keys hold no '#' (numbers, booleans, inline tables of numbers and
    // plain names).
    let (value, comment) = rest.split_once('#').unwrap_or((rest, ""));
    Some((value.trim().to_string(), comment.trim().to_string()))
}

/// The table `[name]` of [`REFERENCE_STUDY`], from its header up to the next table header, with
/// a note on the header line that it is the reference study's.
fn reference_table(name: &str) -> String {
    let header = format!("[{name}]");
    let mut out = String::new();
    let mut inside = false;
    for line in REFERENCE_STUDY.lines() {
        if line.starts_with('[') {
            if inside {
                break;
            }
            inside = line.starts_with(&header);
            if inside {
                let _ = writeln!(out, "{:<COMMENT_COLUMN$}# R as {REFERENCE_PATH}", header);
                continue;
            }
        }
        if inside && !line.trim().is_empty() {
            let _ = writeln!(out, "{line}");
        }
    }
    out
}

/// The complete study text of particulars `p` with the derived values `d`; `r` is the reference
/// study (loaded).
pub fn study_text(p: &Particulars, r: &Study, d: &Derived) -> String {
    let mut o = Out(String::new());
    header(&mut o, p);
    o.copy_table("environment");
    hull(&mut o, p);
    for (name, draft, h, lwl) in [
        ("laden", &p.laden, &d.laden, LWL_PER_LPP_LADEN),
        ("ballast", &p.ballast, &d.ballast, LWL_PER_LPP_BALLAST),
    ] {
        condition(&mut o, p, d, name, draft, h, lwl);
    }
    als(&mut o, d);
    propeller(&mut o, p, r, d);
    engine(&mut o, p, r, d);
    air_and_assist(&mut o, r, d);
    controllers(&mut o, p, r);
    limits(&mut o, d);
    o.copy_table("fuel");
    design(&mut o, r, d);
    economics(&mut o, d);
    o.copy_table("optimiser");
    regulation(&mut o, p);
    scenarios(&mut o, p);
    o.0
}

/// The opening comment and `[study]`.
fn header(o: &mut Out, p: &Particulars) {
    let _ = writeln!(
        o.0,
        "# Study written by `airlube new` from a particulars file (the ship type, main dimensions,\n\
         # drafts, block coefficients, design speed, main engine and propeller: source letter P).\n\
         # Every other value is derived (D, with the relation named), the reference study\n\
         # {REFERENCE_PATH}'s (R; `R x k` scaled by the stated law k new/reference), or a\n\
         # choice (C). Resistance: Holtrop & Mennen (1982), MODEL.md §1.4.4, with the particulars\n\
         # it needs from early-design relations (Schneekluth & Bertram 1998; Kerlen 1970; Kracht\n\
         # 1978; DNV minimum rudder area) and its own wake, thrust deduction and eta_R estimates."
    );
    o.table("study", "");
    o.key("name", &quoted(&p.name), "P");
    let description = if p.description.is_empty() {
        format!("{} written by airlube new", p.ship_type.name())
    } else {
        p.description.clone()
    };
    o.key("description", &quoted(&description), "P");
    if let Some(profile) = &p.profile {
        o.key(
            "profile",
            &quoted(profile),
            "P operating profile, relative to this file",
        );
    }
}

/// `[hull]`.
fn hull(o: &mut Out, p: &Particulars) {
    o.table("hull", "MODEL.md §1.4");
    o.key("length_pp_m", &num(p.l_pp), "P");
    o.key("beam_m", &num(p.beam), "P");
    o.copy_value(
        "hull",
        "correlation_allowance",
        "R regression method only (Holtrop-Mennen has its own C_A)",
    );
    o.copy_value(
        "hull",
        "froude_ref",
        "R regression method only (not used here)",
    );
    o.copy_key("hull", "wind_drag_coefficient");
    o.copy_key("hull", "added_mass_fraction");
}

/// `[condition.<name>]` and its `holtrop_mennen` table.
fn condition(
    o: &mut Out,
    p: &Particulars,
    d: &Derived,
    name: &str,
    draft: &Draft,
    h: &HmHull,
    lwl: f64,
) {
    o.table(&format!("condition.{name}"), "MODEL.md §1.4.4");
    o.key("method", &quoted("holtrop_mennen"), "C");
    let depth = p.laden.mean() * depth_per_draft(p.ship_type);
    o.key(
        "transverse_area_m2",
        &num(transverse_area(p, draft)),
        &format!(
            "D B (D - T + {} m superstructure), depth D = {} m = T_laden/{} (typical T/D)",
            format_number(super::derive::SUPERSTRUCTURE_HEIGHT_M),
            num(depth),
            format_number((1.0 / depth_per_draft(p.ship_type) * 100.0).round() / 100.0)
        ),
    );
    let _ = writeln!(
        o.0,
        "# D: wake fraction, thrust deduction and eta_R by HM82 (23)-(25) at the design speed (no keys)"
    );
    o.table(
        &format!("condition.{name}.holtrop_mennen"),
        "HM82 input data",
    );
    o.key("variant", &quoted("1982"), "C Holtrop & Mennen (1982)");
    o.key(
        "length_wl_m",
        &num(h.l_wl),
        &format!("D L_WL = {} L_pp", format_number(lwl)),
    );
    o.key("draft_fore_m", &num(draft.t_f), "P");
    o.key("draft_aft_m", &num(draft.t_a), "P");
    o.key(
        "displacement_m3",
        &num(h.volume),
        &format!(
            "D C_B L_pp B T = {} x {} x {} x {}",
            num(draft.c_b),
            num(p.l_pp),
            num(p.beam),
            num(draft.mean())
        ),
    );
    let c_b = hm::block_coefficient(h);
    let froude = p.design_speed / (super::input::GRAVITY * h.l_wl).sqrt();
    o.key(
        "lcb_percent_lwl",
        &num(h.lcb_pct),
        &format!(
            "D 8.80 - 38.9 Fn (Schneekluth & Bertram), Fn {:.4} on L_WL at the design speed",
            froude
        ),
    );
    o.key(
        "midship_coefficient",
        &num(h.c_m),
        &format!(
            "D 1.006 - 0.0056 C_B^-3.56 (Kerlen 1970), C_B {:.4} on L_WL",
            c_b
        ),
    );
    o.key(
        "waterplane_coefficient",
        &num(h.c_wp),
        "D (1 + 2 C_B)/3 (Schneekluth & Bertram, average sections)",
    );
    hm_ends(o, p, d, draft, h);
}

/// The bulb, transom, appendage, stern and speed keys of a `holtrop_mennen` table, and the
/// estimated wetted surface and entrance angle.
fn hm_ends(o: &mut Out, p: &Particulars, d: &Derived, draft: &Draft, h: &HmHull) {
    o.key(
        "bulb_area_m2",
        &num(h.a_bt),
        &format!(
            "D {} C_M B T_F (Kracht 1978 area ratio A_BT/A_M)",
            format_number(BULB_AREA_RATIO)
        ),
    );
    o.key(
        "bulb_centre_height_m",
        &num(h.h_b),
        &format!(
            "D {} T_F, as the HM82 example",
            format_number(BULB_HEIGHT_PER_TF)
        ),
    );
    o.key("transom_area_m2", "0.0", "C no immersed transom at rest");
    let a_r = rudder_area(p.laden.mean(), p.l_pp, p.beam);
    o.key(
        "appendage_area_m2",
        &num(h.s_app),
        &format!(
            "D rudder, both sides: 2 A_R x immersed share {:.3}; A_R = T L (1 + 25 (B/L)^2)/100 = {} m2 (DNV, laden T)",
            (draft.t_a / p.laden.t_a).min(1.0),
            num(a_r)
        ),
    );
    o.key(
        "appendage_form_factor",
        &num(APPENDAGE_FORM_FACTOR),
        "C HM82: rudder behind the stern 1.3-1.5",
    );
    o.key(
        "stern_coefficient",
        &num(h.c_stern),
        "C HM82: 10 U sections with Hogner stern (full forms), 0 normal sections",
    );
    let v_kn = mps_to_kn(p.design_speed);
    o.key(
        "service_speed_kn",
        &num(v_kn),
        "P design speed (wake estimate)",
    );
    o.key(
        "min_speed_kn",
        &num(d.fit_kn.0),
        "D 0.5 design speed: the speeds the study covers, every profile bin",
    );
    o.key("max_speed_kn", &num(d.fit_kn.1), "D 1.15 design speed");
    let _ = writeln!(
        o.0,
        "# D: S {} m2 by HM82 (11), half entrance angle {} deg by HM82 (12), C_P {:.4}, 1 + k1 {:.4}",
        num(h.wetted),
        num(h.i_e_deg),
        hm::prismatic_coefficient(h),
        hm::form_factor(h)
    );
}

/// `[als_drag]`: the covered area, the laden flat bottom ([`super::derive::flat_bottom_area`]).
fn als(o: &mut Out, d: &Derived) {
    o.table("als_drag", "MODEL.md §1.4.3");
    o.key(
        "covered_area_m2",
        &num(d.covered_area),
        "D laden flat bottom (2 C_P - 1) L_pp x (B - 2 R_bilge), R_bilge from C_M (airlube new docs)",
    );
    o.copy_key("als_drag", "max_drag_reduction");
    o.copy_key("als_drag", "saturation_thickness_m");
}

/// `[limits]`: the reference's, with the advance-ratio limit of this propeller.
fn limits(o: &mut Out, d: &Derived) {
    let table = reference_table("limits");
    o.0.push('\n');
    for line in table.lines() {
        if line.starts_with("max_advance_ratio = ") {
            o.key(
                "max_advance_ratio",
                &num(d.j_max),
                "D the reference's 0.75 at the same fraction of this propeller's J(K_T = 0)",
            );
        } else {
            let _ = writeln!(o.0, "{line}");
        }
    }
}

/// `[economics]`: the reference's, with the fixed cost scaled to the covered area.
fn economics(o: &mut Out, d: &Derived) {
    let table = reference_table("economics");
    o.0.push('\n');
    for line in table.lines() {
        if line.starts_with("fixed_cost_usd = ") {
            o.key(
                "fixed_cost_usd",
                &num(d.fixed_cost),
                "D reference 600000 x (A_cov/3700 m2)^0.6 (six-tenths rule, Williams 1947)",
            );
        } else {
            let _ = writeln!(o.0, "{line}");
        }
    }
}

/// `[propeller]`: diameter and blades given, pitch ratio solved.
fn propeller(o: &mut Out, p: &Particulars, r: &Study, d: &Derived) {
    o.table(
        "propeller",
        &format!(
            "MODEL.md §1.2, §1.5: Wageningen B{}-{}",
            p.propeller.blades,
            (EXPANDED_AREA_RATIO * 100.0).round()
        ),
    );
    o.key("diameter_m", &num(p.propeller.diameter), "P");
    o.key("blades", &format_number(p.propeller.blades), "P");
    o.key(
        "expanded_area_ratio",
        &num(EXPANDED_AREA_RATIO),
        "R (no cavitation check: early-design choice)",
    );
    o.key(
        "pitch_ratio",
        &format!("{:.4}", d.pitch_ratio),
        &format!(
            "D laden calm-water propeller curve absorbs P_MCR at n_MCR (MODEL.md §4.6); on it the \
             design speed {} kn laden needs {:.1} % MCR",
            format_number(mps_to_kn(p.design_speed)),
            100.0 * d.design_mcr_fraction
        ),
    );
    o.key(
        "relative_rotative_efficiency",
        "1.0",
        "C (each condition: the HM82 (25) estimate)",
    );
    o.copy_key("propeller", "shaft_efficiency");
    o.key(
        "rotating_inertia_kg_m2",
        &num(r.plant.propeller.inertia * d.scale.inertia),
        &format!(
            "R x {:.4}: propeller + entrained water ∝ rho D^5",
            d.scale.inertia
        ),
    );
}

/// `[engine]`: particulars, IMEP and the scaled reference engine.
fn engine(o: &mut Out, p: &Particulars, r: &Study, d: &Derived) {
    let e = &d.engine;
    let re = &r.plant.engine;
    let pe = &p.engine;
    o.table(
        "engine",
        "MODEL.md §1.7: scaled from the reference 6S50ME-C class",
    );
    o.key("cylinders", &format_number(pe.cylinders), "P");
    o.key("bore_m", &num(pe.bore), "P");
    o.key(
        "stroke_m",
        &num(pe.stroke),
        &format!(
            "P (D swept volume {} m3 per cylinder)",
            num(pe.swept_volume())
        ),
    );
    o.key("mcr_speed_rpm", &num(pe.n_mcr * 60.0), "P");
    o.key(
        "mcr_power_kw",
        &num(pe.p_mcr / 1e3),
        &format!(
            "P (D BMEP_MCR = P/(V_c z n) = {} bar)",
            num(pe.bmep() / 1e5)
        ),
    );
    o.key(
        "imep_mcr_bar",
        &format_number((e.imep_mcr / 1e3).round() / 1e2),
        &format!(
            "D BMEP_MCR + FMEP(MCR) {} bar, up to 0.1 bar (as R)",
            num(d.fmep_mcr / 1e5)
        ),
    );
    for key in [
        "fuel_lhv_mj_per_kg",
        "indicated_efficiency",
        "fmep_constant_bar",
        "fmep_speed_bar",
        "fmep_rack_bar",
        "afr_zero",
        "afr_scale",
        "min_relative_efficiency",
        "heat_loss_fraction",
        "reference_temperature_k",
        "scavenge_temperature_k",
    ] {
        o.copy_key("engine", key);
    }
    let s = &d.scale;
    o.key(
        "scavenge_receiver_volume_m3",
        &num(e.v_ar),
        &format!("R x {:.4}: ∝ total swept volume V_c z", s.swept),
    );
    o.key(
        "exhaust_receiver_volume_m3",
        &num(e.v_er),
        &format!("R x {:.4}: ∝ V_c z", s.swept),
    );
    o.key(
        "cylinder_flow_area_m2",
        &num(e.mu_a_e),
        &format!(
            "R x {:.4}: scavenge/exhaust port area ∝ bore^2 z",
            s.port_area
        ),
    );
    o.key(
        "turbine_flow_area_m2",
        &num(e.mu_a_t),
        &format!(
            "R x {:.4}: turbocharger matched to the MCR air flow ∝ P_MCR",
            s.power
        ),
    );
    for key in [
        "compressor_efficiency",
        "turbine_efficiency",
        "cooler_pressure_drop_mcr_pa",
        "turbocharger_time_constant_s",
        "max_fuel_rack",
    ] {
        o.copy_key("engine", key);
    }
    o.key(
        "nominal_air_flow_kg_per_s",
        &num(e.g_nom),
        &format!(
            "R x {:.4}: G_nom ∝ P_MCR (same {} kg/kWh)",
            s.power,
            num(re.g_nom * 3.6e6 / re.p_mcr)
        ),
    );
}

/// `[air_distribution]` (pipe ∝ L_pp, injectors ∝ B) and `[assist]` (gains ∝ P_MCR).
fn air_and_assist(o: &mut Out, r: &Study, d: &Derived) {
    let s = &d.scale;
    o.table(
        "air_distribution",
        "MODEL.md §1.8 (pipe diameter: [design] d_pipe_m)",
    );
    o.key(
        "pipe_length_m",
        &num(r.plant.air.length * s.length),
        &format!("R x {:.4}: engine room to bow injectors ∝ L_pp", s.length),
    );
    for key in [
        "pipe_roughness_m",
        "pipe_nodes",
        "valve_discharge_coefficient",
        "valve_discharge_slope",
        "valve_time_constant_s",
    ] {
        o.copy_key("air_distribution", key);
    }
    o.key(
        "injector_effective_area_m2",
        &num(r.plant.air.cda_inj * s.beam),
        &format!("R x {:.4}: injector row across the bottom ∝ B", s.beam),
    );
    o.table(
        "assist",
        "MODEL.md §1.9.4, §1.10 (rating, droop gain: [design])",
    );
    o.copy_key("assist", "motor_efficiency");
    o.copy_key("assist", "genset_sfoc_g_per_kwh");
    o.key(
        "astatic_kp_w_per_pa",
        &num(r.plant.assist.k_pa * s.power),
        &format!(
            "R x {:.4}: assist power per pressure error ∝ P_MCR",
            s.power
        ),
    );
    o.key(
        "astatic_ki_w_per_pa_s",
        &num(r.plant.assist.k_ia * s.power),
        &format!("R x {:.4}", s.power),
    );
}

/// `[controllers]`: the reference's, with n_min, n_max at the reference's fractions of n_MCR.
fn controllers(o: &mut Out, p: &Particulars, r: &Study) {
    o.table("controllers", "MODEL.md §1.9: R, per-unit gains");
    for key in [
        "governor_kp",
        "governor_ki_per_s",
        "governor_kd_s",
        "derivative_filter_s",
        "anti_windup_s",
        "valve_kp",
        "valve_ki_per_s",
        "speed_kp",
        "speed_ki_per_s",
    ] {
        o.copy_key("controllers", key);
    }
    let c = &r.plant.controllers;
    let n_ref = r.plant.engine.n_mcr;
    for (key, n, what) in [
        ("min_speed_rpm", c.n_min, "n_min"),
        ("max_speed_rpm", c.n_max, "n_max"),
    ] {
        let f = n / n_ref;
        o.key(
            key,
            &num(f * p.engine.n_mcr * 60.0),
            &format!(
                "{what} = {} n_MCR (as R)",
                format_number((f * 1e4).round() / 1e4)
            ),
        );
    }
    o.copy_key("controllers", "scavenge_limiter");
}

/// `{ start = …, min = …, max = … }` of `v` scaled by `k`, rounded to `digits` significant digits.
fn scaled_var(v: &crate::study::DesignVar, k: f64, unit: f64, digits: i32) -> String {
    let r = |x: f64| float(super::derive::round_sig(x * k / unit, digits));
    format!(
        "{{ start = {}, min = {}, max = {} }}",
        r(v.start),
        r(v.min),
        r(v.max)
    )
}

/// `[design]`: pipe diameter ∝ √G_nom (same velocity at the same bleed fraction), assist rating
/// and droop gain ∝ P_MCR; bleed limit, law and gain bounds the reference's.
fn design(o: &mut Out, r: &Study, d: &Derived) {
    let s = &d.scale;
    let ds = &r.design;
    o.table("design", "optimiser variables (MODEL.md §3)");
    let _ = writeln!(
        o.0,
        "# start = value used for the plant; min/max = optimiser bounds; fixed = true pins a variable at its start."
    );
    let pipe = s.power.sqrt();
    o.with_comment(
        &format!("d_pipe_m = {}", scaled_var(&ds.d_pipe, pipe, 1.0, 2)),
        &format!("R x {pipe:.4}: same pipe velocity, d ∝ sqrt(G_nom)"),
    );
    o.copy_key("design", "bleed_limit");
    o.with_comment(
        &format!(
            "assist_rating_kw = {}",
            scaled_var(&ds.assist_rating, s.power, 1e3, 3)
        ),
        &format!("R x {:.4}: ∝ P_MCR", s.power),
    );
    o.with_comment(
        &format!(
            "droop_gain_w_per_pa = {}",
            scaled_var(&ds.droop_gain, s.power, 1.0, 3)
        ),
        &format!("R x {:.4}: ∝ P_MCR", s.power),
    );
    o.copy_key("design", "assist_law");
    o.copy_key("design", "speed_kp");
    o.copy_key("design", "speed_ki_per_s");
}

/// `[regulation]`: ship type and deadweight given, the rest the reference's.
fn regulation(o: &mut Out, p: &Particulars) {
    o.table("regulation", "IMO CII, EU ETS");
    o.key("ship_type", &quoted(p.ship_type.name()), "P");
    o.key("deadweight_t", &num(p.deadweight_t), "P");
    o.copy_key("regulation", "cii_year");
    o.copy_key("regulation", "carbon_price_usd_per_t_co2");
    o.copy_key("regulation", "ets_share");
}

/// The reference's six transient scenarios (MODEL.md §4.5), laden at the design speed.
fn scenarios(o: &mut Out, p: &Particulars) {
    let v = num((mps_to_kn(p.design_speed) * 10.0).round() / 10.0);
    let _ = writeln!(
        o.0,
        "\n# Transient scenarios (MODEL.md §4.5): the reference study's, laden at the design speed."
    );
    let runs = [
        ("on_n_droop", "switch-on", "n", "droop"),
        ("on_n_astatic", "switch-on", "n", "astatic"),
        ("on_v_droop", "switch-on", "v", "droop"),
        ("on_v_astatic", "switch-on", "v", "astatic"),
        ("onoff_n_droop", "switch-off", "n", "droop"),
        ("onoff_v_droop", "switch-off", "v", "droop"),
    ];
    for (name, kind, mode, assist) in runs {
        let _ = writeln!(
            o.0,
            "\n[[scenario]]\nname = {}\nkind = {}\nmode = {}\nassist = {}\ncondition = \"laden\"\n\
             speed_kn = {v}\nbleed_fraction = 0.2\nt_on_s = 20.0",
            quoted(name),
            quoted(kind),
            quoted(mode),
            quoted(assist)
        );
        if kind == "switch-off" {
            let _ = writeln!(o.0, "t_off_s = 320.0");
        }
        let _ = writeln!(o.0, "t_end_s = 600.0");
    }
}
