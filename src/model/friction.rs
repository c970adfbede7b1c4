//! Darcy friction factor of the ALS pipe: Colebrook–White with laminar and transition branches
//! (P25 replaced by the standard law, MODEL.md §1.8.6).

use std::f64::consts::PI;

/// Reynolds number below which the flow is laminar, f = 64/Re.
pub const RE_LAMINAR: f64 = 2000.0;
/// Reynolds number above which Colebrook–White holds.
pub const RE_TURBULENT: f64 = 4000.0;

/// Colebrook–White 1/√f = −2 log10(ε/(3.7 d) + 2.51/(Re √f)), solved by Newton on x = 1/√f from
/// the Haaland estimate to 1e-12 relative (§1.8.6). `rel_roughness` = ε/d.
pub fn colebrook(re: f64, rel_roughness: f64) -> f64 {
    let a = rel_roughness / 3.7;
    let b = 2.51 / re;
    // Haaland (1983) explicit start.
    let mut x = -1.8 * ((rel_roughness / 3.7).powf(1.11) + 6.9 / re).log10();
    let ln10 = std::f64::consts::LN_10;
    for _ in 0..50 {
        let arg = a + b * x;
        let g = x + 2.0 * arg.log10();
        let dg = 1.0 + 2.0 * b / (arg * ln10);
        let step = g / dg;
        x -= step;
        if step.abs() <= 1e-12 * x.abs() {
            break;
        }
    }
    1.0 / (x * x)
}

/// Darcy friction factor f(Re, ε/d) over all regimes (§1.8.6): laminar 64/Re up to 2000, linear
/// interpolation from 0.032 to f_CW(4000) between 2000 and 4000, Colebrook–White above.
pub fn darcy_friction(re: f64, rel_roughness: f64) -> f64 {
    if re <= RE_LAMINAR {
        64.0 / re
    } else if re < RE_TURBULENT {
        0.032 + (colebrook(RE_TURBULENT, rel_roughness) - 0.032) * (re - RE_LAMINAR) / 2000.0
    } else {
        colebrook(re, rel_roughness)
    }
}

/// Pipe Reynolds number from the mass flow, Re = 4|Q|/(π d μ) (§1.8.4).
pub fn reynolds(mass_flow: f64, diameter: f64, viscosity: f64) -> f64 {
    4.0 * mass_flow.abs() / (PI * diameter * viscosity)
}

/// The friction product f(Re) Q|Q| [kg²/s²] for mass flow Q in a pipe of diameter d (§1.8.4,
/// §1.8.6). In the laminar branch it is evaluated as 16 π d μ Q, which is exact (64/Re · Q|Q|)
/// and has no division by zero at Q = 0.
pub fn friction_product(mass_flow: f64, diameter: f64, roughness: f64, viscosity: f64) -> f64 {
    let re = reynolds(mass_flow, diameter, viscosity);
    if re <= RE_LAMINAR {
        16.0 * PI * diameter * viscosity * mass_flow
    } else {
        darcy_friction(re, roughness / diameter) * mass_flow * mass_flow.abs()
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
                let got = darcy_friction(re, *e);
                assert!(((got - want) / want).abs() < 1e-6, "Re {re} e {e}: {got}");
            }
        }
    }

    /// The Newton solution satisfies Colebrook–White to rounding.
    #[test]
    fn colebrook_residual() {
        for re in [4e3, 1e5, 1e8] {
            for e in [0.0, 1e-4, 1e-2] {
                let f = colebrook(re, e);
                let r = 1.0 / f.sqrt() + 2.0 * (e / 3.7 + 2.51 / (re * f.sqrt())).log10();
                assert!(r.abs() < 1e-11);
            }
        }
    }

    /// The laminar product equals 64/Re · Q|Q| and vanishes at Q = 0; it is odd in Q.
    #[test]
    fn friction_product_laminar_and_odd() {
        let (d, mu) = (0.3, 1.93e-5);
        let q = 1e-3;
        let re = reynolds(q, d, mu);
        assert!(re < RE_LAMINAR);
        let exact = 64.0 / re * q * q;
        assert!((friction_product(q, d, 5e-5, mu) - exact).abs() < 1e-15);
        assert_eq!(friction_product(0.0, d, 5e-5, mu), 0.0);
        assert_eq!(
            friction_product(-2.0, d, 5e-5, mu),
            -friction_product(2.0, d, 5e-5, mu)
        );
    }
}
