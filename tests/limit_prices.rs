//! The price of each limit (`limit_prices`): monotone, zero for non-binding limits, the binding
//! limits of the shipped study found from its transient margins, and a hand-checkable steady
//! case.

mod common;

use common::{bleed_only, root};

use std::sync::OnceLock;

use airlube::design::Design;
use airlube::evaluate::evaluate;
use airlube::optimise::limit_prices::{
    binding_limits, limit_prices, price, Binding, Limit, LimitPrices, RELAX,
};
use airlube::optimise::problem::{DesignMap, PlantObjective};
use airlube::optimise::transient_check::{demanding_bin, transient_checks, TransientChecks};
use airlube::optimise::{optimise, Outcome};
use airlube::profile::{self, Profile};
use airlube::study::{self, Study};

struct Shipped {
    study: Study,
    profile: Profile,
    outcome: Outcome,
    checks: Option<TransientChecks>,
    prices: LimitPrices,
}

/// The shipped study, optimised and priced once for all tests.
fn shipped() -> &'static Shipped {
    static CELL: OnceLock<Shipped> = OnceLock::new();
    CELL.get_or_init(|| {
        // The bleed-only optimisation: its binding limits are the bleed's (valve pressure).
        let path = root().join("studies/bulker60k.toml");
        let text = bleed_only(&std::fs::read_to_string(&path).unwrap());
        let study = study::parse(&text, &path).unwrap();
        let profile =
            profile::load(&root().join("profiles/bulker60k_sample.toml"), &study.plant).unwrap();
        let outcome = optimise(&study, &profile, &|_| {}).unwrap();
        let checks = demanding_bin(&outcome.best_eval, &profile)
            .map(|b| transient_checks(&study, &profile, &outcome.best.design, b));
        let prices = limit_prices(&study, &profile, &outcome, checks.as_ref());
        Shipped {
            study,
            profile,
            outcome,
            checks,
            prices,
        }
    })
}

/// The binding limits of the shipped study, found independently of the module: the transient
/// limit with the smallest relative margin in the optimum's checks, and the steady limit with the
/// smallest margin at the ALS-on bins (the valve pressure P_bp < P_s, which is not relaxable).
#[test]
fn shipped_binding_limits_are_found() {
    let s = shipped();
    let c = s.checks.as_ref().expect("the optimum runs the ALS");
    assert!(c.passed);
    let (run, name, margin) = c
        .runs
        .iter()
        .flat_map(|f| {
            f.limits
                .iter()
                .map(move |l| (f.scenario.clone(), l.name, l.margin / l.limit.abs()))
        })
        .min_by(|a, b| a.2.total_cmp(&b.2))
        .unwrap();
    println!(
        "smallest transient margin: {run} {name} {:.2} %",
        100.0 * margin
    );
    let row = s
        .prices
        .prices
        .iter()
        .find(|p| p.limit == name.name())
        .unwrap_or_else(|| panic!("{name} not listed: {:?}", s.prices.prices));
    assert_eq!(row.kind, "transient");
    assert!(row.location.contains(&run), "{}", row.location);
    if name.name() == "settling_time" {
        assert_eq!(row.value, Some(180.0));
        assert!((row.relaxed_to.unwrap() - 198.0).abs() < 1e-9);
    }
    // Steady: the ALS-on bin closest to a limit is closest to P_bp < P_s.
    let (bin, m) = s
        .outcome
        .best_eval
        .bins
        .iter()
        .filter(|b| b.als_on)
        .filter_map(|b| match &b.als {
            Some(Ok(p)) => Some((
                format!("{} {:.1} kn", b.condition, b.speed_kn),
                (p.P_s - p.P_bp) / p.P_s,
            )),
            _ => None,
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    assert!(m < RELAX, "{bin}: {m}");
    let vp = s
        .prices
        .prices
        .iter()
        .find(|p| p.limit == "valve_pressure")
        .expect("valve_pressure listed");
    assert!(vp.location.contains(&bin), "{}", vp.location);
    assert_eq!(vp.relaxed_to, None);
    assert_eq!(vp.fuel_saved_t_per_yr_if_relaxed, None);
    // Deterministic: the same prices again.
    // Every row is a binding limit (or the valve pressure's injector-area proxy, after it).
    let again: Vec<String> = binding_limits(&s.study, &s.outcome, s.checks.as_ref())
        .iter()
        .map(|b| b.limit.name().to_string())
        .collect();
    let rows: Vec<String> = s
        .prices
        .prices
        .iter()
        .map(|p| p.limit.clone())
        .filter(|l| l != Limit::ValvePressureProxy.name())
        .collect();
    assert_eq!(again, rows);
    let proxy = s
        .prices
        .prices
        .iter()
        .find(|p| p.limit == Limit::ValvePressureProxy.name())
        .expect("the valve pressure binds, so its proxy is priced");
    assert_eq!(proxy.value, Some(s.study.plant.air.cda_inj));
}

/// Relaxing a limit never lowers the saving: every priced row is at least the reference, which is
/// at least the optimum.
#[test]
fn relaxing_never_lowers_the_saving() {
    let s = shipped();
    let p = &s.prices;
    assert!(p.reference_fuel_saved_t_per_yr >= s.outcome.best.fuel_saved_t);
    for row in &p.prices {
        if let Some(f) = row.fuel_saved_t_per_yr_if_relaxed {
            assert!(f >= p.reference_fuel_saved_t_per_yr, "{row:?}");
            assert!(row.fuel_gain_t_per_yr >= 0.0);
            assert!(row.net_saving_if_relaxed.unwrap() >= p.reference_net_saving - 1e-12);
        }
    }
}

/// T_exh,max and AFR_min hold with more than 10 % margin at every ALS-on bin of the shipped
/// optimum and keep no bin off: relaxing either gains nothing.
#[test]
fn non_binding_limits_gain_nothing() {
    let s = shipped();
    let lim = &s.study.plant.limits;
    for b in s.outcome.best_eval.bins.iter().filter(|b| b.als_on) {
        let Some(Ok(p)) = &b.als else { panic!() };
        assert!(p.T_exh < (1.0 - RELAX) * lim.t_exh_max);
        assert!(p.AFR > (1.0 + RELAX) * lim.afr_min);
    }
    let reference = s.outcome.best.clone();
    let listed = binding_limits(&s.study, &s.outcome, s.checks.as_ref());
    for limit in [Limit::TExhMax, Limit::AfrMin] {
        assert!(listed.iter().all(|b| b.limit != limit));
        let row = price(
            &s.study,
            &s.profile,
            &s.outcome.best.design,
            &reference,
            &Binding {
                limit,
                places: vec![],
            },
        );
        let f = row.fuel_saved_t_per_yr_if_relaxed.unwrap();
        assert!(
            (f - reference.fuel_saved_t).abs() <= 1e-9,
            "{limit:?}: {f} vs {}",
            reference.fuel_saved_t
        );
        assert!(row.fuel_gain_t_per_yr.abs() <= 1e-9);
    }
}

/// A hand-checkable steady case: with T_exh,max at 635 K the shipped optimum's laden 14 kn bin
/// (T_exh ≈ 639 K with the ALS on) is kept off by `t_exh_max`; relaxed by 10 % (698.5 K) it
/// switches on, and the annual fuel gained is exactly that bin's hours × (baseline fuel − ALS
/// engine fuel − genset fuel) from the steady solver. The price is at least that.
#[test]
fn relaxed_exhaust_temperature_switches_one_bin_on() {
    let s = shipped();
    let mut tight = s.study.clone();
    tight.plant.limits.t_exh_max = 635.0;
    let relaxed = Limit::TExhMax.relax(&tight).unwrap();
    assert!((relaxed.plant.limits.t_exh_max - 698.5).abs() < 1e-9);
    // A relaxed study is one a study file could state: it passes the plant's validation.
    assert_eq!(relaxed.plant.validate(), Ok(()));
    let d: Design = s.outcome.best.design;
    let policy = s.study.optimiser.policy;
    let e_tight = evaluate(&tight.plant, &s.profile, &d, policy);
    let e_relaxed = evaluate(&relaxed.plant, &s.profile, &d, policy);
    let mut switched = Vec::new();
    for (a, b) in e_tight.bins.iter().zip(&e_relaxed.bins) {
        if a.als_on != b.als_on {
            assert!(!a.als_on && b.als_on);
            let violated = airlube::plant::steady::Limit::names(&a.violated());
            assert!(violated.contains(&"t_exh_max".to_string()));
            switched.push(b);
        }
    }
    assert_eq!(switched.len(), 1, "exactly one bin switches on");
    let bin = switched[0];
    assert_eq!((bin.condition.as_str(), bin.speed_kn), ("laden", 14.0));
    let (Ok(base), Some(Ok(als))) = (&bin.baseline, &bin.als) else {
        panic!()
    };
    assert!(als.T_exh > 635.0 && als.T_exh < 698.5 && als.net_saving > 0.0);
    let by_hand = bin.hours * 3600.0 * (base.G_f - als.G_f - als.G_gen) / 1e3;
    let map = DesignMap::new(&tight, d.assist_law);
    let k_tight = PlantObjective::new(&tight, &s.profile, map.clone())
        .steady_kpis(&d)
        .0;
    let k_relaxed = PlantObjective::new(&relaxed, &s.profile, map)
        .steady_kpis(&d)
        .0;
    let gained = k_relaxed.fuel_saved_t - k_tight.fuel_saved_t;
    assert!(by_hand > 0.0);
    assert!(
        (gained - by_hand).abs() < 1e-9 * by_hand.max(1.0),
        "{gained} vs {by_hand}"
    );
    // The price of the limit on the tight study, against that design, is at least the bin.
    let row = price(
        &tight,
        &s.profile,
        &d,
        &k_tight,
        &Binding {
            limit: Limit::TExhMax,
            places: vec!["laden 14.0 kn: keeps the ALS off".into()],
        },
    );
    println!("{row:?}");
    assert!(row.fuel_gain_t_per_yr >= gained - 1e-9, "{row:?}");
}

/// The prices do not depend on the thread count: one thread gives the same rows, bit for bit.
#[test]
fn prices_are_thread_count_independent() {
    let s = shipped();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let one = pool.install(|| limit_prices(&s.study, &s.profile, &s.outcome, s.checks.as_ref()));
    assert_eq!(one.prices, s.prices.prices);
    assert_eq!(
        one.reference_fuel_saved_t_per_yr.to_bits(),
        s.prices.reference_fuel_saved_t_per_yr.to_bits()
    );
}

/// A relaxation is held at the end of the range a study file may state for the limit
/// (docs/STUDY_KEYS.md: max_exhaust_temperature_k ≤ 1000 K, min_afr ≥ 10): T_exh,max = 950 K
/// relaxes to 1000 K, not 1045 K; AFR_min = 10.5 to 10, not 9.45; the shipped limits relax by
/// the plain 10 %.
#[test]
fn relaxations_stay_inside_the_accepted_ranges() {
    let path = root().join("studies/bulker60k.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let shipped = study::parse(&text, &path).unwrap();
    assert_eq!(Limit::TExhMax.relaxed(&shipped), Some(723.15 * 1.1));
    assert_eq!(Limit::AfrMin.relaxed(&shipped), Some(26.0 * 0.9));
    assert_eq!(Limit::ScavengeDip.relaxed(&shipped), Some(50_000.0 * 1.1));
    let edge = text
        .replace(
            "max_exhaust_temperature_k = 723.15",
            "max_exhaust_temperature_k = 950.0",
        )
        .replace("min_afr = 26.0", "min_afr = 10.5");
    assert_ne!(edge, text);
    let s = study::parse(&edge, &path).unwrap();
    assert_eq!(Limit::TExhMax.relaxed(&s), Some(1000.0));
    assert_eq!(Limit::AfrMin.relaxed(&s), Some(10.0));
    assert_eq!(Limit::ValvePressure.relaxed(&s), None);
}
