//! What the optimisation explored around its optimum, as the report shows it.

use super::provenance::Provenance;
use crate::optimise::explore::{DesignGrid, Sensitivity, TransientSet};
use crate::optimise::limit_prices::LimitPrices;
use crate::optimise::problem::DesignKpis;
use crate::optimise::transient_check::TransientChecks;
use crate::regulation::RegulatoryCredit;

/// Exploration results that go into the report.
#[derive(Debug, Clone)]
pub struct Exploration {
    /// Design maps.
    pub maps: Vec<DesignGrid>,
    /// Assist-rating sweep at the optimum.
    pub rating_sweep: Vec<DesignKpis>,
    /// Pareto front of fuel saved vs assist rating.
    pub pareto: Vec<DesignKpis>,
    /// Sensitivity table.
    pub sensitivity: Vec<Sensitivity>,
    /// Transient runs of the optimum, one set per bin checked.
    pub transient_sets: Vec<TransientSet>,
    /// The optimum's transient checks (key figures).
    pub checks: Option<TransientChecks>,
    /// When the optimum's controller gains were retuned (control co-design): its transient
    /// checks with the study's `[controllers]` gains instead.
    pub study_gains_checks: Option<TransientChecks>,
    /// The price of each binding limit (relaxed by 10 %); `None` if not computed.
    pub limit_prices: Option<LimitPrices>,
    /// Where the report comes from (version, commit, date, command line, seed, input hashes);
    /// `None` leaves it out of the summaries and the Parquet metadata.
    pub provenance: Option<Provenance>,
    /// The optimum's regulatory credit (EEXI/EEDI, CII path, FuelEU Maritime); `None` without
    /// `[regulation]`.
    pub regulatory: Option<RegulatoryCredit>,
}
