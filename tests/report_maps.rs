//! Design maps resolved around the optimum: every map's axes carry the design it is drawn around
//! exactly, so the ★ sits in a cell that is that design's own evaluation — feasible and of at
//! least its colour (its objective) — K_d (1–100 W/Pa) runs on a log axis, and the cells as drawn
//! tile exactly the variables' domains.

mod common;

use common::root;

use airlube::design::VARIABLES;
use airlube::optimise::explore::{design_maps, refined_axis, spans_decades, DesignGrid};
use airlube::optimise::optimise;
use airlube::optimise::problem::DesignMap;
use airlube::profile;
use airlube::report::optimise_figures::map_figure;
use airlube::study;

/// The index of the cell between drawn edges `e` holding `v`.
fn cell_of(e: &[f64], v: f64) -> usize {
    (0..e.len() - 1)
        .find(|&i| v >= e[i] && v <= e[i + 1])
        .unwrap_or_else(|| panic!("{v} outside the map's cells {e:?}"))
}

#[test]
fn refined_axis_holds_the_design_and_its_neighbours() {
    for (lo, hi, at, log) in [
        (0.15, 0.5, 0.4959, false),
        (0.0, 0.3, 0.1323, false),
        (0.0, 1.6e6, 2.202e5, false),
        (1.0, 100.0, 7.173, true),
        (1.0, 100.0, 1.0, true),
        (0.15, 0.5, 0.5, false),
    ] {
        let a = refined_axis(lo, hi, 7, at, log);
        assert!(a.contains(&at), "{a:?} lacks {at}");
        assert!(a.windows(2).all(|w| w[1] > w[0]), "not increasing: {a:?}");
        assert!(
            a.iter().all(|v| *v >= lo && *v <= hi),
            "outside bounds: {a:?}"
        );
        assert!(a.len() >= 7, "coarser than the base grid: {a:?}");
        // The design's own cell is narrower than a base spacing: the neighbours resolve it.
        let k = a.iter().position(|v| *v == at).unwrap();
        let f = |v: f64| if log { v.log10() } else { v };
        let step = (f(hi) - f(lo)) / 6.0;
        let near = a
            .get(k + 1)
            .or(a.get(k.wrapping_sub(1)))
            .map(|v| (f(*v) - f(at)).abs())
            .unwrap();
        assert!(
            near < 0.7 * step,
            "{a:?}: nearest neighbour {near} of step {step}"
        );
    }
    assert!(spans_decades(1.0, 100.0) && !spans_decades(0.0, 1.6e6));
    assert!(!spans_decades(0.15, 0.5));
}

/// Every map of the shipped study's optimum law, and of each other law around its best: the ★'s
/// cell is feasible, its value the marked design's objective (so its colour is the optimum's,
/// and no cell of the map is needed to reach it); K_d is on a log axis.
#[test]
fn the_star_sits_in_its_own_feasible_cell() {
    let path = root().join("studies/bulker60k.toml");
    let s = study::load(&path).unwrap();
    let p = profile::load(&root().join("profiles/bulker60k_sample.toml"), &s.plant).unwrap();
    let o = optimise(&s, &p, &|_| {}).unwrap();
    let goal = s.optimiser.objective;
    let mut marked = vec![(o.best.design, o.best.objective(goal))];
    for search in &o.searches {
        if let Some(b) = &search.best {
            if b.design.assist_law != o.best.design.assist_law {
                marked.push((b.design, b.objective(goal)));
            }
        }
    }
    let mut maps = 0;
    for (design, value) in marked {
        let map = DesignMap::new(&s, design.assist_law);
        let grids: Vec<DesignGrid> = design_maps(&s, &p, &map, &design, s.optimiser.map_points);
        let at = design.values();
        for g in &grids {
            maps += 1;
            let name = format!(
                "map_{}_{}_{}",
                g.law, VARIABLES[g.x_var].key, VARIABLES[g.y_var].key
            );
            // The cells as drawn tile exactly the variables' domains (the study's bounds).
            let (fig, extras) = map_figure(&s, &o, g, None);
            let (ex, ey) = fig.edges(&extras);
            for (v, e) in [(g.x_var, &ex), (g.y_var, &ey)] {
                let b = (VARIABLES[v].space)(&s.design);
                let (lo, hi) = (VARIABLES[v].display(b.min), VARIABLES[v].display(b.max));
                let (first, last) = (e[0], e[e.len() - 1]);
                assert!(
                    (first - lo).abs() <= 1e-9 * lo.abs().max(1.0)
                        && (last - hi).abs() <= 1e-9 * hi.abs().max(1.0),
                    "{name}: {} drawn over {first}..{last}, its domain is {lo}..{hi}",
                    VARIABLES[v].key
                );
            }
            let ix = cell_of(&ex, VARIABLES[g.x_var].display(at[g.x_var]));
            let iy = cell_of(&ey, VARIABLES[g.y_var].display(at[g.y_var]));
            assert_eq!(
                g.infeasible[iy][ix], None,
                "{name}: the ★ is in a hatched cell"
            );
            let cell = g.values[iy][ix];
            assert!(
                (cell - value).abs() <= 1e-9 * value.abs().max(1.0),
                "{name}: the ★'s cell shows {cell}, the design {value}"
            );
            for (v, log) in [(g.x_var, g.log_axes.0), (g.y_var, g.log_axes.1)] {
                assert_eq!(
                    log,
                    VARIABLES[v].key == "droop_gain_w_per_pa",
                    "{name}: log axis of {}",
                    VARIABLES[v].key
                );
            }
        }
    }
    assert!(maps >= 9, "only {maps} maps");
}
