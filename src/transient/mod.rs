//! Transient scenarios as constraint checks (MODEL.md §4.5): switch the ALS on (and off) from the
//! β = 0 steady state and measure what the engine goes through.
//!
//! The run is integrated in segments of constant set points, restarting the integrator at every
//! set-point discontinuity (t_on, t_off) as §0.4 asks; output is sampled on a uniform 0.1 s grid,
//! on which every key figure is evaluated.

use crate::model::assist::AssistLaw;
use crate::model::blower::delivered;
use crate::model::control::ControlMode;
use crate::plant::dynamics::{
    absolute_tolerances, idx, initial_state, DynamicPlant, SetPoints, Signals, BLOWER_FLOW,
};
use crate::plant::steady::{
    solve_blower_point, solve_point, Mode, PointRequest, SteadyError, SteadyPoint,
};
use crate::plant::Ship;
use crate::solve::ode::{IntegrationError, Options, Stats};
use crate::work::Estimate;

mod events;
mod figures;

use events::integrate_segment;
pub use events::MAX_EVENTS;
pub use figures::{
    figures_text, KeyFigures, LimitCheck, TransientLimit, VALVE_OPEN, VALVE_SATURATION_S,
};
use figures::{key_figures, Window};

/// Output sampling interval \[s\] (§0.4).
pub const OUTPUT_DT: f64 = 0.1;
/// Relative tolerance of the integration (§0.4: ≤ 1e-6).
pub const RTOL: f64 = 1e-6;

/// Largest step size after a switch-off, on [t_off, t_end] \[s\] (elsewhere [`H_MAX`]).
///
/// Without ALS flow the pipe's acoustic modes are almost undamped: at the end of the shipped
/// study's switch-off the least damped is ≈ −0.0014 ± 71.7j s⁻¹ (only laminar friction damps it;
/// the injector drop G|G| has zero slope at G = 0), against ≈ −0.42 ± 71.5j s⁻¹ with the ALS on
/// (`tests/transient_plant.rs`, `acoustic_modes_are_nearly_undamped_after_switch_off`). Radau5's error estimate is filtered by (I − γ₀hJ)⁻¹, which scales a mode's error by about
/// 1/(γ₀h|λ|); at the 10 s steps the slow ship tail would otherwise allow (h|λ| ≈ 700) the
/// estimate no longer sees the error the damped-out pipe oscillation leaves on the slow states,
/// and the switch-off key figures drifted by up to 4e-5 (P_s,max) against an rtol 1e-10 run.
/// With h ≤ 0.2 s (h|λ| ≤ 14) they agree to 1e-6 of their signal scales.
///
/// Measured against the rtol 1e-10 run (2026-12-16, shipped switch-off scenarios): the error of
/// the worst figure grows about as the cap cubed — 9.3e-7 at 0.2 s, 1.6e-5 at 0.5 s, 4.0e-5 at
/// 1 s, 4.3e-5 uncapped (P_s,max in mode V). From ≈ 25 s after the switch-off the last segment's
/// flow Q_N−1 oscillates about zero with a period of ≈ 2 s (≈ 240 sign changes up to 600 s), and
/// the air into the sea G_inj = max(Q_N−1, 0) has a kink at each: a Radau step across one loses
/// the method's order, and its error on the slow hull and speed states is what the cap bounds.
pub const H_MAX_OFF: f64 = 0.2;

/// Largest step size before a switch-off \[s\].
pub const H_MAX: f64 = 10.0;

/// Fewest attempted steps the integrator is allowed in one segment (the cap of every segment
/// before it scaled with simulated time).
pub const MIN_STEP_CAP: usize = 100_000;

/// The integrator's step cap of a segment of `duration` seconds whose steps are at most `h_max`
/// long: [`MIN_STEP_CAP`] plus twice the steps at the cap, ⌈duration/h_max⌉ (room for every
/// rejected step and restart besides). The cap scales with simulated time, so a long scenario
/// stops on it only when the integrator is stuck, never because it is long: a day-long
/// switch-off needs 432,000 steps of [`H_MAX_OFF`] after t_off. The work it stands for is
/// bounded before the run by [`cost`].
pub fn step_cap(duration: f64, h_max: f64) -> usize {
    let at_cap = (duration.max(0.0) / h_max).ceil();
    // Both factors are bounded (duration ≤ MAX_T_END, h_max ≥ H_MAX_OFF): no overflow.
    MIN_STEP_CAP + 2 * at_cap as usize
}

/// Most samples of the stored (and written) series of a run: an hour of the 0.1 s output grid.
/// The key figures are always taken on the full grid; only what is kept after them is thinned
/// (`stored`).
pub const MAX_STORED_SAMPLES: usize = 36_001;

/// What to simulate (a study's `[[scenario]]`, or one built by the optimiser).
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioSpec {
    /// Name used in outputs.
    pub name: String,
    /// Control mode.
    pub mode: ControlMode,
    /// Assist law.
    pub law: AssistLaw,
    /// Ship speed of the initial steady state [m/s].
    pub speed: f64,
    /// Bleed fraction β while the ALS is on [-].
    pub beta: f64,
    /// Switch-on time t_on \[s\].
    pub t_on: f64,
    /// Switch-off time t_off \[s\], if the scenario switches off again.
    pub t_off: Option<f64>,
    /// End time \[s\].
    pub t_end: f64,
}

impl ScenarioSpec {
    /// The spec of a study's `[[scenario]]`.
    pub fn from_study(sc: &crate::study::Scenario) -> Self {
        ScenarioSpec {
            name: sc.name.clone(),
            mode: sc.mode,
            law: sc.assist,
            speed: sc.speed,
            beta: sc.bleed_fraction,
            t_on: sc.t_on,
            t_off: sc.t_off,
            t_end: sc.t_end,
        }
    }
}

/// Sampled time series of a run (one entry per 0.1 s).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Time \[s\].
    pub t: Vec<f64>,
    /// Engine speed [rev/s].
    pub n: Vec<f64>,
    /// Engine speed reference [rev/s].
    pub n_ref: Vec<f64>,
    /// Ship speed [m/s].
    pub v_s: Vec<f64>,
    /// Scavenge pressure \[Pa\].
    pub p_s: Vec<f64>,
    /// Exhaust receiver pressure \[Pa\].
    pub p_exh: Vec<f64>,
    /// Exhaust receiver temperature \[K\].
    pub t_exh: Vec<f64>,
    /// Compressor power \[W\].
    pub w_c: Vec<f64>,
    /// Turbine power \[W\].
    pub w_t: Vec<f64>,
    /// Assist power \[W\].
    pub w_as: Vec<f64>,
    /// Blower shaft power W_bl \[W\] (MODEL.md §7.2; 0 when the bleed supplies the air).
    pub w_bl: Vec<f64>,
    /// Fuel rack [-].
    pub f_p: Vec<f64>,
    /// Fuel flow [kg/s].
    pub g_f: Vec<f64>,
    /// Cylinder air flow [kg/s].
    pub g_a: Vec<f64>,
    /// Air–fuel ratio [-].
    pub afr: Vec<f64>,
    /// Valve opening [-].
    pub u_v: Vec<f64>,
    /// Air entering the pipe [kg/s]: the valve flow G_bp, or the blower's delivered flow G_bl
    /// (MODEL.md §7.2; the settling band is then on the blower's flow).
    pub g_bp: Vec<f64>,
    /// ALS flow set point [kg/s].
    pub g_set: Vec<f64>,
    /// Air into the sea [kg/s].
    pub g_inj: Vec<f64>,
    /// Air-layer thickness \[m\].
    pub t_a: Vec<f64>,
    /// Brake power \[W\].
    pub p_b: Vec<f64>,
}

impl Series {
    /// An empty series with room for `samples` samples.
    fn with_capacity(samples: usize) -> Self {
        let v = || Vec::with_capacity(samples);
        Series {
            t: v(),
            n: v(),
            n_ref: v(),
            v_s: v(),
            p_s: v(),
            p_exh: v(),
            t_exh: v(),
            w_c: v(),
            w_t: v(),
            w_as: v(),
            w_bl: v(),
            f_p: v(),
            g_f: v(),
            g_a: v(),
            afr: v(),
            u_v: v(),
            g_bp: v(),
            g_set: v(),
            g_inj: v(),
            t_a: v(),
            p_b: v(),
        }
    }

    /// The samples at `keep` (indices in increasing order).
    fn pick(&self, keep: &[usize]) -> Series {
        let p = |v: &Vec<f64>| keep.iter().map(|&k| v[k]).collect();
        Series {
            t: p(&self.t),
            n: p(&self.n),
            n_ref: p(&self.n_ref),
            v_s: p(&self.v_s),
            p_s: p(&self.p_s),
            p_exh: p(&self.p_exh),
            t_exh: p(&self.t_exh),
            w_c: p(&self.w_c),
            w_t: p(&self.w_t),
            w_as: p(&self.w_as),
            w_bl: p(&self.w_bl),
            f_p: p(&self.f_p),
            g_f: p(&self.g_f),
            g_a: p(&self.g_a),
            afr: p(&self.afr),
            u_v: p(&self.u_v),
            g_bp: p(&self.g_bp),
            g_set: p(&self.g_set),
            g_inj: p(&self.g_inj),
            t_a: p(&self.t_a),
            p_b: p(&self.p_b),
        }
    }

    /// Appends the sample at time `t` of the state `state` with its signals `sig`, at ALS flow
    /// set point `g_set`.
    fn push(&mut self, t: f64, state: &[f64], sig: &Signals, g_set: f64) {
        self.t.push(t);
        self.n.push(state[idx::N]);
        self.n_ref.push(sig.n_ref);
        self.v_s.push(state[idx::V_S]);
        self.p_s.push(state[idx::P_S]);
        self.p_exh.push(sig.core.p_exh);
        self.t_exh.push(state[idx::T_EXH]);
        self.w_c.push(state[idx::W_C]);
        self.w_t.push(sig.core.w_t);
        self.w_as.push(sig.w_as);
        self.w_bl.push(sig.w_bl);
        self.f_p.push(sig.f_p);
        self.g_f.push(sig.core.cyl.g_f);
        self.g_a.push(sig.core.g_a);
        self.afr.push(sig.core.cyl.afr);
        self.u_v.push(state[idx::U_V]);
        self.g_bp.push(sig.g_supply);
        self.g_set.push(g_set);
        self.g_inj.push(sig.g_inj);
        self.t_a.push(sig.core.hp.t_a);
        self.p_b.push(sig.core.cyl.p_b);
    }
}

/// Why a transient run did not complete.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TransientError {
    /// The initial steady state could not be solved.
    #[error("initial steady state: {0}")]
    Initial(#[from] SteadyError),
    /// The integrator stopped.
    #[error("integration stopped: {0}")]
    Integration(#[from] IntegrationError),
    /// The scenario's times cannot be simulated.
    #[error("scenario {name}: {reason}")]
    Spec {
        /// Scenario name.
        name: String,
        /// What is wrong.
        reason: String,
    },
}

/// Longest scenario \[s\]: the 0.1 s output grid is kept in memory.
pub const MAX_T_END: f64 = 86_400.0;

/// Cost of one integrator step [core-seconds]: fixed part and part per pipe node (the Radau IIA
/// stages, the banded pipe factorisation and the Jacobian reuse; measured on the 2-core CI
/// machine, `cargo bench --bench transient -- pipe_nodes`, and on day-long runs).
const STEP_S: (f64, f64) = (6.0e-6, 0.45e-6);
/// Cost of one 0.1 s output sample [core-seconds]: fixed part and part per pipe node (dense
/// output of every state, the plant's signals, the key figures).
const SAMPLE_S: (f64, f64) = (1.0e-6, 0.05e-6);
/// Integrator steps besides those at the step cap: the start and the response to each set-point
/// change (139 steps for the reference 600 s switch-on, about 200 before a switch-off).
const STEPS_PER_CHANGE: f64 = 300.0;
/// Bytes of one sample of the full 0.1 s grid in memory during a run: its 20 series values, its
/// time on the output grid and on the segment's sampling times.
const FULL_SAMPLE_BYTES: f64 = 176.0;
/// Bytes of one stored sample in memory: the stored series, and its table rows and frame while
/// it is written.
const KEPT_SAMPLE_BYTES: f64 = 480.0;
/// Bytes written per stored sample: its CSV line and its Parquet share.
const WRITTEN_SAMPLE_BYTES: f64 = 600.0;
/// Bytes written per run besides its series: key figures and its share of the figures.
const WRITTEN_RUN_BYTES: f64 = 2e6;

/// The estimated cost of running `spec` on a plant with `nodes` pipe nodes ([`run`]): integrator
/// steps (a few hundred per set-point change, and one per [`H_MAX`] before a switch-off and per
/// [`H_MAX_OFF`] after it, at least) and 0.1 s output samples, each priced per pipe node; the
/// full output grid and the stored series with its table held in memory; the stored series and
/// the run's figures written ([`crate::work`]).
pub fn cost(spec: &ScenarioSpec, nodes: usize) -> Estimate {
    let nodes = nodes as f64;
    let changes = 1.0 + if spec.t_off.is_some() { 1.0 } else { 0.0 };
    let t_end = spec.t_end.clamp(0.0, MAX_T_END);
    let before_off = spec.t_off.unwrap_or(t_end).clamp(0.0, t_end);
    let steps =
        STEPS_PER_CHANGE * (1.0 + changes) + before_off / H_MAX + (t_end - before_off) / H_MAX_OFF;
    let samples = t_end / OUTPUT_DT + 1.0;
    let kept = samples.min(MAX_STORED_SAMPLES as f64);
    Estimate {
        cpu_s: steps * (STEP_S.0 + STEP_S.1 * nodes) + samples * (SAMPLE_S.0 + SAMPLE_S.1 * nodes),
        memory_bytes: samples * FULL_SAMPLE_BYTES + kept * KEPT_SAMPLE_BYTES,
        output_bytes: kept * WRITTEN_SAMPLE_BYTES + WRITTEN_RUN_BYTES,
        what: format!("scenario {}", spec.name),
    }
}

/// The estimated cost of running every one of `specs` with `nodes` pipe nodes ([`cost`]): their
/// time and output added, and their memory too (all may run at once, whatever the threads).
pub fn cost_of_all(specs: &[ScenarioSpec], nodes: usize) -> Estimate {
    let simulated: f64 = specs.iter().map(|s| s.t_end).sum();
    let mut total = Estimate {
        cpu_s: 0.0,
        memory_bytes: 0.0,
        output_bytes: 0.0,
        what: format!(
            "{} scenario{} of {} s simulated in all with {nodes} pipe nodes",
            specs.len(),
            if specs.len() == 1 { "" } else { "s" },
            crate::params::spec::format_number(simulated)
        ),
    };
    for spec in specs {
        let e = cost(spec, nodes);
        total.cpu_s += e.cpu_s;
        total.memory_bytes += e.memory_bytes;
        total.output_bytes += e.output_bytes;
    }
    total
}

/// Checks that the scenario's times leave at least one output sample after each set-point change
/// and that the run fits in memory.
fn check_spec(spec: &ScenarioSpec) -> Result<(), TransientError> {
    let last = spec.t_off.unwrap_or(spec.t_on);
    let ok = spec.t_on.is_finite()
        && spec.t_on >= 0.0
        && spec
            .t_off
            .is_none_or(|t| t.is_finite() && t >= spec.t_on + OUTPUT_DT)
        && spec.t_end.is_finite()
        && spec.t_end >= last + OUTPUT_DT
        && spec.t_end <= MAX_T_END
        && spec.speed.is_finite()
        && spec.speed > 0.0
        && spec.beta.is_finite()
        && spec.beta >= 0.0;
    if ok {
        Ok(())
    } else {
        Err(TransientError::Spec {
            name: spec.name.clone(),
            reason: format!(
                "needs 0 <= t_on, t_off >= t_on + {OUTPUT_DT} s, t_end >= last change + {OUTPUT_DT} s, t_end <= {MAX_T_END} s, speed > 0, beta >= 0 (got t_on {}, t_off {:?}, t_end {}, speed {}, beta {})",
                spec.t_on, spec.t_off, spec.t_end, spec.speed, spec.beta
            ),
        })
    }
}

/// A completed run.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// The scenario.
    pub spec: ScenarioSpec,
    /// Sampled series.
    pub series: Series,
    /// Key figures of the last set-point change (t ≥ t_off for a switch-off, t ≥ t_on otherwise).
    pub figures: KeyFigures,
    /// For a switch-off scenario, the key figures of its switch-on part (t_on ≤ t < t_off).
    pub switch_on: Option<KeyFigures>,
    /// State at t_end.
    pub y_final: Vec<f64>,
    /// Work counters summed over the segments.
    pub stats: Stats,
    /// Whether the dedicated blower supplied the air ([`run_blower`]) rather than the bleed.
    pub blower: bool,
}

/// Runs a scenario on `ship` (§4.5): steady β = 0 start, segments [0, t_on], [t_on, t_off],
/// [t_off, t_end], sampled every 0.1 s, at the §0.4 tolerance [`RTOL`]. Steps are at most
/// [`H_MAX`] long, and at most [`H_MAX_OFF`] after a switch-off.
pub fn run(ship: &Ship, spec: &ScenarioSpec) -> Result<Run, TransientError> {
    run_with_rtol(ship, spec, RTOL)
}

/// As [`run`] with relative tolerance `rtol`; the §1.11 absolute tolerances are scaled by
/// `rtol`/[`RTOL`] (a tight reference run for accuracy checks).
pub fn run_with_rtol(ship: &Ship, spec: &ScenarioSpec, rtol: f64) -> Result<Run, TransientError> {
    run_supply(ship, spec, rtol, false)
}

/// As [`run`] with the dedicated blower supplying the air (MODEL.md §7.2): `spec.beta` is the
/// blower's flow set point β_bl (fraction of G_nom), the blower delivers that or what its rating
/// drives, through the lag τ_bl into the pipe; no assist runs (there is no bleed to assist). The settling band is on the blower's flow and the settling targets are the blower's
/// steady points.
pub fn run_blower(ship: &Ship, spec: &ScenarioSpec) -> Result<Run, TransientError> {
    run_supply(ship, spec, RTOL, true)
}

/// [`run_with_rtol`] with the air from the bleed valve or, when `blower`, from the blower.
fn run_supply(
    ship: &Ship,
    spec: &ScenarioSpec,
    rtol: f64,
    blower: bool,
) -> Result<Run, TransientError> {
    check_spec(spec)?;
    let base = solve_point(
        ship,
        &PointRequest {
            mode: Mode::ShipSpeed(spec.speed),
            beta: 0.0,
            law: AssistLaw::None,
        },
        None,
        None,
    )?;
    let pl = ship.plant;
    let g_on = if blower {
        delivered(
            &pl.blower,
            &pl.air,
            &pl.env,
            ship.p_out,
            spec.beta * pl.engine.g_nom,
        )
        .0
        .g
    } else {
        spec.beta * pl.engine.g_nom
    };
    let (series, y, stats) = simulate(ship, spec, &base, g_on, rtol, blower)?;
    let last = series.t.len() - 1;
    let t_change = spec.t_off.unwrap_or(spec.t_on);
    // Settling targets: the steady states at the final set points of each window (same mode,
    // assist law and P_ref), from the steady solver.
    let target_on = final_steady(ship, spec, &base, spec.beta, blower);
    let target_off = final_steady(ship, spec, &base, 0.0, blower);
    let window = Window {
        t_change,
        last,
        t_on: spec.t_on,
        p_target: if spec.t_off.is_some() {
            target_off
        } else {
            target_on
        },
    };
    let figures = key_figures(ship, spec, &series, &window, base.P_s, g_on, &stats);
    // The switch-on part of a switch-off scenario: window [t_on, t_off), judged against the state
    // just before the switch-off.
    let switch_on = spec.t_off.map(|t_off| {
        let end = series
            .t
            .iter()
            .rposition(|&t| t < t_off - 1e-9)
            .unwrap_or(0);
        let window = Window {
            t_change: spec.t_on,
            last: end,
            t_on: spec.t_on,
            p_target: target_on,
        };
        let mut f = key_figures(ship, spec, &series, &window, base.P_s, g_on, &stats);
        f.scenario = format!("{}/switch-on", spec.name);
        f
    });
    Ok(Run {
        spec: spec.clone(),
        series: stored(series, spec),
        figures,
        switch_on,
        y_final: y,
        stats,
        blower,
    })
}

/// Integrates the scenario from the steady state `base` in its segments [0, t_on],
/// [t_on, t_off], [t_off, t_end] (ALS flow set point 0, `g_on`, 0), sampled on the 0.1 s grid:
/// the series, the final state and the work counters summed over the segments. With `blower`
/// the air comes from the blower ([`DynamicPlant::with_blower`]), its flow state at rest at 0.
fn simulate(
    ship: &Ship,
    spec: &ScenarioSpec,
    base: &SteadyPoint,
    g_on: f64,
    rtol: f64,
    blower: bool,
) -> Result<(Series, Vec<f64>, Stats), TransientError> {
    let mut set = SetPoints {
        mode: spec.mode,
        // No assist runs while the blower supplies the air (§7.2: no bleed, nothing to assist).
        law: if blower { AssistLaw::None } else { spec.law },
        n_ref0: base.n_e,
        v_set: base.V_s,
        p_ref: base.P_s,
        g_set: 0.0,
    };
    let mut bounds = vec![
        (0.0, spec.t_on, 0.0),
        (spec.t_on, spec.t_off.unwrap_or(spec.t_end), g_on),
    ];
    if let Some(t_off) = spec.t_off {
        bounds.push((t_off, spec.t_end, 0.0));
    }
    let grid = output_grid(spec.t_end);
    let scale = rtol / RTOL;
    let mut atol = absolute_tolerances(ship);
    let mut y = initial_state(ship, base);
    if blower {
        atol.push(BLOWER_FLOW.atol);
        y.push(0.0);
    }
    let atol = atol.into_iter().map(|a| a * scale).collect();
    let mut options = Options::new(rtol, atol);
    let mut stats = Stats::default();
    let mut series = Series::with_capacity(grid.len());
    for (seg, &(t0, t1, g_set)) in bounds.iter().enumerate() {
        set.g_set = g_set;
        let plant = if blower {
            DynamicPlant::with_blower(ship, set)
        } else {
            DynamicPlant::new(ship, set)
        };
        let times: Vec<f64> = grid
            .iter()
            .copied()
            .filter(|&t| t <= t1 + 1e-9 && (seg == 0 || t > t0 + 1e-9))
            .map(|t| t.min(t1))
            .collect();
        // After a switch-off the pipe's acoustic modes ring almost undamped: cap the step.
        options.h_max = if seg == 2 { H_MAX_OFF } else { H_MAX };
        options.max_steps = step_cap(t1 - t0, options.h_max);
        let mut record =
            |t: f64, state: &[f64]| series.push(t, state, &plant.signals(state), g_set);
        y = integrate_segment(
            &plant,
            &options,
            (t0, &y),
            t1,
            &times,
            &mut stats,
            &mut record,
        )?;
    }
    Ok((series, y, stats))
}

/// The series kept of a run after its key figures: all of it up to [`MAX_STORED_SAMPLES`]
/// samples (every run of up to an hour); of a longer run every k-th sample of the 0.1 s grid,
/// k = ⌈(samples − 1)/([`MAX_STORED_SAMPLES`] − 1)⌉ (a day: every 2.4 s), together with the first
/// sample at or after each set-point change (t_on, t_off) and the last sample — at most
/// [`MAX_STORED_SAMPLES`] + 2 samples. A day-long run then writes megabytes, not hundreds of
/// them, and its figures stay readable; its key figures are those of the full grid.
fn stored(series: Series, spec: &ScenarioSpec) -> Series {
    let n = series.t.len();
    if n <= MAX_STORED_SAMPLES {
        return series;
    }
    let k = (n - 1).div_ceil(MAX_STORED_SAMPLES - 1);
    let first_from = |t: f64| series.t.iter().position(|&s| s >= t - 1e-9);
    let events: Vec<usize> = [Some(spec.t_on), spec.t_off]
        .into_iter()
        .flatten()
        .filter_map(first_from)
        .collect();
    let keep: Vec<usize> = (0..n)
        .filter(|&i| i % k == 0 || i == n - 1 || events.contains(&i))
        .collect();
    series.pick(&keep)
}

/// The uniform 0.1 s output grid from 0, ending exactly at `t_end` (appended if `t_end` is off
/// the grid).
fn output_grid(t_end: f64) -> Vec<f64> {
    let steps = (t_end / OUTPUT_DT + 1e-9).floor() as usize;
    let mut grid: Vec<f64> = (0..=steps).map(|k| k as f64 * OUTPUT_DT).collect();
    if grid.last().is_some_and(|&t| t_end - t > 1e-9) {
        grid.push(t_end);
    }
    grid
}

/// The steady state at a window's final set points (MODEL.md §4.5 settling target): the scenario's
/// mode (engine speed n_ref0 = n(0) in mode N, ship speed V_set = V_s(0) in mode V), assist law and
/// P_ref = P_s(0), at bleed fraction `beta` (with `blower`, the blower point at flow set point
/// `beta`, §7.2), solved by the steady solver (the same equations).
fn final_steady(
    ship: &Ship,
    spec: &ScenarioSpec,
    base: &SteadyPoint,
    beta: f64,
    blower: bool,
) -> Option<f64> {
    let mode = match spec.mode {
        ControlMode::EngineSpeed => Mode::EngineSpeed(base.n_e),
        ControlMode::ShipSpeed => Mode::ShipSpeed(base.V_s),
    };
    if blower {
        return solve_blower_point(ship, mode, beta, base)
            .ok()
            .map(|b| b.point.P_s);
    }
    let req = PointRequest {
        mode,
        beta,
        law: spec.law,
    };
    solve_point(ship, &req, Some(base.P_s), Some(&base.engine_state))
        .ok()
        .map(|p| p.P_s)
}
