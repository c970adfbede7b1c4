//! Dedicated electric ALS blower (MODEL.md §7.2): a variable-speed blower draws ambient air
//! (P_a, T_a) and delivers it through the same pipe and injectors as the bleed, with no bypass
//! valve and no air taken from the engine.
//!
//! The pipe carries after-cooled ambient air, so its isothermal closed form (§1.8.5) and the
//! injector density (§1.8.2) are evaluated at T_a instead of T_s; the functions of
//! [`crate::model::pipe`] and [`crate::model::injector`] take the temperature as an argument and
//! are the same ones the bleed uses. The friction factor's Reynolds number uses μ_air of §0.3 at
//! either temperature (MODEL.md §7.2 gives no other viscosity).

use crate::model::gas::AIR;
use crate::model::injector::last_node_pressure;
use crate::model::pipe::{outlet_velocity, steady_inlet_pressure};
use crate::params::{AirDistribution, Blower, Environment};
use crate::solve::scalar::brent;

/// Where the ALS air comes from (MODEL.md §7.2, §7.3): the study's categorical design variable
/// `air_supply`, like the assist law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum AirSupply {
    /// Bleed from the scavenge receiver with turbocharger assist (MODEL.md §1–§4).
    Bleed,
    /// The dedicated electric blower alone (§7.2).
    Blower,
    /// Both on one pipe; per bin the feasible source that saves more runs (§7.3).
    Hybrid,
}

impl AirSupply {
    /// Every supply, in the order of the study's `choices` and of the comparison.
    pub const ALL: [AirSupply; 3] = [AirSupply::Bleed, AirSupply::Blower, AirSupply::Hybrid];

    /// The study-file and output name.
    pub fn name(self) -> &'static str {
        match self {
            AirSupply::Bleed => "bleed",
            AirSupply::Blower => "blower",
            AirSupply::Hybrid => "hybrid",
        }
    }

    /// The supply called `name`, if any.
    pub fn from_name(name: &str) -> Option<AirSupply> {
        AirSupply::ALL.into_iter().find(|s| s.name() == name)
    }

    /// Whether a design of this supply has the bleed valve and the assist fitted.
    pub fn has_bleed(self) -> bool {
        self != AirSupply::Blower
    }

    /// Whether a design of this supply has the blower fitted.
    pub fn has_blower(self) -> bool {
        self != AirSupply::Bleed
    }
}

impl std::fmt::Display for AirSupply {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The blower's air side at one delivered flow (§7.2): pipe outlet node, blower outlet,
/// power and outlet velocity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlowerDuty {
    /// Delivered mass flow G [kg/s].
    pub g: f64,
    /// Pipe outlet node pressure P_N = P_out + ΔP_inj(G) \[Pa\] (§1.8.2 at T_a).
    pub p_n: f64,
    /// Blower outlet (first pipe node) pressure P_bl \[Pa\] (§1.8.5 at T_a).
    pub p_bl: f64,
    /// Shaft power W_bl \[W\].
    pub w_bl: f64,
    /// Electrical power W_el = W_bl/η_bl,m \[W\].
    pub w_el: f64,
    /// Air velocity at the pipe outlet G R_a T_a/(P_N A) [m/s].
    pub u_pipe: f64,
}

/// Blower outlet pressure needed to push `g` [kg/s] through the pipe and injectors against the
/// hydrostatic back pressure `p_out` \[Pa\]: (P_N, P_bl) with P_N = P_out + ΔP_inj(G) at
/// ρ_o = P_out/(R_a T_a) and P_bl² = P_N² + f L_p R_a T_a G²/(d_p A²) (§7.2).
pub fn delivery_pressures(
    air: &AirDistribution,
    env: &Environment,
    p_out: f64,
    g: f64,
) -> (f64, f64) {
    let p_n = last_node_pressure(air, p_out, env.t_a, g);
    (p_n, steady_inlet_pressure(air, env.t_a, p_n, g))
}

/// Shaft power of the blower W_bl = G c_pa T_a [(P_bl/P_a)^((k_a−1)/k_a) − 1]/η_bl \[W\] (§7.2).
pub fn shaft_power(blower: &Blower, env: &Environment, g: f64, p_bl: f64) -> f64 {
    let ratio = (p_bl / env.p_a).max(1.0);
    g * AIR.cp() * env.t_a * (ratio.powf((AIR.k - 1.0) / AIR.k) - 1.0) / blower.eta_is
}

/// The blower's duty at delivered flow `g` [kg/s] (§7.2).
pub fn duty(
    blower: &Blower,
    air: &AirDistribution,
    env: &Environment,
    p_out: f64,
    g: f64,
) -> BlowerDuty {
    let (p_n, p_bl) = delivery_pressures(air, env, p_out, g);
    let w_bl = shaft_power(blower, env, g, p_bl);
    BlowerDuty {
        g,
        p_n,
        p_bl,
        w_bl,
        w_el: w_bl / blower.eta_motor,
        u_pipe: outlet_velocity(air, env.t_a, p_n, g),
    }
}

/// Relative tolerance of the flow at which a saturated blower's shaft power meets its rating.
const SATURATION_RTOL: f64 = 1e-13;

/// The flow the blower delivers for the set point `g_set` [kg/s] and its rating
/// W_bl,max = `blower.rating` \[W\] (§7.2): `g_set` when W_bl(g_set) ≤ W_bl,max, else the largest
/// G with W_bl(G) = W_bl,max (W_bl rises strictly with G, so the root in (0, g_set) is unique).
/// Returns the duty and whether the rating binds (`blower_saturated`). A zero rating delivers
/// no air.
pub fn delivered(
    blower: &Blower,
    air: &AirDistribution,
    env: &Environment,
    p_out: f64,
    g_set: f64,
) -> (BlowerDuty, bool) {
    let at_set = duty(blower, air, env, p_out, g_set);
    if at_set.w_bl <= blower.rating {
        return (at_set, false);
    }
    if blower.rating <= 0.0 {
        return (duty(blower, air, env, p_out, 0.0), true);
    }
    let excess = |g: f64| duty(blower, air, env, p_out, g).w_bl - blower.rating;
    // W_bl(0) = 0 < W_bl,max < W_bl(g_set): the bracket always holds a sign change.
    let g = brent(excess, 0.0, g_set, SATURATION_RTOL * g_set).unwrap_or(g_set);
    (duty(blower, air, env, p_out, g), true)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::fixtures::reference_air;

    fn env() -> Environment {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/bulker60k.toml");
        crate::study::load(&path).expect("shipped study").plant.env
    }

    fn blower(rating: f64) -> Blower {
        Blower {
            rating,
            ..Blower::default()
        }
    }

    /// Hand calculation of W_bl (§7.2) at G = 2 kg/s against P_bl = 2.4 bar:
    /// c_pa = 1.4 · 287.05/0.4 = 1004.675 J/(kg K); (2.4e5/101325)^(0.4/1.4) = 1.2793768;
    /// W_bl = 2 · 1004.675 · 298.15 · 0.2793768/0.70 = 239.1017 kW.
    #[test]
    fn shaft_power_by_hand() {
        let e = env();
        let ratio: f64 = 2.4e5 / 101_325.0;
        let expo = ratio.ln() * (0.4 / 1.4);
        let hand = 2.0 * 1004.675 * 298.15 * (expo.exp() - 1.0) / 0.70;
        let w = shaft_power(&blower(1e6), &e, 2.0, 2.4e5);
        assert!((w - hand).abs() <= 1e-12 * hand, "{w} vs {hand}");
        // The same number written out, as a hand calculator gives it.
        assert!((w / 1e3 - 239.1017).abs() < 1e-4, "{w}");
    }

    /// A saturated blower's shaft power equals its rating, and below the rating the set point is
    /// delivered; a zero rating delivers nothing.
    #[test]
    fn saturation_meets_the_rating() {
        let (e, air) = (env(), reference_air());
        let p_out = 101_325.0 + 1025.0 * 9.80665 * 7.0;
        let (d, sat) = delivered(&blower(150e3), &air, &e, p_out, 0.2 * 14.44);
        assert!(sat && (d.w_bl - 150e3).abs() < 1e-6, "{d:?}");
        let (d, sat) = delivered(&blower(1e6), &air, &e, p_out, 2.0);
        assert!(!sat && d.g == 2.0);
        let (d, sat) = delivered(&blower(0.0), &air, &e, p_out, 2.0);
        assert!(sat && d.g == 0.0 && d.w_bl == 0.0);
    }
}
