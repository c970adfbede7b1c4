//! Control blocks and the plant's four control loops, MODEL.md §1.9 (the paper's Fig. 9: a classical
//! PID governor, a proportional governor, a PI governor in state-space form, dead band and hard
//! limiters).
//!
//! Every block is **stateless** (Modelica style): it is a small `Copy` struct of parameters whose
//! methods take the block's current states and its input and return the output together with the
//! time derivatives of those states. The states themselves live in the plant's state vector
//! (§1.11: I_n, I_V, I_v, u_v, I_a). The steady-state solve (§1.12) sets the returned derivatives to
//! zero and the transient integrator integrates them: the same functions serve both, so an integral
//! state forces its error to zero at steady state with no extra code.
//!
//! All controllers clamp their output and use back-calculation anti-windup with time constant T_aw
//! (§1.9): u = clip(u_u, lo, hi), dI/dt = K_i e + (u − u_u)/T_aw. T_aw = ∞ switches anti-windup off.

use crate::model::assist::{droop_command, AssistLaw};
use crate::params::{AirDistribution, Assist, Controllers, Engine, Environment};

/// `clip(x, lo, hi) = min(max(x, lo), hi)` (MODEL.md §0.1). If `lo > hi` the result is `hi`,
/// exactly as the definition says. A NaN input is returned unchanged, so a NaN in the state vector
/// is never hidden behind a limit.
pub fn clip(x: f64, lo: f64, hi: f64) -> f64 {
    if x.is_nan() {
        x
    } else {
        x.max(lo).min(hi)
    }
}

/// Hard limiter (saturation) of Fig. 9: y = clip(u, lo, hi) (§0.1, §1.9). No states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HardLimiter {
    /// Lower limit of the output.
    pub lo: f64,
    /// Upper limit of the output (≥ `lo`).
    pub hi: f64,
}

impl HardLimiter {
    /// The limited output clip(u, lo, hi).
    pub fn output(self, u: f64) -> f64 {
        clip(u, self.lo, self.hi)
    }
}

/// Dead band (dead zone) of Fig. 9. `width` is the **total** width of the band: the output is zero
/// for |u| ≤ width/2 and the input shifted towards zero by width/2 outside, y = u − sign(u) width/2,
/// so the characteristic is continuous with unit slope outside the band. No states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeadBand {
    /// Total width of the band (≥ 0), in the units of the input; the band is [−width/2, +width/2].
    pub width: f64,
}

impl DeadBand {
    /// The output: 0 inside ±width/2, u ∓ width/2 outside.
    pub fn output(self, u: f64) -> f64 {
        let half = 0.5 * self.width;
        if u > half {
            u - half
        } else if u < -half {
            u + half
        } else {
            0.0
        }
    }
}

/// First-order lag y = x, dx/dt = (u − x)/τ (the valve actuator of §1.9.2). One state x.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstOrderLag {
    /// Time constant τ \[s\] (> 0).
    pub tau: f64,
}

impl FirstOrderLag {
    /// Time derivative of the state, dx/dt = (u − x)/τ; the output is the state itself.
    pub fn derivative(self, state: f64, input: f64) -> f64 {
        (input - state) / self.tau
    }
}

/// Output clamping with back-calculation anti-windup, the part shared by every controller of §1.9.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BackCalculation {
    /// Lower output limit.
    pub lo: f64,
    /// Upper output limit.
    pub hi: f64,
    /// Anti-windup time constant T_aw (> 0; `f64::INFINITY` disables the feedback). The feedback is
    /// (u − u_u)/T_aw, so T_aw carries the integral's units: \[s\] when the integral is in output units.
    pub t_aw: f64,
}

/// Result of [`BackCalculation::apply`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Saturation {
    /// Clamped output u = clip(u_u, lo, hi).
    pub u: f64,
    /// Anti-windup feedback (u − u_u)/T_aw, to be added to the integrator rate.
    pub feedback: f64,
}

impl BackCalculation {
    /// Clamp the unclamped output u_u and return the anti-windup feedback (§1.9).
    pub fn apply(self, u_unclamped: f64) -> Saturation {
        let u = clip(u_unclamped, self.lo, self.hi);
        Saturation {
            u,
            feedback: (u - u_unclamped) / self.t_aw,
        }
    }
}

/// Proportional (droop) law of Fig. 9: y = clip(gain · e, lo, hi) (§1.9.4, droop). No states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProportionalLaw {
    /// Proportional gain.
    pub gain: f64,
    /// Lower output limit.
    pub lo: f64,
    /// Upper output limit.
    pub hi: f64,
}

impl ProportionalLaw {
    /// The limited output clip(gain · e, lo, hi).
    pub fn output(self, error: f64) -> f64 {
        HardLimiter {
            lo: self.lo,
            hi: self.hi,
        }
        .output(self.gain * error)
    }
}

/// The two states of a [`Pid`]: the integral I and the derivative filter state x_f.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PidState {
    /// Integral state I (in output units).
    pub integral: f64,
    /// Derivative filter state x_f (in measurement units); unused when `kd = 0`.
    pub filter: f64,
}

/// Output of a [`Pid`] evaluation: the control signal and the derivatives of the two states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidOutput {
    /// Clamped output u = clip(u_u, lo, hi).
    pub u: f64,
    /// Unclamped output u_u = kp e + I − kd x_d.
    pub u_unclamped: f64,
    /// dI/dt = ki e + (u − u_u)/t_aw.
    pub d_integral: f64,
    /// dx_f/dt = (y − x_f)/τ_d; exactly 0 when `kd = 0` (the filter is then not needed).
    pub d_filter: f64,
}

/// Classical PID governor of Fig. 9 with output clamping and back-calculation anti-windup (§1.9,
/// §1.9.1). The derivative acts on the measurement y through a first-order filter:
/// dx_f/dt = (y − x_f)/τ_d, x_d = (y − x_f)/τ_d; u_u = kp e + I − kd x_d; u = clip(u_u, lo, hi);
/// dI/dt = ki e + (u − u_u)/t_aw. With `kd = 0` the derivative path is skipped entirely (τ_d and
/// x_f are not used).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pid {
    /// Proportional gain kp.
    pub kp: f64,
    /// Integral gain ki [1/s].
    pub ki: f64,
    /// Derivative gain kd \[s\]; 0 gives a PI.
    pub kd: f64,
    /// Derivative filter time constant τ_d \[s\] (> 0 when `kd ≠ 0`).
    pub tau_d: f64,
    /// Lower output limit.
    pub lo: f64,
    /// Upper output limit.
    pub hi: f64,
    /// Anti-windup time constant t_aw \[s\] (> 0; `f64::INFINITY` disables anti-windup).
    pub t_aw: f64,
}

impl Pid {
    /// Evaluate the PID for control error `error`, measurement `measurement` (the input of the
    /// derivative path) and current states `state`.
    pub fn output(self, error: f64, measurement: f64, state: PidState) -> PidOutput {
        // x_d = (y − x_f)/τ_d is both the filtered derivative and dx_f/dt.
        let x_d = if self.kd == 0.0 {
            0.0
        } else {
            (measurement - state.filter) / self.tau_d
        };
        let u_unclamped = self.kp * error + state.integral - self.kd * x_d;
        let sat = BackCalculation {
            lo: self.lo,
            hi: self.hi,
            t_aw: self.t_aw,
        }
        .apply(u_unclamped);
        PidOutput {
            u: sat.u,
            u_unclamped,
            d_integral: self.ki * error + sat.feedback,
            d_filter: x_d,
        }
    }
}

/// Output of a [`PiStateSpace`] evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PiOutput {
    /// Clamped output y = clip(kp e + x, lo, hi).
    pub u: f64,
    /// Unclamped output kp e + x.
    pub u_unclamped: f64,
    /// State derivative x' = ki e + (y − y_u)/t_aw.
    pub d_state: f64,
}

/// Proportional-integral governor in state-space form (Fig. 9; §1.9.2, §1.9.4):
/// x' = ki e + (y − y_u)/t_aw, y_u = kp e + x, y = clip(y_u, lo, hi). It is the [`Pid`] with
/// `kd = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PiStateSpace {
    /// Proportional gain kp.
    pub kp: f64,
    /// Integral gain ki [1/s].
    pub ki: f64,
    /// Lower output limit.
    pub lo: f64,
    /// Upper output limit.
    pub hi: f64,
    /// Anti-windup time constant t_aw \[s\] (> 0; `f64::INFINITY` disables anti-windup).
    pub t_aw: f64,
}

impl PiStateSpace {
    /// Evaluate the PI for control error `error` and integrator state `state`.
    pub fn output(self, error: f64, state: f64) -> PiOutput {
        let pid = Pid {
            kp: self.kp,
            ki: self.ki,
            kd: 0.0,
            tau_d: f64::INFINITY,
            lo: self.lo,
            hi: self.hi,
            t_aw: self.t_aw,
        };
        let out = pid.output(
            error,
            0.0,
            PidState {
                integral: state,
                filter: 0.0,
            },
        );
        PiOutput {
            u: out.u,
            u_unclamped: out.u_unclamped,
            d_state: out.d_integral,
        }
    }
}

/// Scavenge pressure at MCR used by the scavenge-air fuel limiter, P_s,MCR = 3.608e5 Pa (§1.9.1).
pub const SCAVENGE_LIMITER_P_S_MCR: f64 = 3.608e5;

/// Fuel index the limiter allows at ambient scavenge pressure (§1.9.1).
const SCAVENGE_LIMITER_F_MIN: f64 = 0.3;

/// Slope of the limiter's fuel index over the relative scavenge boost (§1.9.1).
const SCAVENGE_LIMITER_SLOPE: f64 = 0.8;

/// Scavenge-air fuel limit F_scav = clip(0.3 + 0.8 (P_s − P_a)/(P_s,MCR − P_a), 0.3, F_max)
/// (§1.9.1), P_s and P_a in Pa.
pub fn scavenge_fuel_limit(engine: &Engine, p_s: f64, p_a: f64) -> f64 {
    clip(
        SCAVENGE_LIMITER_F_MIN
            + SCAVENGE_LIMITER_SLOPE * (p_s - p_a) / (SCAVENGE_LIMITER_P_S_MCR - p_a),
        SCAVENGE_LIMITER_F_MIN,
        engine.f_max,
    )
}

/// Engine speed governor (§1.9.1), a [`Pid`] on the per-unit speed error.
///
/// e_n = (n_ref − n)/n_MCR, F_u = K_pn e_n + I_n − K_dn x_d (derivative on the measurement n/n_MCR,
/// filter τ_d), F_p = clip(F_u, 0, F_max). With `ctrl.scavenge_limiter` on, F_p = min(F_p, F_scav)
/// ([`scavenge_fuel_limit`], using `p_s` and `env.p_a`). As MODEL.md writes it, the back-calculation
/// uses F_p **after** the limiter: dI_n/dt = K_in e_n + (F_p − F_u)/T_aw. Since
/// 0 ≤ F_scav ≤ F_max (for F_max ≥ 0), min(clip(F_u, 0, F_max), F_scav) = clip(F_u, 0, F_scav): the
/// limiter just lowers the upper limit of the same PID, and its anti-windup acts on it too.
///
/// Returns `u` = F_p, `u_unclamped` = F_u, `d_integral` = dI_n/dt, `d_filter` = dx_f/dt (0 when
/// K_dn = 0; the reference state vector of §1.11 has no x_f).
pub fn governor(
    ctrl: &Controllers,
    engine: &Engine,
    env: &Environment,
    n_ref: f64,
    n: f64,
    p_s: f64,
    state: PidState,
) -> PidOutput {
    let hi = if ctrl.scavenge_limiter {
        scavenge_fuel_limit(engine, p_s, env.p_a)
    } else {
        engine.f_max
    };
    let pid = Pid {
        kp: ctrl.k_pn,
        ki: ctrl.k_in,
        kd: ctrl.k_dn,
        tau_d: ctrl.tau_d,
        lo: 0.0,
        hi,
        t_aw: ctrl.t_aw,
    };
    pid.output((n_ref - n) / engine.n_mcr, n / engine.n_mcr, state)
}

/// Output of the bypass-valve loop [`valve_loop`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValveOutput {
    /// Clamped valve command u_c = clip(u_u, 0, 1) [-].
    pub u_command: f64,
    /// dI_v/dt = K_iv e_g + (u_c − u_u)/T_aw [1/s].
    pub d_integral: f64,
    /// Actuator lag du_v/dt = (u_c − u_v)/τ_v [1/s].
    pub d_u_v: f64,
}

/// Bypass-valve PI on the ALS air flow with actuator lag (§1.9.2), a [`PiStateSpace`] followed by a
/// [`FirstOrderLag`]: e_g = (G_set − G_bp)/G_nom, u_u = K_pv e_g + I_v, u_c = clip(u_u, 0, 1),
/// dI_v/dt = K_iv e_g + (u_c − u_u)/T_aw, du_v/dt = (u_c − u_v)/τ_v (τ_v = `air.tau_v`).
/// `g_set` = β G_nom with the ALS on, 0 off; `g_bp` the valve flow [kg/s]; `integral` = I_v,
/// `u_v` the actual valve opening (states of §1.11).
pub fn valve_loop(
    ctrl: &Controllers,
    engine: &Engine,
    air: &AirDistribution,
    g_set: f64,
    g_bp: f64,
    integral: f64,
    u_v: f64,
) -> ValveOutput {
    let pi = PiStateSpace {
        kp: ctrl.k_pv,
        ki: ctrl.k_iv,
        lo: 0.0,
        hi: 1.0,
        t_aw: ctrl.t_aw,
    };
    let out = pi.output((g_set - g_bp) / engine.g_nom, integral);
    ValveOutput {
        u_command: out.u,
        d_integral: out.d_state,
        d_u_v: FirstOrderLag { tau: air.tau_v }.derivative(u_v, out.u),
    }
}

/// Plant control mode (§1.9.3, §1.12). Defined here (not in `crate::study`) so that the model does
/// not depend on the study layer; the study code re-uses it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ControlMode {
    /// Mode "N", constant engine speed: n_ref = n_ref0, the ship-speed integral I_V is frozen.
    EngineSpeed,
    /// Mode "V", constant ship speed: the outer PI of §1.9.3 moves n_ref to hold V_set.
    ShipSpeed,
}

impl ControlMode {
    /// The name used in study files and outputs: `n` (constant engine speed) or `v` (constant ship
    /// speed).
    pub fn name(self) -> &'static str {
        match self {
            ControlMode::EngineSpeed => "n",
            ControlMode::ShipSpeed => "v",
        }
    }

    /// The label of steady points and transient outputs: `N` or `V` (MODEL.md §4.1).
    pub fn label(self) -> &'static str {
        match self {
            ControlMode::EngineSpeed => "N",
            ControlMode::ShipSpeed => "V",
        }
    }
}

/// Output of the ship-speed loop [`speed_loop`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedOutput {
    /// Engine speed reference n_ref [rev/s].
    pub n_ref: f64,
    /// dI_V/dt [1/s].
    pub d_integral: f64,
}

/// Ship-speed outer loop (§1.9.3). Mode [`ControlMode::ShipSpeed`] ("V"): e_V = (V_set − V_s)/V_set,
/// n_u = n_ref0 + n_MCR (K_pV e_V + I_V), n_ref = clip(n_u, n_min, n_max),
/// dI_V/dt = K_iV e_V + (n_ref − n_u)/(n_MCR T_aw) — a [`BackCalculation`] with time constant
/// n_MCR T_aw. Mode [`ControlMode::EngineSpeed`] ("N"): n_ref = n_ref0, dI_V/dt = 0.
/// `v_set`, `v_s` in m/s, `n_ref0` in rev/s, `integral` = I_V (per unit of n_MCR).
pub fn speed_loop(
    ctrl: &Controllers,
    engine: &Engine,
    mode: ControlMode,
    v_set: f64,
    v_s: f64,
    n_ref0: f64,
    integral: f64,
) -> SpeedOutput {
    match mode {
        ControlMode::EngineSpeed => SpeedOutput {
            n_ref: n_ref0,
            d_integral: 0.0,
        },
        ControlMode::ShipSpeed => {
            let e_v = (v_set - v_s) / v_set;
            let n_u = n_ref0 + engine.n_mcr * (ctrl.k_pvs * e_v + integral);
            let sat = BackCalculation {
                lo: ctrl.n_min,
                hi: ctrl.n_max,
                t_aw: engine.n_mcr * ctrl.t_aw,
            }
            .apply(n_u);
            SpeedOutput {
                n_ref: sat.u,
                d_integral: ctrl.k_ivs * e_v + sat.feedback,
            }
        }
    }
}

/// Output of the assist controller [`assist_controller`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AssistOutput {
    /// Assist power on the turbocharger shaft W_as = clip(W_u, 0, W_as,max) \[W\].
    pub w_as: f64,
    /// Unclamped command W_u \[W\] (the law used unclipped by the steady-state solve, §1.9.4).
    pub w_unclamped: f64,
    /// dI_a/dt [W/s]; 0 for the droop and no-assist laws.
    pub d_integral: f64,
}

/// Turbocharger assist controller (§1.9.4), e_p = P_ref − P_s \[Pa\]:
/// * [`AssistLaw::Astatic`]: a [`PiStateSpace`], W_u = K_pa e_p + I_a, W_as = clip(W_u, 0, W_as,max),
///   dI_a/dt = K_ia e_p + (W_as − W_u)/T_aw;
/// * [`AssistLaw::Droop`]: W_u = K_d e_p ([`droop_command`]), W_as = clip(W_u, 0, W_as,max),
///   dI_a/dt = 0 (the proportional governor of Fig. 9);
/// * [`AssistLaw::None`]: everything 0.
///
/// `t_aw` is the anti-windup time constant (`Controllers::t_aw`), `integral` = I_a \[W\].
pub fn assist_controller(
    law: AssistLaw,
    assist: &Assist,
    t_aw: f64,
    p_ref: f64,
    p_s: f64,
    integral: f64,
) -> AssistOutput {
    match law {
        AssistLaw::None => AssistOutput {
            w_as: 0.0,
            w_unclamped: 0.0,
            d_integral: 0.0,
        },
        AssistLaw::Droop => {
            let w_unclamped = droop_command(assist, p_ref, p_s);
            AssistOutput {
                w_as: HardLimiter {
                    lo: 0.0,
                    hi: assist.w_as_max,
                }
                .output(w_unclamped),
                w_unclamped,
                d_integral: 0.0,
            }
        }
        AssistLaw::Astatic => {
            let pi = PiStateSpace {
                kp: assist.k_pa,
                ki: assist.k_ia,
                lo: 0.0,
                hi: assist.w_as_max,
                t_aw,
            };
            let out = pi.output(p_ref - p_s, integral);
            AssistOutput {
                w_as: out.u,
                w_unclamped: out.u_unclamped,
                d_integral: out.d_state,
            }
        }
    }
}
