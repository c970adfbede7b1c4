//! The answer under uncertainty (MODEL.md §7.4): every design evaluated on the same
//! deterministic samples of the study's `[uncertainty]` inputs (common random numbers), the
//! distribution of its annual fuel saving and NPV, and the robust objective — a quantile of one
//! of them.
//!
//! * **Samples** ([`SampleSet::build`]): each sample is a whole study (the study text with the
//!   uncertain keys set, validated like the file, [`crate::study::uncertainty`]), its profile
//!   resolved against that study's plant, and its β = 0 baselines — which depend on the sample
//!   (an engine efficiency changes the baseline) but not on the design — solved once per
//!   (bin, sample) here, before any parallel evaluation of designs.
//! * **Policy** ([`SampleSet::evaluation`]): per sample and bin the operating policy decides
//!   again whether the ALS runs (and the bleed, under best-bleed) on the sample's plant — the
//!   controller sees the real plant. The hours factor scales the bins' hours of the evaluation
//!   (the solved points do not depend on hours); fuel price, carbon price and every cost enter
//!   through the sample's economics.
//! * **Quantiles** ([`crate::solve::quantile::quantile`]): linear interpolation between order statistics (Hyndman &
//!   Fan 1996, definition 7, the default of R and NumPy). The sample that *defines* a quantile
//!   is the order statistic nearest to it (rank round((n − 1) q), ties by sample index): the
//!   robust optimum's transient checks are run at the nominal inputs and at that sample
//!   ([`SampleSet::sample_checks`]).

use rayon::prelude::*;
use serde::Serialize;

use super::transient_check::{demanding_bin, transient_checks, TransientChecks, TransientFailure};
use super::OptimiseError;
use crate::design::Design;
use crate::evaluate::aggregate::totals;
use crate::evaluate::{evaluate_with_baselines, Baselines, Evaluation};
use crate::params::Plant;
use crate::profile::{Profile, MAX_HOURS_PER_YEAR};
use crate::solve::quantile::{ascending, bound_needs, quantile, quantile_upper_bound};
use crate::study::uncertainty::Draw;
use crate::study::{Objective as Goal, Policy, Study};

/// Most profile evaluations a robust search may need: samples × the worst-case design
/// evaluations of one search × the searches (each air supply with each assist law it uses, the
/// blower once). At about 0.35 ms per evaluation of the shipped 19-bin profile on one core
/// (best-bleed about twice that), 10⁶ is some 3–6 minutes on 2 cores; the shipped study needs
/// 64 × 741 × 5 = 237,120.
pub const MAX_ROBUST_EVALUATIONS: usize = 1_000_000;

/// One uncertain sample: its values, its study, its profile and its baselines.
#[derive(Debug, Clone)]
pub struct Sample {
    /// The uncertain inputs' values, in input order (file units).
    pub draw: Draw,
    /// The study with the sample's values.
    pub study: Study,
    /// The profile resolved against the sample's plant.
    pub profile: Profile,
    /// Factor on every bin's hours.
    pub hours_scale: f64,
    /// The β = 0 baselines of the sample's profile on its plant.
    baselines: Baselines,
}

/// The samples every design is evaluated on, and what the robust objective takes of them.
#[derive(Debug, Clone)]
pub struct SampleSet {
    /// Names of the uncertain inputs.
    pub names: Vec<String>,
    /// Their study keys.
    pub keys: Vec<String>,
    /// Their distributions, as text.
    pub distributions: Vec<String>,
    /// The samples, in Sobol' order.
    pub samples: Vec<Sample>,
    /// The quantity whose quantile the robust objective maximises (fuel or NPV).
    pub quantity: Goal,
    /// That quantile.
    pub quantile: f64,
    /// Operating policy of the nominal study.
    policy: Policy,
    /// The nominal plant (a sample with the same plant needs no transient checks of its own).
    nominal_plant: Plant,
    /// Whether [`SampleSet::distribution_above`] may stop at a proof that a design's quantile
    /// lies below its floor (on; [`SampleSet::exhaustive`] turns it off).
    prune: bool,
}

/// What one design gives in one sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SampleOutcome {
    /// Annual fuel saved [t/yr].
    pub fuel_saved_t: f64,
    /// Net present value \[USD\].
    pub npv_usd: f64,
    /// Hours per year with the ALS on \[h\].
    pub als_on_hours: f64,
    /// Break-even fuel price [USD/t]; `None` when nothing is saved.
    pub break_even_usd_per_t: Option<f64>,
}

/// One design's outcomes on every sample, and the robust objective's value.
#[derive(Debug, Clone, PartialEq)]
pub struct Distribution {
    /// Per sample, in sample order.
    pub outcomes: Vec<SampleOutcome>,
    /// The quantile of the robust quantity.
    pub value: f64,
    /// The sample that defines it (module documentation).
    pub defining: usize,
}

/// The distribution's figures as every output gives them (JSON `robust`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// The robust objective's quantile (0.1: P10).
    pub quantile: f64,
    /// Number of samples.
    pub samples: usize,
    /// P10 of the annual fuel saved [t/yr].
    pub fuel_saved_t_per_yr_p10: f64,
    /// P50.
    pub fuel_saved_t_per_yr_p50: f64,
    /// P90.
    pub fuel_saved_t_per_yr_p90: f64,
    /// The quantile `quantile` of the annual fuel saved [t/yr].
    pub fuel_saved_t_per_yr_quantile: f64,
    /// P10 of the NPV \[USD\].
    pub npv_usd_p10: f64,
    /// P50.
    pub npv_usd_p50: f64,
    /// P90.
    pub npv_usd_p90: f64,
    /// The quantile `quantile` of the NPV \[USD\].
    pub npv_usd_quantile: f64,
    /// Fraction of the samples with NPV > 0.
    pub probability_npv_positive: f64,
    /// Median over the samples of the break-even fuel price [USD/t] (a sample that saves nothing
    /// never breaks even and counts as above every price); `None` if that median never breaks
    /// even.
    pub break_even_fuel_price_usd_per_t_p50: Option<f64>,
    /// Median hours per year with the ALS on \[h\].
    #[serde(rename = "als_on_h_per_yr_p50")]
    pub als_on_hours_p50: f64,
}

/// The index of the sample whose value is the order statistic of rank round((n − 1) p) (ties
/// by index); 0 if empty.
pub fn defining_sample(values: &[f64], p: f64) -> usize {
    let idx = ascending(values);
    let rank = ((values.len().saturating_sub(1) as f64) * p).round() as usize;
    idx.get(rank).copied().unwrap_or(0)
}

/// Refuses a robust optimisation of `study` that would need more than
/// [`MAX_ROBUST_EVALUATIONS`] profile evaluations; the count otherwise.
pub fn check_work(study: &Study) -> Result<usize, String> {
    let Some(u) = &study.uncertainty else {
        return Ok(0);
    };
    if study.optimiser.objective != Goal::Robust {
        return Ok(u.samples);
    }
    let o = &study.optimiser;
    let per_law = o.particles * (o.iterations + 1)
        + 6 * o.nelder_mead_iterations
        + 15 * o.surrogate_iterations;
    let laws = super::searches_of(study).len();
    let need = u.samples.saturating_mul(per_law).saturating_mul(laws);
    if need > MAX_ROBUST_EVALUATIONS {
        return Err(format!(
            "the robust objective would make up to {need} profile evaluations ({} samples × {per_law} designs per search × {laws} searches of air supply and law): allowed at most {MAX_ROBUST_EVALUATIONS} (minutes, not hours); lower [uncertainty] samples or the [optimiser] budgets",
            u.samples
        ));
    }
    Ok(need)
}

impl SampleSet {
    /// The samples of `study`'s `[uncertainty]` over `profile` (`None` without one): every
    /// sample's study, profile and baselines, solved here once (in parallel over the samples,
    /// before any design is evaluated).
    pub fn build(study: &Study, profile: &Profile) -> Result<Option<SampleSet>, OptimiseError> {
        let Some(u) = &study.uncertainty else {
            return Ok(None);
        };
        u.check_hours(&study.path, profile.total_hours(), MAX_HOURS_PER_YEAR)?;
        let samples: Result<Vec<Sample>, OptimiseError> = u
            .draws()
            .into_par_iter()
            .map(|draw| {
                let s = u.sample_study(&study.path, &draw)?;
                let prof = if s.plant == study.plant {
                    profile.clone()
                } else {
                    crate::profile::load(&profile.path, &s.plant)?
                };
                let baselines = Baselines::solve(&s.plant, &prof);
                Ok(Sample {
                    hours_scale: u.hours_scale(&draw),
                    draw,
                    study: s,
                    profile: prof,
                    baselines,
                })
            })
            .collect();
        Ok(Some(SampleSet {
            names: u.inputs.iter().map(|i| i.name.clone()).collect(),
            keys: u.inputs.iter().map(|i| i.key.clone()).collect(),
            distributions: u.inputs.iter().map(|i| i.distribution.text()).collect(),
            samples: samples?,
            quantity: study.optimiser.quantity,
            quantile: study.optimiser.quantile,
            policy: study.optimiser.policy,
            nominal_plant: study.plant.clone(),
            prune: true,
        }))
    }

    /// `design` over sample `i`'s profile on its plant, the policy deciding per bin again, with
    /// the bins' hours scaled by the sample's factor.
    pub fn evaluation(&self, i: usize, design: &Design) -> Evaluation {
        let s = &self.samples[i];
        let mut e = evaluate_with_baselines(
            &s.study.plant,
            &s.profile,
            design,
            self.policy,
            &s.baselines,
        );
        for b in &mut e.bins {
            b.hours *= s.hours_scale;
        }
        e
    }

    /// What `design` gives in sample `i`: fuel saved, NPV and break-even price at the sample's
    /// economics, hours with the ALS on.
    pub fn outcome(&self, i: usize, design: &Design) -> SampleOutcome {
        let s = &self.samples[i].study;
        let t = totals(&self.evaluation(i, design), s.fuel.carbon_factor);
        let econ = &s.economics;
        let capital =
            econ.capital_cost(s.plant.air.length, design.d_pipe_m, design.assist_rating_w);
        SampleOutcome {
            fuel_saved_t: t.fuel_saved_t,
            npv_usd: econ.npv(capital, t.fuel_saved_t),
            als_on_hours: t.als_on_hours,
            break_even_usd_per_t: econ.break_even_fuel_price(capital, t.fuel_saved_t),
        }
    }

    /// `design` on every sample (in parallel), with the robust objective's value.
    pub fn distribution(&self, design: &Design) -> Distribution {
        let outcomes: Vec<SampleOutcome> = (0..self.samples.len())
            .into_par_iter()
            .map(|i| self.outcome(i, design))
            .collect();
        self.distribution_of(outcomes)
    }

    /// The same set with pruning off: [`SampleSet::distribution_above`] evaluates every sample
    /// whatever its floor (the slow path the pruned search is compared with).
    pub fn exhaustive(self) -> SampleSet {
        SampleSet {
            prune: false,
            ..self
        }
    }

    /// `design` on every sample, as [`SampleSet::distribution`], unless its quantile is proven
    /// not to exceed `floor` first: then `None` (the design is of no interest to a search that
    /// only asks whether it beats `floor`; a search that must know whether it ties passes the
    /// next float below). The samples are evaluated in `order` (a permutation of the sample
    /// indices; the cost depends on it, the answer does not), a chunk of
    /// [`bound_needs`] at a time (each chunk in parallel); after each chunk the
    /// proof is an upper bound of the quantile from the samples evaluated so far
    /// ([`quantile_upper_bound`], which holds bit for bit) at or below `floor`. A returned
    /// distribution is bit for bit [`SampleSet::distribution`]'s (every sample's outcome is a
    /// function of the sample and the design alone). Without a floor, or with pruning off,
    /// every sample is evaluated.
    pub fn distribution_above(
        &self,
        design: &Design,
        floor: Option<f64>,
        order: &[usize],
    ) -> Option<Distribution> {
        let n = self.samples.len();
        let (Some(floor), true, true) = (floor, self.prune, order.len() == n) else {
            return Some(self.distribution(design));
        };
        let mut outcomes: Vec<Option<SampleOutcome>> = vec![None; n];
        let mut known: Vec<f64> = Vec::with_capacity(n);
        for chunk in order.chunks(bound_needs(n, self.quantile)) {
            let part: Vec<(usize, SampleOutcome)> = chunk
                .par_iter()
                .map(|&i| (i, self.outcome(i, design)))
                .collect();
            for (i, o) in part {
                known.push(self.value(&o));
                outcomes[i] = Some(o);
            }
            if known.len() < n
                && quantile_upper_bound(&known, n, self.quantile).is_some_and(|q| q <= floor)
            {
                return None;
            }
        }
        let outcomes: Option<Vec<SampleOutcome>> = outcomes.into_iter().collect();
        outcomes.map(|o| self.distribution_of(o))
    }

    /// The sample indices in ascending order of `d`'s robust quantity (ties by index): the order
    /// in which a design near `d` is most quickly proven below a floor.
    pub fn ascending(&self, d: &Distribution) -> Vec<usize> {
        ascending(&self.values(&d.outcomes))
    }

    /// The distribution of per-sample `outcomes` (in sample order).
    fn distribution_of(&self, outcomes: Vec<SampleOutcome>) -> Distribution {
        let values = self.values(&outcomes);
        Distribution {
            value: quantile(&values, self.quantile).unwrap_or(f64::NEG_INFINITY),
            defining: defining_sample(&values, self.quantile),
            outcomes,
        }
    }

    /// The robust quantity of each outcome.
    fn values(&self, outcomes: &[SampleOutcome]) -> Vec<f64> {
        outcomes.iter().map(|o| self.value(o)).collect()
    }

    /// The robust quantity of one outcome.
    fn value(&self, o: &SampleOutcome) -> f64 {
        match self.quantity {
            Goal::NetPresentValue => o.npv_usd,
            // The quantity is fuel or NPV (validated); a robust quantity is not one.
            Goal::FuelSaving | Goal::Robust => o.fuel_saved_t,
        }
    }

    /// The figures of a distribution.
    pub fn summary(&self, d: &Distribution) -> Summary {
        let fuel: Vec<f64> = d.outcomes.iter().map(|o| o.fuel_saved_t).collect();
        let npv: Vec<f64> = d.outcomes.iter().map(|o| o.npv_usd).collect();
        let hours: Vec<f64> = d.outcomes.iter().map(|o| o.als_on_hours).collect();
        let prices: Vec<f64> = d
            .outcomes
            .iter()
            .map(|o| o.break_even_usd_per_t.unwrap_or(f64::INFINITY))
            .collect();
        let q = |v: &[f64], p: f64| quantile(v, p).unwrap_or(0.0);
        let n = d.outcomes.len().max(1) as f64;
        let median_price = q(&prices, 0.5);
        Summary {
            quantile: self.quantile,
            samples: d.outcomes.len(),
            fuel_saved_t_per_yr_p10: q(&fuel, 0.1),
            fuel_saved_t_per_yr_p50: q(&fuel, 0.5),
            fuel_saved_t_per_yr_p90: q(&fuel, 0.9),
            fuel_saved_t_per_yr_quantile: q(&fuel, self.quantile),
            npv_usd_p10: q(&npv, 0.1),
            npv_usd_p50: q(&npv, 0.5),
            npv_usd_p90: q(&npv, 0.9),
            npv_usd_quantile: q(&npv, self.quantile),
            probability_npv_positive: npv.iter().filter(|&&v| v > 0.0).count() as f64 / n,
            break_even_fuel_price_usd_per_t_p50: median_price.is_finite().then_some(median_price),
            als_on_hours_p50: q(&hours, 0.5),
        }
    }

    /// The transient checks of `design` at the sample that defines its quantile (at that
    /// sample's most demanding ALS-on bin, on its plant), merged into its checks at the nominal
    /// values, `nominal`: a run's name is prefixed by `P10 sample 17:`. The nominal checks alone
    /// when the sample's plant is the nominal one and its demanding bin the same (the same runs).
    /// `known`: the design's distribution when the caller has it — also that of the design with
    /// other controller gains, which the steady evaluation does not read (every PI error is zero
    /// at a steady state) — else it is computed here.
    pub fn sample_checks(
        &self,
        design: &Design,
        nominal: TransientChecks,
        known: Option<&Distribution>,
    ) -> TransientChecks {
        let i = match known {
            Some(d) => d.defining,
            None => self.distribution(design).defining,
        };
        let s = &self.samples[i];
        let eval = self.evaluation(i, design);
        let Some(bin) = demanding_bin(&eval, &s.profile) else {
            return nominal;
        };
        let same_bin = bin.condition == nominal.condition && bin.speed_kn == nominal.speed_kn;
        if s.study.plant == self.nominal_plant && same_bin {
            return nominal;
        }
        let label = format!("P{:.0} sample {i}:", 100.0 * self.quantile);
        let at_sample = transient_checks(&s.study, &s.profile, design, bin);
        let mut merged = nominal;
        for (mut f, b) in at_sample.runs.into_iter().zip(at_sample.run_bins) {
            f.scenario = format!("{label} {}", f.scenario);
            merged.runs.push(f);
            merged.run_bins.push(b);
        }
        for v in at_sample.violated {
            merged.violated.push(match v {
                TransientFailure::Limit { run, limit } => TransientFailure::Limit {
                    run: format!("{label} {run}"),
                    limit,
                },
                other => other,
            });
        }
        merged.passed = merged.violated.is_empty();
        merged
    }
}

/// One design on the samples, as reported.
#[derive(Debug, Clone, PartialEq)]
pub struct Assessed {
    /// The design.
    pub design: Design,
    /// Its figures.
    pub summary: Summary,
    /// Its distribution.
    pub distribution: Distribution,
}

/// What the report says of the uncertainty: the optimum on the samples and, for the robust
/// objective, the nominal optimum on the same samples beside it.
#[derive(Debug, Clone)]
pub struct Assessment {
    /// The samples.
    pub samples: SampleSet,
    /// The optimum (of whichever objective).
    pub optimum: Assessed,
    /// For the robust objective: the optimum of its quantity at the nominal inputs.
    pub nominal_optimum: Option<Assessed>,
}

impl Assessment {
    /// The assessment of `optimum` (and `nominal`) on `samples`.
    pub fn new(samples: SampleSet, optimum: &Design, nominal: Option<&Design>) -> Assessment {
        let assessed = |d: &Design| {
            let distribution = samples.distribution(d);
            Assessed {
                design: *d,
                summary: samples.summary(&distribution),
                distribution,
            }
        };
        let optimum = assessed(optimum);
        let nominal_optimum = nominal.map(assessed);
        Assessment {
            samples,
            optimum,
            nominal_optimum,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::defining_sample;

    /// The sample that defines a quantile, by hand: for 5, 1, 4, 2, 3 the rank of P10 is
    /// round(4 × 0.1) = 0 — the smallest, 1.0 at index 1 — and of P90 rank 4, 5.0 at index 0.
    #[test]
    fn the_defining_sample_is_the_nearest_order_statistic() {
        let v = [5.0, 1.0, 4.0, 2.0, 3.0];
        assert_eq!(defining_sample(&v, 0.1), 1);
        assert_eq!(defining_sample(&v, 0.9), 0);
    }
}
