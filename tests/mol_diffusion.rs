//! The source paper's method-of-lines example (its eqs. (4)–(5)), integrated with
//! `airlube::solve::ode` and compared with the analytic solution of the PDE.
//!
//! Eq. (4): ∂u/∂t − α ∂²u/∂x² = 0 on 0 ≤ x ≤ l, 0 ≤ t ≤ T.
//! Eq. (5): du_i/dt = α/Δx² (u_{i−1} − 2u_i + u_{i+1}), u_i(0) = 0, i = 2..N−1, with the end
//! values u_1 = u_1(t), u_N = u_N(t) given and Δx = l/(N − 1).
//!
//! The paper leaves the boundary functions open. Its zero initial state is completed here by
//! the classical "suddenly heated face" (Carslaw & Jaeger §3.4): u_1(t) = U for t > 0,
//! u_N(t) = 0, whose solution is
//!     u(x, t) = U(1 − x/l) − (2U/π) Σ_{n≥1} sin(nπx/l) exp(−α n²π² t/l²) / n.
//! The second test uses the standard single-mode case u(x, 0) = sin(πx/l) with zero ends,
//! u = exp(−απ²t/l²) sin(πx/l), for which the semi-discrete solution is also known exactly, so
//! the integrator's own error can be separated from the spatial discretisation error.
//!
//! Numbers: a steel wall, α = 1.2e-5 m²/s, l = 0.05 m, U = 100 K; compared at T = 0.1 l²/α
//! (≈ 20.8 s), when the transient is well developed.

use airlube::solve::ode::{integrate, JacobianPattern, ModelFault, OdeSystem, Options};

const ALPHA: f64 = 1.2e-5;
const L: f64 = 0.05;
const U: f64 = 100.0;

/// Eq. (5): the interior node values u_2..u_{N−1} are the states; the end values come from
/// the boundary functions.
struct HeatMol {
    /// Number of nodes N (the paper's notation), states N − 2.
    nodes: usize,
    left: fn(f64) -> f64,
    right: fn(f64) -> f64,
    pattern: JacobianPattern,
}

impl HeatMol {
    fn new(nodes: usize, left: fn(f64) -> f64, right: fn(f64) -> f64) -> Self {
        let n = nodes - 2;
        let nonzeros =
            (0..n).flat_map(|i| [(i, i.saturating_sub(1)), (i, i), (i, (i + 1).min(n - 1))]);
        Self {
            nodes,
            left,
            right,
            pattern: JacobianPattern::new(n, nonzeros).expect("tridiagonal pattern"),
        }
    }

    fn dx(&self) -> f64 {
        L / (self.nodes - 1) as f64
    }

    /// x_i of interior node i = 2..N−1 (state index i − 2).
    fn x(&self, state: usize) -> f64 {
        (state + 1) as f64 * self.dx()
    }
}

impl OdeSystem for HeatMol {
    fn dim(&self) -> usize {
        self.nodes - 2
    }
    fn rhs(&self, t: f64, u: &[f64], dudt: &mut [f64]) -> Result<(), ModelFault> {
        let n = self.dim();
        let k = ALPHA / (self.dx() * self.dx());
        for i in 0..n {
            let west = if i == 0 { (self.left)(t) } else { u[i - 1] };
            let east = if i + 1 == n {
                (self.right)(t)
            } else {
                u[i + 1]
            };
            dudt[i] = k * (west - 2.0 * u[i] + east);
        }
        Ok(())
    }
    fn jacobian_pattern(&self) -> Option<&JacobianPattern> {
        Some(&self.pattern)
    }
}

fn step_face(_t: f64) -> f64 {
    U
}

fn zero(_t: f64) -> f64 {
    0.0
}

/// Analytic solution of the suddenly-heated-face problem (series converged far below 1e-15
/// at t = T: the n-th term carries exp(−0.987 n²)).
fn heated_face(x: f64, t: f64) -> f64 {
    let series: f64 = (1..=60)
        .map(|n| {
            let k = n as f64 * std::f64::consts::PI / L;
            (k * x).sin() * (-ALPHA * k * k * t).exp() / n as f64
        })
        .sum();
    U * (1.0 - x / L) - 2.0 * U / std::f64::consts::PI * series
}

fn final_time() -> f64 {
    0.1 * L * L / ALPHA
}

/// Tolerances tight enough that the time integration error stays ≥ 1000× below the spatial
/// error on the finest grid (checked in `single_mode_...`).
fn tight_options(dim: usize) -> Options {
    Options::uniform(dim, 1e-10, 1e-10 * U)
}

fn observed_orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

#[test]
fn paper_example_converges_at_second_order_in_dx() {
    let t_end = final_time();
    let mut errors = Vec::new();
    for nodes in [11, 21, 41, 81] {
        let system = HeatMol::new(nodes, step_face, zero);
        let n = system.dim();
        let sol = integrate(&system, &tight_options(n), 0.0, &vec![0.0; n], t_end, &[]).unwrap();
        let err = (0..n)
            .map(|i| (sol.y_final[i] - heated_face(system.x(i), t_end)).abs())
            .fold(0.0, f64::max);
        println!(
            "heated face, N = {nodes}: max nodal error {err:.4e} K; {:?}",
            sol.stats
        );
        // Tridiagonal pattern: every finite-difference Jacobian costs three RHS evaluations.
        assert_eq!(sol.stats.n_rhs_jac, 3 * sol.stats.n_jac);
        errors.push(err);
    }
    let orders = observed_orders(&errors);
    println!("observed orders {orders:.3?}");
    for p in orders {
        assert!((1.9..=2.1).contains(&p), "observed order {p}");
    }
}

#[test]
fn single_mode_converges_at_second_order_and_the_integrator_error_is_negligible() {
    let t_end = final_time();
    let pi = std::f64::consts::PI;
    let mut spatial = Vec::new();
    for nodes in [11, 21, 41, 81] {
        let system = HeatMol::new(nodes, zero, zero);
        let n = system.dim();
        let u0: Vec<f64> = (0..n).map(|i| U * (pi * system.x(i) / L).sin()).collect();
        let sol = integrate(&system, &tight_options(n), 0.0, &u0, t_end, &[]).unwrap();
        // Exact solutions: the PDE's and the semi-discrete system's (sin(πx_i/l) is an
        // eigenvector of the centred second difference).
        let decay_pde = (-ALPHA * pi * pi / (L * L) * t_end).exp();
        let dx = system.dx();
        let lambda_h = 4.0 * ALPHA / (dx * dx) * (pi * dx / (2.0 * L)).sin().powi(2);
        let decay_mol = (-lambda_h * t_end).exp();
        let (mut e_space, mut e_time) = (0.0_f64, 0.0_f64);
        for i in 0..n {
            let mode = U * (pi * system.x(i) / L).sin();
            e_space = e_space.max((sol.y_final[i] - mode * decay_pde).abs());
            e_time = e_time.max((sol.y_final[i] - mode * decay_mol).abs());
        }
        println!(
            "single mode, N = {nodes}: error vs PDE {e_space:.4e} K, vs semi-discrete {e_time:.2e} K; {:?}",
            sol.stats
        );
        assert!(
            e_time < 1e-3 * e_space,
            "integrator error {e_time:e} vs spatial {e_space:e}"
        );
        spatial.push(e_space);
    }
    let orders = observed_orders(&spatial);
    println!("observed orders {orders:.3?}");
    for p in orders {
        assert!((1.9..=2.1).contains(&p), "observed order {p}");
    }
}
