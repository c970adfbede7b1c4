//! Plant-agnostic maximisation of an expensive, possibly infeasible objective over the unit box.
//!
//! The caller (the plant optimiser) maps the free design variables to the unit box
//! `x ∈ [0, 1]^d` and supplies an [`Objective`] that evaluates *batches* of points, so that it can
//! evaluate them in parallel and cache them. Every search here maximises; every point handed to
//! [`Objective::evaluate_batch`] lies in `[0, 1]^d` (each method's bound handling is described on
//! the method); an infeasible point is never reported as the optimum.
//!
//! # Methods
//! * [`particle_swarm`] — argmin's particle swarm, a global, population-based search; one batch
//!   per generation;
//! * [`nelder_mead`] — argmin's Nelder–Mead simplex in an unbounded variable `z` mapped onto the
//!   box by `x = (1 + sin z) / 2`;
//! * [`surrogate_trust_region`] — a local, model-based refinement: a least-squares quadratic
//!   surrogate maximised by a clarabel QP inside a trust region;
//! * [`optimise`] — the three in sequence (global search, then two local polishes);
//! * [`multistart`] — the plant optimiser's search: a fixed space-filling (Halton) start set,
//!   lock-step compass searches from the best start of each basin, and a polish of the best
//!   basin (Nelder–Mead, fine axis scans, a last compass search). Built for objectives that are
//!   piecewise smooth with jumps (a staircase) and cut by infeasible regions, where a
//!   population-based search lands in a basin that depends on its seed.
//!
//! # Infeasibility
//! [`Eval::Infeasible`] and a [`Eval::Feasible`] value that is not finite are both treated as
//! infeasible. The swarm and Nelder–Mead (both argmin solvers) minimise the cost `−f` with the
//! constant [`INFEASIBLE_COST`] for infeasible points; the surrogate is fitted to feasible points
//! only and shrinks its trust region when a step is infeasible. The
//! reported best is the best *feasible evaluated* point, tracked by this module independently of
//! any solver's notion of "best"; with no feasible point the result is
//! [`SearchError::NoFeasiblePoint`].
//!
//! # Determinism
//! Every method is a deterministic function of its inputs and seed. The swarm draws its random
//! numbers from rand's `StdRng` seeded by `StdRng::seed_from_u64` (the stream is fixed by the
//! locked rand version, 0.9); the surrogate's design of experiments draws from the xoshiro256**
//! stream seeded by SplitMix64 of [`crate::rng`] (Nelder–Mead uses none). All of the search's own
//! arithmetic, argmin's included, runs sequentially on the calling thread (argmin's per-particle
//! rayon evaluation is replaced by one batch per generation); ties are broken by evaluation order.
//! The objective's values are read back in batch order, so evaluating a batch in parallel (rayon)
//! or sequentially gives bit-identical results. [`multistart`] draws no random numbers that affect
//! its result: its seed only permutes the submission order of the fixed start set, and every
//! ranking it makes breaks ties by the fixed order (or by the point itself), not by submission.
//!
//! # Evaluation count and memo
//! A search remembers every point it has evaluated, keyed by the exact bit pattern of `x`; a point
//! that comes up again (a swarm particle held on a bound, a trust-region step onto a known
//! point, the start of one phase being the best of the previous) is answered from that memo and is
//! neither sent to the objective again nor counted in [`SearchResult::evaluations`].

use serde::{Deserialize, Serialize};

mod multistart;
pub use multistart::{halton, primes};
mod nelder_mead;
mod pso;
mod recorder;
use recorder::{point_key, Recorder};
mod surrogate;

/// Cost given to an infeasible point inside the argmin solvers (particle swarm, Nelder–Mead),
/// which minimise `−f`.
///
/// A single constant (independent of how far the point is from feasibility, which the objective
/// does not report) larger than the cost `−f` of any feasible point with `f > −1e30`: a plant
/// figure of merit is many orders of magnitude smaller. The swarm's global best is therefore
/// feasible as soon as any feasible point is known, and the simplex contracts away from
/// infeasible vertices; whatever the costs, the reported optimum is chosen among feasible points
/// only.
pub const INFEASIBLE_COST: f64 = 1e30;

/// Outcome of one objective evaluation.
#[derive(Debug, Clone, PartialEq)]
pub enum Eval {
    /// The design is feasible; the value is to be **maximised**. A non-finite value is treated as
    /// infeasible.
    Feasible(f64),
    /// The design is infeasible (a constraint is violated or the model did not converge).
    Infeasible {
        /// Human-readable cause, for the caller's diagnostics.
        reason: String,
    },
}

/// An objective on the unit box `[0, 1]^d`, evaluated a batch at a time.
///
/// Implementations must be deterministic (the same `x` always gives the same [`Eval`]) and must
/// return exactly one [`Eval`] per point, in the order of `xs`; they may evaluate the points in
/// parallel. A batch of the wrong length is reported as [`SearchError::BatchLength`].
pub trait Objective: Sync {
    /// Number of free variables `d` (at least 1).
    fn dim(&self) -> usize;
    /// Evaluates every point of `xs` (each of length [`Objective::dim`], inside `[0, 1]^d`).
    fn evaluate_batch(&self, xs: &[Vec<f64>]) -> Vec<Eval>;

    /// Evaluates every point of `xs` that may exceed its floor (`floors[i]`; `None`: no floor).
    /// A point may be answered `None` if its value is proven not to exceed its floor (to be
    /// at or below it); a point without a floor never is. The default evaluates every point
    /// ([`Objective::evaluate_batch`]); an objective that can prove a point no better than a
    /// floor for less than an evaluation (the robust objective: an upper bound of a quantile
    /// from a few uncertain samples) saves the rest. The searches pass floors only where a
    /// value at or below the floor changes nothing (a compass poll no better than its basin, an
    /// axis-scan point no better than the scan's start, and neither able to win a tie for the
    /// best point), so that the search runs exactly as with every point evaluated.
    fn evaluate_batch_above(&self, xs: &[Vec<f64>], floors: &[Option<f64>]) -> Vec<Option<Eval>> {
        let _ = floors;
        self.evaluate_batch(xs).into_iter().map(Some).collect()
    }
}

/// Best-so-far record after one batch sent to the objective (for a convergence plot).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HistoryEntry {
    /// Cumulative number of objective evaluations when the batch finished.
    pub evaluation: usize,
    /// Best feasible value found so far (entries start once a feasible point is known).
    pub best_value: f64,
    /// Phase that sent the batch: `"pso"`, `"nelder-mead"` or `"surrogate"`; for
    /// [`multistart`], `"start-set"`, `"local"`, `"nelder-mead"` or `"polish"`.
    pub phase: &'static str,
}

/// Result of a search: the best feasible evaluated point and how it was reached.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SearchResult {
    /// Best feasible point found, in `[0, 1]^d`.
    pub best_x: Vec<f64>,
    /// Objective value at [`SearchResult::best_x`].
    pub best_value: f64,
    /// Number of points sent to the objective (memo hits and caller-supplied points excluded).
    pub evaluations: usize,
    /// Best-so-far value after each batch, in order.
    pub history: Vec<HistoryEntry>,
}

/// Why a search returned no result.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SearchError {
    /// Every evaluated point was infeasible.
    #[error("no feasible point found in {evaluations} evaluations")]
    NoFeasiblePoint {
        /// Number of points evaluated.
        evaluations: usize,
    },
    /// A setting, the start point, a supplied evaluated point or the objective's dimension is
    /// invalid.
    #[error("invalid search input: {0}")]
    InvalidInput(String),
    /// The objective returned the wrong number of results for a batch.
    #[error("objective returned {got} results for a batch of {expected} points")]
    BatchLength {
        /// Points in the batch.
        expected: usize,
        /// Results returned.
        got: usize,
    },
    /// An argmin solver (particle swarm or Nelder–Mead) reported an error.
    #[error("argmin solver failed: {0}")]
    Backend(String),
}

/// Settings of [`particle_swarm`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct PsoSettings {
    /// Swarm size (at least 1); also the size of every generation's batch.
    pub particles: usize,
    /// Generations after the initial swarm (argmin's `max_iters`); the search evaluates at most
    /// `particles × (iterations + 1)` points, plus the start point if one is given.
    pub iterations: usize,
    /// Seed of the swarm's `StdRng` (initial positions and velocities, velocity updates).
    pub seed: u64,
}

impl Default for PsoSettings {
    /// 24 particles, 40 generations, seed 0.
    fn default() -> Self {
        Self {
            particles: 24,
            iterations: 40,
            seed: 0,
        }
    }
}

/// Settings of [`nelder_mead`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NmSettings {
    /// Maximum number of simplex iterations (each evaluates 1, 2 or, on a shrink, `d + 2` points).
    pub max_iter: usize,
    /// Edge of the initial simplex in the transformed variable `z` (radians, > 0). With
    /// `x = (1 + sin z) / 2`, `dx/dz = cos(z) / 2 ≤ 1/2`: a step of `0.2` moves `x` by at most `0.1`.
    pub initial_step: f64,
    /// Convergence tolerance (≥ 0) on the sample standard deviation of the cost `−f` over the
    /// simplex vertices.
    pub tol: f64,
}

impl Default for NmSettings {
    /// 400 iterations, initial step 0.1, tolerance 1e-10.
    fn default() -> Self {
        Self {
            max_iter: 400,
            initial_step: 0.1,
            tol: 1e-10,
        }
    }
}

/// Settings of [`surrogate_trust_region`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SurrogateSettings {
    /// Initial trust-region half-width in the ∞-norm, in `(0, 1]`.
    pub initial_radius: f64,
    /// The search stops when the radius falls below this value (≥ 0; radii below `1e-12`, a few
    /// thousand ulps of 1, are never used whatever this value).
    pub min_radius: f64,
    /// Maximum number of trust-region iterations (each evaluates one step point or one design).
    pub max_iter: usize,
    /// Seed of the design of experiments' orientation: along every axis with room on both sides,
    /// whether the first step is `+h` or `−h` (and so which quadrant the diagonal steps sample).
    pub seed: u64,
}

impl Default for SurrogateSettings {
    /// Initial radius 0.05, minimum radius 1e-4, 100 iterations, seed 0.
    fn default() -> Self {
        Self {
            initial_radius: 0.05,
            min_radius: 1e-4,
            max_iter: 100,
            seed: 0,
        }
    }
}

/// Settings of [`optimise`]: one block per phase.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SearchSettings {
    /// Global phase.
    pub pso: PsoSettings,
    /// First local phase, from the swarm's best point.
    pub nelder_mead: NmSettings,
    /// Final local phase, from the simplex's best point, using every point evaluated so far.
    pub surrogate: SurrogateSettings,
}

/// Maximises `objective` over `[0, 1]^d` with argmin's particle swarm.
///
/// argmin 0.11's `ParticleSwarm` (Standard PSO 2011, Zambrano-Bigiarini et al., 2013) with its
/// default coefficients — inertia `1/(2 ln 2)`, cognitive and social acceleration `1/2 + ln 2` —
/// and a global-best topology, with bounds `[0, 1]^d`, `settings.particles` particles and a
/// `rand::rngs::StdRng` seeded by `StdRng::seed_from_u64(settings.seed)`, run by argmin's
/// `Executor` for `max_iters = settings.iterations` generations after the initial swarm. argmin
/// draws the initial positions uniformly in `[0, 1)^d` and the initial velocities uniformly in
/// `[−1, 1)^d`, and after every move clamps each coordinate of a position to the box (the
/// velocity is kept), so every evaluated point is inside `[0, 1]^d` and optima on a bound are
/// reached exactly. It minimises the cost `−f`, or [`INFEASIBLE_COST`] at an infeasible point.
///
/// If `start` is given it is evaluated first, as a batch of its own, so that the result is never
/// worse than the start; it does not otherwise steer the swarm. The initial swarm is one batch and
/// every generation is one batch (argmin's bulk cost evaluation is routed to
/// [`Objective::evaluate_batch`], not run particle by particle); particles that repeat an
/// evaluated point (typically held on a bound) are answered from the memo. Deterministic for a
/// given `settings.seed` (see the module documentation).
///
/// # Errors
/// [`SearchError::InvalidInput`] for `particles == 0`, `d == 0` or a start of the wrong length
/// or outside the box; [`SearchError::NoFeasiblePoint`] if every evaluated point was infeasible;
/// [`SearchError::BatchLength`] if the objective breaks its contract; [`SearchError::Backend`]
/// if argmin fails.
pub fn particle_swarm<O: Objective + ?Sized>(
    objective: &O,
    settings: PsoSettings,
    start: Option<&[f64]>,
) -> Result<SearchResult, SearchError> {
    let mut recorder = Recorder::new(objective)?;
    settings.validate()?;
    if let Some(x) = start {
        recorder.check_point(x, "start point")?;
    }
    pso::run(&mut recorder, &settings, start)?;
    recorder.finish()
}

/// Maximises `objective` from `start` with argmin's Nelder–Mead simplex.
///
/// argmin has no bounded simplex, so the simplex lives in an unbounded variable `z` and every
/// vertex is mapped onto the box by `x = (1 + sin z) / 2`. Unlike a logistic map, which reaches a
/// bound only as `z → ±∞` where the objective becomes flat in `z`, the sine reaches `x = 0` and
/// `x = 1` at finite `z = ∓π/2`, and near a bound `x` is quadratic in `z`, so an optimum on a
/// bound is a smooth interior optimum in `z` and is reached to full precision. The start is mapped
/// back by `z = asin(2x − 1)`; the initial simplex is `z₀` and `z₀ + initial_step·eᵢ`, evaluated
/// as one batch; afterwards argmin requests one point at a time. argmin minimises the cost `−f`,
/// or [`INFEASIBLE_COST`] at an infeasible point. Stops after `max_iter` iterations or when the
/// standard deviation of the vertex costs drops below `tol`. Deterministic (no random numbers).
///
/// # Errors
/// [`SearchError::InvalidInput`] for invalid settings, `d == 0` or an invalid start;
/// [`SearchError::NoFeasiblePoint`] if every evaluated point was infeasible;
/// [`SearchError::BatchLength`] if the objective breaks its contract; [`SearchError::Backend`]
/// if argmin fails.
pub fn nelder_mead<O: Objective + ?Sized>(
    objective: &O,
    settings: NmSettings,
    start: &[f64],
) -> Result<SearchResult, SearchError> {
    let mut recorder = Recorder::new(objective)?;
    settings.validate()?;
    recorder.check_point(start, "start point")?;
    nelder_mead::run(&mut recorder, &settings, start)?;
    recorder.finish()
}

/// Refines the best known point with a quadratic surrogate in a trust region.
///
/// `evaluated` holds feasible points the caller has already evaluated, with their values; they
/// are used for the model and count as candidates for the optimum but not as evaluations. `start`
/// is evaluated (unless it is among `evaluated`); the incumbent is the best feasible point known.
/// Each iteration:
/// 1. selects, nearest first, up to `2p` known feasible points within ∞-distance `2r` of the
///    incumbent (`r` the trust-region radius, `p = (d+1)(d+2)/2` the number of coefficients),
///    skipping any point closer than `r/10` to one already selected, so that a cluster (such as
///    a converged simplex) does not make the fit degenerate;
/// 2. fits `q(u) = c + gᵀu + ½uᵀHu`, `u = (x − x_inc)/r`, by least squares (SVD). If fewer than
///    `p` points were selected or they are nearly degenerate (smallest singular value below
///    `1e-5` of the largest), a design of `p − 1` points around the incumbent is evaluated as one
///    batch and the iteration ends: two steps of size `h = min(r, 1/2)` along every axis (`±h`,
///    first sign drawn from `settings.seed`; `h/2` and `h` inwards where one side would leave the
///    box) and one diagonal step per pair of axes (the sum of the pair's first steps), which with
///    the incumbent determines a full quadratic. If a design at the same incumbent and radius was
///    already evaluated, the minimum-norm least-squares fit is used instead;
/// 3. maximises `q` over the intersection of the box and the trust region `|x − x_inc|∞ ≤ r` as a
///    QP solved by clarabel: clarabel needs a convex objective, so `−H` is projected onto the
///    positive semidefinite cone by clipping its negative eigenvalues to zero (nalgebra's
///    `SymmetricEigen`), which keeps the model's ascent directions and makes it linear along
///    directions of positive curvature, where the trust region bounds the step;
/// 4. evaluates the QP's solution (clamped into the box) and applies the ratio test
///    `ρ = (f_new − f_inc)/(q(u*) − q(0))`: the radius doubles (to at most 1) if `ρ > 0.75` and
///    halves if `ρ < 0.25` or the point is infeasible; a better point becomes the incumbent. If
///    the model predicts no improvement the radius is divided by 10 without an evaluation.
///
/// Stops when `r < min_radius` (or `r < 1e-12`) or after `max_iter` iterations (an iteration that
/// evaluates a design evaluates no step). Every evaluated point is inside the
/// box; infeasible points never become the incumbent. Deterministic for a given `settings.seed`.
///
/// # Errors
/// [`SearchError::InvalidInput`] for invalid settings, `d == 0`, an invalid start or an
/// `evaluated` entry of the wrong length, outside the box or with a non-finite value;
/// [`SearchError::NoFeasiblePoint`] if neither `start` nor any of `evaluated` is feasible;
/// [`SearchError::BatchLength`] if the objective breaks its contract.
pub fn surrogate_trust_region<O: Objective + ?Sized>(
    objective: &O,
    settings: SurrogateSettings,
    evaluated: &[(Vec<f64>, f64)],
    start: &[f64],
) -> Result<SearchResult, SearchError> {
    let mut recorder = Recorder::new(objective)?;
    settings.validate()?;
    recorder.check_point(start, "start point")?;
    for (x, value) in evaluated {
        recorder.check_point(x, "evaluated point")?;
        if !value.is_finite() {
            return Err(SearchError::InvalidInput(format!(
                "evaluated point has a non-finite value {value}"
            )));
        }
        recorder.add_known(x, *value);
    }
    surrogate::run(&mut recorder, &settings, start)?;
    recorder.finish()
}

/// Global search then two local polishes: [`particle_swarm`] (from `start` if given), then
/// [`nelder_mead`] from the swarm's best point, then [`surrogate_trust_region`] from the simplex's
/// best point, fed with every feasible point evaluated by the first two phases.
///
/// The phases share one evaluation memo and one best-point record, so the result is the best
/// feasible point of all phases, `evaluations` counts all of them and the history is the
/// concatenation of the phases' histories (labels `"pso"`, `"nelder-mead"`, `"surrogate"`), with
/// a cumulative evaluation count and the overall best so far. Deterministic for given
/// `settings.pso.seed` and `settings.surrogate.seed`.
///
/// # Errors
/// As for the individual phases; every setting and the start are checked before any evaluation.
pub fn optimise<O: Objective + ?Sized>(
    objective: &O,
    settings: SearchSettings,
    start: Option<&[f64]>,
) -> Result<SearchResult, SearchError> {
    let mut recorder = Recorder::new(objective)?;
    settings.pso.validate()?;
    settings.nelder_mead.validate()?;
    settings.surrogate.validate()?;
    if let Some(x) = start {
        recorder.check_point(x, "start point")?;
    }
    pso::run(&mut recorder, &settings.pso, start)?;
    let swarm_best = recorder.best_x()?;
    nelder_mead::run(&mut recorder, &settings.nelder_mead, &swarm_best)?;
    let simplex_best = recorder.best_x()?;
    surrogate::run(&mut recorder, &settings.surrogate, &simplex_best)?;
    recorder.finish()
}

/// Settings of [`multistart`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MultiStartSettings {
    /// Points of the Halton start set (at least 1), evaluated as one batch (plus the start point
    /// if one is given).
    pub start_points: usize,
    /// At most this many local searches (basins), from the best start points (at least 1).
    pub local_searches: usize,
    /// Two local searches start at least this far apart (∞-norm, in `[0, 1]`).
    pub basin_separation: f64,
    /// Initial compass step of every local search (in `(0, 1]`).
    pub initial_step: f64,
    /// A local search has converged when its step falls below this (in `(0, 1]`).
    pub min_step: f64,
    /// Maximum rounds of the lock-step compass searches (and of the final compass search).
    pub max_rounds: usize,
    /// Points of each axis scan of the polish (0 or 1: no scans).
    pub scan_points: usize,
    /// Half-width of the axis scans (in `(0, 1]`).
    pub scan_width: f64,
    /// Seed: permutes the order in which the start set is submitted, nothing else — the result
    /// does not depend on it.
    pub seed: u64,
}

impl Default for MultiStartSettings {
    /// 64 start points, 6 local searches 0.2 apart, steps 0.125 → 2⁻¹², 40 rounds, scans of
    /// 17 points over ±0.0625, seed 0.
    fn default() -> Self {
        Self {
            start_points: 64,
            local_searches: 6,
            basin_separation: 0.2,
            initial_step: 0.125,
            min_step: 1.0 / 4096.0,
            max_rounds: 40,
            scan_points: 17,
            scan_width: 0.0625,
            seed: 0,
        }
    }
}

/// Maximises `objective` by multi-start local search from a fixed space-filling start set.
///
/// 1. **Start set.** `start` (if given) and the first `start_points` points of the Halton
///    sequence (bases 2, 3, 5, 7, … — the radical inverses of 1, 2, 3, …), one batch. The set
///    is fixed; `settings.seed` only permutes the order of the batch, so the result is the same
///    for every seed.
///    Then the projections of the best `local_searches` of them onto every face of the box
///    (`xₖ = 0` and `xₖ = 1` for every `k`), one batch: an optimum cut by constraints often
///    sits on a bound.
/// 2. **Basins.** The feasible start points ranked by value (ties: the earlier in the fixed
///    set); greedily, up to `local_searches` of them, each at least `basin_separation` from
///    those already chosen, so that the local searches start in different basins.
/// 3. **Local searches.** One compass (coordinate pattern) search per basin, in lock-step:
///    every round polls `x ± h eᵢ` (clamped into the box) of every active search as one batch;
///    a search moves to its best poll point if it improves, else halves `h`, and stops when
///    `h < min_step`. A search that comes within the larger of the two steps of a better
///    search's point has found the same basin and stops (basin bookkeeping). A compass search
///    is not misled by jumps of the objective (it compares values only) and reaches a bound
///    exactly.
/// 4. **Polish** of the best point: [`nelder_mead`] with `nelder_mead` settings (skipped for
///    `max_iter = 0`), which follows diagonal ridges that a coordinate search crosses slowly;
///    then a scan of every axis (`scan_points` values over `±scan_width`, one batch per axis),
///    which finds a higher step of the staircase beyond the compass's last step; then a compass
///    search from the result.
///
/// The result is the best feasible evaluated point, ties to the lexicographically smaller
/// point (independent of the submission order). Deterministic; bit-identical whether or not the
/// objective evaluates its batches in parallel.
///
/// # Errors
/// [`SearchError::InvalidInput`] for invalid settings, `d == 0` or an invalid start;
/// [`SearchError::NoFeasiblePoint`] if no point of the start set is feasible;
/// [`SearchError::BatchLength`] if the objective breaks its contract; [`SearchError::Backend`]
/// if argmin's Nelder–Mead fails.
pub fn multistart<O: Objective + ?Sized>(
    objective: &O,
    settings: MultiStartSettings,
    nelder_mead: NmSettings,
    start: Option<&[f64]>,
) -> Result<SearchResult, SearchError> {
    let mut recorder = Recorder::new(objective)?;
    settings.validate()?;
    nelder_mead.validate()?;
    if let Some(x) = start {
        recorder.check_point(x, "start point")?;
    }
    multistart::run(&mut recorder, &settings, &nelder_mead, start)?;
    recorder.finish()
}

impl MultiStartSettings {
    fn validate(&self) -> Result<(), SearchError> {
        let unit = |v: f64| v > 0.0 && v <= 1.0;
        if self.start_points == 0 || self.local_searches == 0 {
            return Err(SearchError::InvalidInput(
                "the multi-start search needs at least one start point and one local search".into(),
            ));
        }
        if !(self.basin_separation >= 0.0 && self.basin_separation <= 1.0) {
            return Err(SearchError::InvalidInput(format!(
                "basin separation must be in [0, 1], got {}",
                self.basin_separation
            )));
        }
        for (name, v) in [
            ("initial step", self.initial_step),
            ("minimum step", self.min_step),
            ("scan width", self.scan_width),
        ] {
            if !unit(v) {
                return Err(SearchError::InvalidInput(format!(
                    "multi-start {name} must be in (0, 1], got {v}"
                )));
            }
        }
        Ok(())
    }
}

impl PsoSettings {
    fn validate(&self) -> Result<(), SearchError> {
        if self.particles == 0 {
            return Err(SearchError::InvalidInput(
                "the swarm needs at least one particle".into(),
            ));
        }
        Ok(())
    }
}

impl NmSettings {
    fn validate(&self) -> Result<(), SearchError> {
        if !(self.initial_step.is_finite() && self.initial_step > 0.0) {
            return Err(SearchError::InvalidInput(format!(
                "Nelder–Mead initial step must be finite and > 0, got {}",
                self.initial_step
            )));
        }
        if !(self.tol.is_finite() && self.tol >= 0.0) {
            return Err(SearchError::InvalidInput(format!(
                "Nelder–Mead tolerance must be finite and >= 0, got {}",
                self.tol
            )));
        }
        Ok(())
    }
}

impl SurrogateSettings {
    fn validate(&self) -> Result<(), SearchError> {
        if !(self.initial_radius > 0.0 && self.initial_radius <= 1.0) {
            return Err(SearchError::InvalidInput(format!(
                "surrogate initial radius must be in (0, 1], got {}",
                self.initial_radius
            )));
        }
        if !(self.min_radius.is_finite() && self.min_radius >= 0.0) {
            return Err(SearchError::InvalidInput(format!(
                "surrogate minimum radius must be finite and >= 0, got {}",
                self.min_radius
            )));
        }
        Ok(())
    }
}
