//! Turbocharger assist: the assist laws (droop, astatic) and the electrical supply from the
//! auxiliary gensets, MODEL.md §1.9.4 and §1.10.

use std::fmt;
use std::str::FromStr;

use crate::params::Assist;

/// How the turbocharger assist power is commanded (§1.9.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum AssistLaw {
    /// No assist: W_as = 0.
    None,
    /// Proportional (droop) law W_as = K_d (P_ref − P_s): a scavenge-pressure deficit W_as/K_d.
    Droop,
    /// Astatic PI law: the integral holds P_s = P_ref at steady state.
    Astatic,
}

impl AssistLaw {
    /// The name used in study files, the CLI and outputs.
    pub fn name(self) -> &'static str {
        match self {
            AssistLaw::None => "none",
            AssistLaw::Droop => "droop",
            AssistLaw::Astatic => "astatic",
        }
    }
}

impl fmt::Display for AssistLaw {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for AssistLaw {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "none" => Ok(AssistLaw::None),
            "droop" => Ok(AssistLaw::Droop),
            "astatic" => Ok(AssistLaw::Astatic),
            other => Err(format!(
                "unknown assist law `{other}` (allowed: none, droop, astatic)"
            )),
        }
    }
}

/// Unclipped droop command W_u = K_d (P_ref − P_s) \[W\] (§1.9.4).
pub fn droop_command(assist: &Assist, p_ref: f64, p_s: f64) -> f64 {
    assist.k_d * (p_ref - p_s)
}

/// Slope dW_u/dP_s = −K_d of the droop command [W/Pa] (§1.9.4).
pub fn droop_command_slope(assist: &Assist) -> f64 {
    -assist.k_d
}

/// Electrical power drawn by the assist motor W_el = W_as/η_el \[W\] (§1.10).
pub fn electrical_power(assist: &Assist, w_as: f64) -> f64 {
    w_as / assist.eta_el
}

/// Genset fuel flow G_gen = SFOC_gen W_el [kg/s] (§1.10); only positive assist draws fuel.
pub fn genset_fuel(assist: &Assist, w_as: f64) -> f64 {
    assist.sfoc_gen * electrical_power(assist, w_as.max(0.0))
}
