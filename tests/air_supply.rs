//! The air supplies compared in one optimisation (MODEL.md §7.2, §7.3): on the shipped study the
//! hybrid saves at least as much fuel as the better single source, the comparison names the best
//! supply and by how much it leads, and a study without `air_supply` is the bleed-only
//! optimisation it was before the blower existed (its optimum and search counts unchanged).

mod common;

use common::{sample_profile, shipped_study_with};

use airlube::evaluate::aggregate::totals;
use airlube::evaluate::evaluate;
use airlube::model::blower::AirSupply;
use airlube::optimise::{optimise, Outcome, SupplyBest};

fn supply(o: &Outcome, which: AirSupply) -> &SupplyBest {
    o.supplies
        .iter()
        .find(|s| s.supply == which)
        .unwrap_or_else(|| panic!("no best design of the {which}"))
}

/// The shipped study searches all three supplies. On the fuel objective the hybrid's best saves
/// at least the better single source's (it can run either source in every bin, and its search
/// starts from both sources' optima on one pipe); the optimum is the best supply's, and each
/// supply's best holds its own supply and passed its transient checks.
#[test]
fn hybrid_saves_at_least_the_better_single_source() {
    let s = shipped_study_with(&[]);
    assert_eq!(
        s.design.air_supply.choices,
        vec![AirSupply::Bleed, AirSupply::Blower, AirSupply::Hybrid]
    );
    let p = sample_profile(&s);
    let o = optimise(&s, &p, &|_| {}).unwrap();
    assert_eq!(o.supplies.len(), 3);
    let (bleed, blower, hybrid) = (
        supply(&o, AirSupply::Bleed),
        supply(&o, AirSupply::Blower),
        supply(&o, AirSupply::Hybrid),
    );
    for b in [bleed, blower, hybrid] {
        assert_eq!(b.best.design.air_supply, b.supply);
        assert!(
            b.best.transient.as_ref().is_none_or(|t| t.passed),
            "{} best failed its transient checks",
            b.supply
        );
    }
    let single = bleed.best.fuel_saved_t.max(blower.best.fuel_saved_t);
    assert!(
        hybrid.best.fuel_saved_t >= single,
        "hybrid {:.3} t/yr < better single source {single:.3} t/yr",
        hybrid.best.fuel_saved_t
    );
    let top = o
        .supplies
        .iter()
        .map(|b| b.best.fuel_saved_t)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(
        o.best.fuel_saved_t >= top * (1.0 - airlube::optimise::TIE_TOLERANCE),
        "optimum {:.3} t/yr below the best supply's {top:.3} t/yr",
        o.best.fuel_saved_t
    );
    // The blower's bins are the slow-steaming bins the bleed cannot serve: the blower runs the
    // ALS for more hours than the bleed.
    assert!(blower.best.als_on_hours > bleed.best.als_on_hours);
    // The hybrid's blower flow is the smallest set point of the tie-break's lattice (1/1024 of the
    // study's range) with its saving: above it the blower is saturated at its rating and saves
    // the same to the tie-break's 1e-12 relative (the blower's operating point at its rating is
    // solved from the set point, so its last bits may follow it); one lattice step below saves
    // less.
    let saved = |flow: f64| {
        let mut d = hybrid.best.design;
        d.blower_flow_frac = flow;
        let e = evaluate(&s.plant, &p, &d, s.optimiser.policy);
        totals(&e, s.fuel.carbon_factor).fuel_saved_t
    };
    let (flow, range) = (
        hybrid.best.design.blower_flow_frac,
        s.design.blower_flow.max - s.design.blower_flow.min,
    );
    assert_eq!(saved(flow), hybrid.best.fuel_saved_t);
    let above = saved(flow + 0.05 * range);
    assert!(
        (above - saved(flow)).abs() <= 1e-12 * above,
        "{above} vs {}",
        saved(flow)
    );
    assert!(saved(flow - range / 1024.0) < saved(flow));
}

/// Without `air_supply` in `[design]` the study searches the bleed only, as before the supplies
/// were compared (the requirement): the net saving 0.029670758732223246 (2.967 % =
/// 100.0 t/yr, the README's bleed-only figure) and 1178 + 790 designs evaluated by the droop and
/// astatic searches, as the bleed-only optimisation printed them before the comparison existed,
/// plus the one lattice point the capital tie-break now probes above the droop search's pipe
/// (1179).
/// The saving was equal bit for bit then; since the plant's scalar iterations stop at their
/// stated tolerances and Ψ and the turbine share one power (each point's figures move by about
/// 1e-12 relative, MODEL.md §5 asks 1e-6), it is compared to 1e-10 relative, the per-point
/// change summed over a profile with margin; the search's path, its evaluation counts, is
/// unchanged. Bit for bit it equals the study that names the bleed as its only supply.
#[test]
fn study_without_air_supply_is_bleed_only_as_before() {
    let line = "air_supply = { start = \"bleed\", choices = [\"bleed\", \"blower\", \"hybrid\"] }";
    let s = shipped_study_with(&[(line, "")]);
    assert_eq!(s.design.air_supply.choices, vec![AirSupply::Bleed]);
    let p = sample_profile(&s);
    let o = optimise(&s, &p, &|_| {}).unwrap();
    assert_eq!(o.best.design.air_supply, AirSupply::Bleed);
    assert!(o.supplies.len() <= 1);
    let before = 0.029670758732223246_f64;
    assert!(
        ((o.best.net_saving - before) / before).abs() <= 1e-10,
        "net saving {} against {before}",
        o.best.net_saving
    );
    assert_eq!(format!("{:.1}", o.best.fuel_saved_t), "100.0");
    let evals: Vec<usize> = o.searches.iter().map(|s| s.evaluations).collect();
    assert_eq!(evals, vec![1179, 790]);
    // Bit for bit, today: the study without the line is the study that names the bleed as its
    // only supply.
    let only = "air_supply = { start = \"bleed\", choices = [\"bleed\"] }";
    let named = shipped_study_with(&[(line, only)]);
    let o_named = optimise(&named, &sample_profile(&named), &|_| {}).unwrap();
    assert_eq!(
        o_named.best.net_saving.to_bits(),
        o.best.net_saving.to_bits()
    );
    assert_eq!(o_named.best.design, o.best.design);
}
