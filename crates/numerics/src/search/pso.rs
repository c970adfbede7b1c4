//! Particle swarm phase (see [`super::particle_swarm`]): argmin's `ParticleSwarm` on the unit box,
//! driven by a seeded `StdRng`, one objective batch per generation.

use std::borrow::Borrow;
use std::sync::{Mutex, PoisonError};

use argmin::core::{CostFunction, Executor, SendAlias, SyncAlias};
use argmin::solver::particleswarm::ParticleSwarm;
use rand::rngs::StdRng;
use rand::SeedableRng;

use super::{Objective, PsoSettings, Recorder, SearchError, INFEASIBLE_COST};

const PHASE: &str = "pso";

/// argmin cost `−f(x)` (or [`INFEASIBLE_COST`]) of a swarm, evaluated through the recorder.
///
/// argmin's swarm asks for the costs of a whole generation with one `bulk_cost` call; this
/// overrides argmin's default (one `cost` call per particle, on rayon threads) so that the
/// generation is sent to the objective as one batch, in particle order, from the calling thread.
/// The shared state sits behind mutexes only because argmin's `rayon` feature requires the cost
/// function to be `Sync`; nothing here runs concurrently.
///
/// An infeasible design is a cost, never an error. Only a broken objective contract is an error:
/// it is stored in `failure` and returned to argmin as an error, which stops the run (argmin's
/// swarm propagates it with `?`); the caller reports the stored [`SearchError`].
struct SwarmCost<'c, 'r, 'a, O: ?Sized> {
    recorder: &'c Mutex<&'r mut Recorder<'a, O>>,
    failure: &'c Mutex<Option<SearchError>>,
}

impl<O: Objective + ?Sized> SwarmCost<'_, '_, '_, O> {
    /// Costs of `positions`, one recorder batch.
    fn costs(&self, positions: Vec<Vec<f64>>) -> Result<Vec<f64>, argmin::core::Error> {
        let mut failure = self.failure.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some(e) = failure.as_ref() {
            return Err(argmin::core::Error::msg(e.to_string()));
        }
        let mut recorder = self.recorder.lock().unwrap_or_else(PoisonError::into_inner);
        match recorder.evaluate(&positions, PHASE) {
            Ok(values) => Ok(values
                .into_iter()
                .map(|v| v.map_or(INFEASIBLE_COST, |f| -f))
                .collect()),
            Err(e) => {
                let message = e.to_string();
                *failure = Some(e);
                Err(argmin::core::Error::msg(message))
            }
        }
    }
}

/// A point of the unit box for an argmin position: argmin clamps every position to the bounds
/// (its elementwise max/min also send a NaN to a bound), so this is the identity on what it sends;
/// it keeps the box invariant local to this module whatever the backend does.
fn to_box(position: &[f64]) -> Vec<f64> {
    position
        .iter()
        .map(|v| if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) })
        .collect()
}

impl<O: Objective + ?Sized> CostFunction for SwarmCost<'_, '_, '_, O> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Self::Param) -> Result<Self::Output, argmin::core::Error> {
        Ok(self.costs(vec![to_box(x)])?[0])
    }

    fn bulk_cost<P>(&self, params: &[P]) -> Result<Vec<Self::Output>, argmin::core::Error>
    where
        P: Borrow<Self::Param> + SyncAlias,
        Self::Output: SendAlias,
        Self: SyncAlias,
    {
        self.costs(params.iter().map(|x| to_box(x.borrow())).collect())
    }

    fn parallelize(&self) -> bool {
        false
    }
}

/// Runs the swarm, recording every evaluation in `recorder`; `start`, if given, is evaluated
/// first as a batch of its own.
pub(super) fn run<O: Objective + ?Sized>(
    recorder: &mut Recorder<'_, O>,
    settings: &PsoSettings,
    start: Option<&[f64]>,
) -> Result<(), SearchError> {
    if let Some(x) = start {
        recorder.evaluate(&[x.to_vec()], PHASE)?;
    }
    let d = recorder.dim;
    let solver = ParticleSwarm::new((vec![0.0; d], vec![1.0; d]), settings.particles)
        .with_rng_generator(StdRng::seed_from_u64(settings.seed));
    let max_iters = u64::try_from(settings.iterations).unwrap_or(u64::MAX);
    let recorder = Mutex::new(recorder);
    let failure = Mutex::new(None);
    let cost = SwarmCost {
        recorder: &recorder,
        failure: &failure,
    };
    // The best point is tracked by the recorder, not read from argmin's state.
    let outcome = Executor::new(cost, solver)
        .configure(|state| state.max_iters(max_iters))
        .timer(false)
        .run()
        .map(|_| ())
        .map_err(|e| SearchError::Backend(e.to_string()));
    match failure.into_inner().unwrap_or_else(PoisonError::into_inner) {
        Some(e) => Err(e),
        None => outcome,
    }
}
