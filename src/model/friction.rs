//! Darcy friction factor of the ALS pipe: Colebrook–White with laminar and transition branches
//! (P25 replaced by the standard law, MODEL.md §1.8.6).

use std::f64::consts::PI;

use crate::solve::scalar::newton_converged;

/// Reynolds number below which the flow is laminar, f = 64/Re.
pub const RE_LAMINAR: f64 = 2000.0;
/// Reynolds number above which Colebrook–White holds.
pub const RE_TURBULENT: f64 = 4000.0;

/// The pipe wall as Colebrook–White sees it (§1.8.6): the relative roughness ε/d and the
/// constant term (ε/(3.7 d))^1.11 of the Haaland start, computed once per pipe rather than once
/// per friction factor (a method-of-lines right-hand side evaluates one per segment).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wall {
    /// Relative roughness ε/d [-].
    pub rel_roughness: f64,
    /// (ε/(3.7 d))^1.11 [-], the roughness term of Haaland's estimate.
    haaland_term: f64,
}

impl Wall {
    /// The wall of relative roughness ε/d = `rel_roughness`.
    pub fn new(rel_roughness: f64) -> Wall {
        Wall {
            rel_roughness,
            haaland_term: (rel_roughness / 3.7).powf(1.11),
        }
    }

    /// The wall of a pipe of roughness ε \[m\] and diameter d \[m\].
    pub fn of_pipe(roughness: f64, diameter: f64) -> Wall {
        Wall::new(roughness / diameter)
    }
}

/// Colebrook–White 1/√f = −2 log10(ε/(3.7 d) + 2.51/(Re √f)), solved by Newton on x = 1/√f from
/// the Haaland estimate to 1e-12 relative (§1.8.6).
pub fn colebrook(re: f64, wall: &Wall) -> f64 {
    let a = wall.rel_roughness / 3.7;
    let b = 2.51 / re;
    // Haaland (1983) explicit start.
    let mut x = -1.8 * (wall.haaland_term + 6.9 / re).log10();
    let ln10 = std::f64::consts::LN_10;
    let mut previous = None;
    for _ in 0..50 {
        let arg = a + b * x;
        let g = x + 2.0 * arg.log10();
        let dg = 1.0 + 2.0 * b / (arg * ln10);
        let step = g / dg;
        x -= step;
        if newton_converged(step, previous, x, 1e-12) {
            break;
        }
        previous = Some(step);
    }
    1.0 / (x * x)
}

/// Darcy friction factor f(Re, ε/d) over all regimes (§1.8.6): laminar 64/Re up to 2000, linear
/// interpolation from 0.032 to f_CW(4000) between 2000 and 4000, Colebrook–White above.
pub fn darcy_friction(re: f64, wall: &Wall) -> f64 {
    if re <= RE_LAMINAR {
        64.0 / re
    } else if re < RE_TURBULENT {
        0.032 + (colebrook(RE_TURBULENT, wall) - 0.032) * (re - RE_LAMINAR) / 2000.0
    } else {
        colebrook(re, wall)
    }
}

/// Pipe Reynolds number from the mass flow, Re = 4|Q|/(π d μ) (§1.8.4).
pub fn reynolds(mass_flow: f64, diameter: f64, viscosity: f64) -> f64 {
    4.0 * mass_flow.abs() / (PI * diameter * viscosity)
}

/// The friction product f(Re) Q|Q| [kg²/s²] for mass flow Q in a pipe of diameter d (§1.8.4,
/// §1.8.6). In the laminar branch it is evaluated as 16 π d μ Q, which is exact (64/Re · Q|Q|)
/// and has no division by zero at Q = 0. `wall` is that pipe's ([`Wall::of_pipe`]).
pub fn friction_product(mass_flow: f64, diameter: f64, wall: &Wall, viscosity: f64) -> f64 {
    let re = reynolds(mass_flow, diameter, viscosity);
    if re <= RE_LAMINAR {
        16.0 * PI * diameter * viscosity * mass_flow
    } else {
        darcy_friction(re, wall) * mass_flow * mass_flow.abs()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// MODEL.md §5.2 (7 significant digits → 1e-6 relative).
    #[test]
    fn colebrook_table() {
        let eps = [0.0, 1.6667e-4, 1e-3];
        let rows: [(f64, [f64; 3]); 6] = [
            (1e3, [0.064, 0.064, 0.064]),
            (3e3, [0.03595351, 0.03603795, 0.03645519]),
            (1e4, [0.03088295, 0.03113949, 0.03238181]),
            (1e5, [0.01798977, 0.01884490, 0.02217454]),
            (1e6, [0.01164504, 0.01430655, 0.01994347]),
            (1e7, [0.008102669, 0.01335942, 0.01966705]),
        ];
        for (re, f) in rows {
            for (e, want) in eps.iter().zip(f) {
                let got = darcy_friction(re, &Wall::new(*e));
                assert!(((got - want) / want).abs() < 1e-6, "Re {re} e {e}: {got}");
            }
        }
    }

    /// The Newton solution satisfies Colebrook–White to rounding.
    #[test]
    fn colebrook_residual() {
        for re in [4e3, 1e5, 1e8] {
            for e in [0.0, 1e-4, 1e-2] {
                let f = colebrook(re, &Wall::new(e));
                let r = 1.0 / f.sqrt() + 2.0 * (e / 3.7 + 2.51 / (re * f.sqrt())).log10();
                assert!(r.abs() < 1e-11);
            }
        }
    }

    /// The laminar product equals 64/Re · Q|Q| and vanishes at Q = 0; it is odd in Q.
    #[test]
    fn friction_product_laminar_and_odd() {
        let (d, mu) = (0.3, 1.93e-5);
        let wall = Wall::of_pipe(5e-5, d);
        let q = 1e-3;
        let re = reynolds(q, d, mu);
        assert!(re < RE_LAMINAR);
        let exact = 64.0 / re * q * q;
        assert!((friction_product(q, d, &wall, mu) - exact).abs() < 1e-15);
        assert_eq!(friction_product(0.0, d, &wall, mu), 0.0);
        assert_eq!(
            friction_product(-2.0, d, &wall, mu),
            -friction_product(2.0, d, &wall, mu)
        );
    }
}
