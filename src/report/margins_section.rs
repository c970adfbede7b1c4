//! The optimum's margins to its steady limits (MODEL.md §7.4): per bin that runs the ALS, the
//! margin of every steady limit as a fraction of the limit ([`crate::plant::steady::margins`]),
//! as `margin_<limit>` columns of `optimum_bins`, and the smallest of them for the verdict.

use crate::evaluate::Evaluation;
use crate::model::blower::AirSupply;
use crate::params::Plant;
use crate::plant::steady::margins::{margins, WITH_MARGIN};
use crate::plant::steady::Limit;
use crate::plant::steady::BLOWER_LIMITS;

use super::table::Column;

/// The margins of each bin's ALS point where the ALS runs (`None` elsewhere), in
/// [`WITH_MARGIN`] order; `plant` is the design's plant. A bin the blower serves has margins
/// to the blower's limits only ([`BLOWER_LIMITS`]).
fn bin_margins(eval: &Evaluation, plant: &Plant) -> Vec<[Option<f64>; 12]> {
    eval.bins
        .iter()
        .map(|b| match (&b.als, b.als_on) {
            (Some(Ok(p)), true) => {
                let mut m = margins(p, plant);
                // A blower point has no valve, no bleed and no assist: only the limits the
                // blower is held to have a margin (MODEL.md §7.2).
                if b.source == AirSupply::Blower {
                    for (v, l) in m.iter_mut().zip(WITH_MARGIN) {
                        if !BLOWER_LIMITS.contains(&l) {
                            *v = None;
                        }
                    }
                }
                m
            }
            _ => [None; 12],
        })
        .collect()
}

/// The `margin_<limit>` columns of the per-bin table (nullable: empty where the ALS is off or
/// the limit has no margin).
pub fn margin_columns(eval: &Evaluation, plant: &Plant) -> Vec<Column> {
    let m = bin_margins(eval, plant);
    WITH_MARGIN
        .iter()
        .enumerate()
        .map(|(j, l)| {
            Column::OptF64(
                format!("margin_{}_frac", l.name()),
                m.iter().map(|row| row[j]).collect(),
            )
        })
        .collect()
}

/// The smallest margin over the bins that run the ALS: the limit, the bin (condition, speed in
/// kn) and the margin; `None` if the ALS runs nowhere. Ties go to the earlier limit, then bin.
/// The assist rating is left out: the optimiser sizes it to the largest assist power of the ON
/// bins, so its margin is zero by design, not by chance.
pub fn tightest(eval: &Evaluation, plant: &Plant) -> Option<(Limit, String, f64, f64)> {
    let m = bin_margins(eval, plant);
    let mut best: Option<(Limit, String, f64, f64)> = None;
    for (b, row) in eval.bins.iter().zip(&m) {
        for (l, v) in WITH_MARGIN.iter().zip(row) {
            if *l == Limit::AssistRating {
                continue;
            }
            if let Some(v) = *v {
                if best.as_ref().is_none_or(|(_, _, _, x)| v < *x) {
                    best = Some((*l, b.condition.clone(), b.speed_kn, v));
                }
            }
        }
    }
    best
}

/// "The tightest steady limit is valve_pressure at ballast 12.5 kn: 0.1 % margin." for the
/// verdict; `None` if the ALS runs nowhere or the design's values are refused.
pub fn tightest_sentence(eval: &Evaluation, plant: &Plant) -> Option<String> {
    let (l, cond, v_kn, m) = tightest(eval, plant)?;
    Some(format!(
        "The tightest steady limit is {l} at {cond} {v_kn:.1} kn: {:.1} % margin.",
        100.0 * m
    ))
}
