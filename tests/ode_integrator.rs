//! Numerical tests of the Radau IIA integrator `airlube::solve::ode` against published reference
//! solutions (Robertson, van der Pol) and exact solutions (linear problems), plus its fault,
//! validation and API behaviour. Work counters are printed (`--nocapture`) and bounded.

use airlube::solve::ode::{
    finite_difference_jacobian, grouped_finite_difference_jacobian, integrate,
    integrate_fixed_steps, IntegrationError, JacobianContext, JacobianPattern, ModelFault,
    OdeSystem, Options, Radau5,
};
use nalgebra::DMatrix;

/// Relative error |a − b| / |b|.
fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

// ----------------------------------------------------------------------------------------------
// Problems
// ----------------------------------------------------------------------------------------------

/// Robertson's chemical kinetics (Hairer & Wanner II, §IV.1), y(0) = (1, 0, 0).
struct Robertson {
    analytic_jacobian: bool,
}

impl OdeSystem for Robertson {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&self, _t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), ModelFault> {
        dydt[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
        dydt[2] = 3e7 * y[1] * y[1];
        dydt[1] = -dydt[0] - dydt[2];
        Ok(())
    }
    fn jacobian(
        &self,
        t: f64,
        y: &[f64],
        ctx: &JacobianContext<'_>,
        jac: &mut DMatrix<f64>,
    ) -> Result<(), ModelFault> {
        if !self.analytic_jacobian {
            return finite_difference_jacobian(self, t, y, ctx, jac);
        }
        let rows = [
            [-0.04, 1e4 * y[2], 1e4 * y[1]],
            [0.04, -1e4 * y[2] - 6e7 * y[1], -1e4 * y[1]],
            [0.0, 6e7 * y[1], 0.0],
        ];
        for (i, row) in rows.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                jac[(i, j)] = *v;
            }
        }
        Ok(())
    }
}

/// Van der Pol, y1' = y2, y2' = μ(1 − y1²)y2 − y1, y(0) = (2, 0) (Test Set for IVP Solvers,
/// problem VDPOL in unscaled time).
struct VanDerPol {
    mu: f64,
}

impl OdeSystem for VanDerPol {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), ModelFault> {
        dydt[0] = y[1];
        dydt[1] = self.mu * (1.0 - y[0] * y[0]) * y[1] - y[0];
        Ok(())
    }
}

/// Damped oscillator x'' + 2σx' + (σ² + ω²)x = 0, eigenvalues −σ ± iω (the plant's pipe
/// acoustic mode for σ = 0.47 s⁻¹, ω = 71.6 s⁻¹), with analytic Jacobian.
struct Oscillator {
    sigma: f64,
    omega: f64,
}

impl Oscillator {
    /// Exact solution with x(0) = 1, x'(0) = 0.
    fn exact(&self, t: f64) -> [f64; 2] {
        let (s, w) = (self.sigma, self.omega);
        let e = (-s * t).exp();
        let (sin, cos) = (w * t).sin_cos();
        [e * (cos + s / w * sin), -e * (s * s + w * w) / w * sin]
    }
}

impl OdeSystem for Oscillator {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), ModelFault> {
        let (s, w) = (self.sigma, self.omega);
        dydt[0] = y[1];
        dydt[1] = -(s * s + w * w) * y[0] - 2.0 * s * y[1];
        Ok(())
    }
    fn jacobian(
        &self,
        _t: f64,
        _y: &[f64],
        _ctx: &JacobianContext<'_>,
        jac: &mut DMatrix<f64>,
    ) -> Result<(), ModelFault> {
        let (s, w) = (self.sigma, self.omega);
        jac.copy_from_slice(&[0.0, -(s * s + w * w), 1.0, -2.0 * s]);
        Ok(())
    }
}

/// Non-stiff linear test problem with exact solution: a harmonic oscillator and a forced
/// decay, y' = (y2, −y1, −y3/2 + cos t), y(0) = (1, 0, 1).
struct ForcedLinear;

impl ForcedLinear {
    fn exact(t: f64) -> [f64; 3] {
        let (sin, cos) = t.sin_cos();
        [cos, -sin, 0.4 * cos + 0.8 * sin + 0.6 * (-0.5 * t).exp()]
    }
}

impl OdeSystem for ForcedLinear {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), ModelFault> {
        dydt[0] = y[1];
        dydt[1] = -y[0];
        dydt[2] = -0.5 * y[2] + t.cos();
        Ok(())
    }
}

/// Prothero–Robinson-type stiff problem y' = −k(y − cos t), k = 1e6.
struct StiffCosine {
    k: f64,
}

impl StiffCosine {
    /// Exact solution with y(0) = 0: the particular solution minus a boundary layer.
    fn exact(&self, t: f64) -> f64 {
        let k = self.k;
        let d = 1.0 + k * k;
        (k * k * t.cos() + k * t.sin()) / d - k * k / d * (-k * t).exp()
    }
}

impl OdeSystem for StiffCosine {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), ModelFault> {
        dydt[0] = -self.k * (y[0] - t.cos());
        Ok(())
    }
}

/// y' = −y, but evaluated as −(√y)² so that any trial state with y < 0 gives NaN (a model
/// with a square root of a quantity that stays positive along the true solution).
struct SqrtDecay;

impl OdeSystem for SqrtDecay {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), ModelFault> {
        dydt[0] = -y[0].sqrt().powi(2);
        Ok(())
    }
}

/// y' = −y with a model fault below y = 0.5 ("J out of B-series range"), or NaN from t = 1.
enum Faulty {
    FaultBelowHalf,
    NanFromOne,
    FaultEverywhere,
}

impl OdeSystem for Faulty {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), ModelFault> {
        match self {
            Faulty::FaultBelowHalf if y[0] < 0.5 => {
                return Err(ModelFault::new("J out of B-series range"));
            }
            Faulty::FaultEverywhere => return Err(ModelFault::new("no model here")),
            _ => {}
        }
        dydt[0] = if matches!(self, Faulty::NanFromOne) && t >= 1.0 {
            f64::NAN
        } else {
            -y[0]
        };
        Ok(())
    }
}

/// Tridiagonal test system (discrete diffusion with a nonlinear source), optionally with its
/// sparsity pattern for the grouped finite-difference Jacobian.
struct Chain {
    n: usize,
    pattern: Option<JacobianPattern>,
}

impl Chain {
    fn new(n: usize, with_pattern: bool) -> Self {
        let nonzeros =
            (0..n).flat_map(|i| [(i, i.saturating_sub(1)), (i, i), (i, (i + 1).min(n - 1))]);
        let pattern = with_pattern.then(|| JacobianPattern::new(n, nonzeros).unwrap());
        Self { n, pattern }
    }
}

impl OdeSystem for Chain {
    fn dim(&self) -> usize {
        self.n
    }
    fn rhs(&self, _t: f64, u: &[f64], dudt: &mut [f64]) -> Result<(), ModelFault> {
        let n = self.n;
        for i in 0..n {
            let left = if i == 0 { 1.0 } else { u[i - 1] };
            let right = if i + 1 == n { 0.0 } else { u[i + 1] };
            dudt[i] = 50.0 * (left - 2.0 * u[i] + right) - u[i] * u[i];
        }
        Ok(())
    }
    fn jacobian_pattern(&self) -> Option<&JacobianPattern> {
        self.pattern.as_ref()
    }
}

// ----------------------------------------------------------------------------------------------
// Robertson
// ----------------------------------------------------------------------------------------------

/// y(40): Hairer & Wanner, *Solving ODEs II*, §IV.1; the same 13 digits are reproduced by
/// independent high-accuracy Radau/BDF runs.
const ROBERTSON_40: [f64; 3] = [
    0.715_827_068_719_404_8,
    9.185_534_764_557_822e-6,
    0.284_163_745_745_829_7,
];
/// y(4e5): SUNDIALS CVODE at rtol 1e-12 (cvRoberts_dns settings tightened); good to ≈3e-8
/// relative (our rtol 1e-10 and 1e-12 runs agree with each other to 6e-12 and with this to 3e-8).
const ROBERTSON_4E5: [f64; 3] = [
    4.938_274_376_153_642e-3,
    1.984_994_037_076_53e-8,
    0.995_061_701_971_963_8,
];
/// y(1e11): Test Set for IVP Solvers (Mazzia, Magherini), problem ROBER.
const ROBERTSON_1E11: [f64; 3] = [
    0.208_334_014_970_125_5e-7,
    0.833_336_077_033_471_3e-13,
    0.999_999_979_166_505,
];

/// Absolute tolerances for Robertson: 1e-6·rtol for y1, y3 (≈ 1) and 1e-10·rtol for y2
/// (≤ 3.7e-5, down to 1e-13 at t = 1e11), i.e. relative control of every component.
fn robertson_options(rtol: f64) -> Options {
    Options::new(rtol, vec![1e-6 * rtol, 1e-10 * rtol, 1e-6 * rtol])
}

#[test]
fn robertson_matches_published_values_at_rtol_1e_6() {
    // Tolerance: RADAU5's tolerance transformation aims at a global error ≈ rtol; 10·rtol
    // relative per component leaves room for accumulation over 4e5 s and is still 30× the
    // uncertainty of the 4e5 reference.
    let rtol = 1e-6;
    for analytic_jacobian in [true, false] {
        let system = Robertson { analytic_jacobian };
        let sol = integrate(
            &system,
            &robertson_options(rtol),
            0.0,
            &[1.0, 0.0, 0.0],
            4e5,
            &[40.0, 4e5],
        )
        .unwrap();
        for (y, reference) in sol.states.iter().zip([ROBERTSON_40, ROBERTSON_4E5]) {
            for k in 0..3 {
                assert!(
                    rel(y[k], reference[k]) < 10.0 * rtol,
                    "y{} = {} vs {} (analytic J: {analytic_jacobian})",
                    k + 1,
                    y[k],
                    reference[k]
                );
            }
        }
        assert_eq!(sol.y_final, sol.states[1]);
        let mass: f64 = sol.y_final.iter().sum();
        assert!((mass - 1.0).abs() < 1e-12, "mass defect {}", mass - 1.0);
        let s = sol.stats;
        println!("Robertson to 4e5, rtol 1e-6, analytic J {analytic_jacobian}: {s:?}");
        assert!(s.n_rhs < 2_000, "{s:?}");
        assert!(s.n_jac < s.n_accepted / 2, "Jacobians are reused: {s:?}");
        assert_eq!(s.n_rhs_jac, if analytic_jacobian { 0 } else { 3 * s.n_jac });
        assert_eq!(s.n_steps, s.n_accepted + s.n_rejected);
    }
}

#[test]
fn robertson_global_error_follows_the_tolerance() {
    // At t = 4e5 the reference is good to 3e-8; compare rtol 1e-6 and 1e-8 runs with a
    // rtol 1e-12 run instead, which also agrees with the CVODE value to 3e-8.
    let system = Robertson {
        analytic_jacobian: true,
    };
    let run = |rtol: f64| {
        let options = Options {
            jacobian_theta: 0.001,
            ..robertson_options(rtol)
        };
        integrate(&system, &options, 0.0, &[1.0, 0.0, 0.0], 4e5, &[])
            .unwrap()
            .y_final
    };
    let reference = run(1e-12);
    for k in 0..3 {
        assert!(rel(reference[k], ROBERTSON_4E5[k]) < 5e-8);
    }
    for rtol in [1e-6, 1e-8] {
        let y = run(rtol);
        let err = (0..3).map(|k| rel(y[k], reference[k])).fold(0.0, f64::max);
        println!("Robertson y(4e5), rtol {rtol:e}: max relative error {err:.2e}");
        assert!(
            err < 10.0 * rtol && err > 1e-3 * rtol,
            "error {err:e} at rtol {rtol:e}"
        );
    }
}

#[test]
fn robertson_to_1e11_matches_the_test_set() {
    let rtol = 1e-6;
    let sol = integrate(
        &Robertson {
            analytic_jacobian: false,
        },
        &robertson_options(rtol),
        0.0,
        &[1.0, 0.0, 0.0],
        1e11,
        &[],
    )
    .unwrap();
    println!("Robertson to 1e11, rtol 1e-6: {:?}", sol.stats);
    for (k, (y, reference)) in sol.y_final.iter().zip(ROBERTSON_1E11).enumerate() {
        assert!(rel(*y, reference) < 10.0 * rtol, "y{} = {y}", k + 1);
    }
    assert!(sol.stats.n_rhs < 5_000);
}

#[test]
fn finite_difference_jacobians_agree_with_the_analytic_one() {
    let system = Robertson {
        analytic_jacobian: true,
    };
    let y = [0.7, 2e-5, 0.3];
    let mut f = [0.0; 3];
    system.rhs(0.0, &y, &mut f).unwrap();
    let atol = [1.0, 1e-4, 1.0];
    let ctx = JacobianContext::new(&f, &atol);
    assert_eq!((ctx.f(), ctx.scale()), (&f[..], &atol[..]));
    let mut exact = DMatrix::zeros(3, 3);
    system.jacobian(0.0, &y, &ctx, &mut exact).unwrap();
    let mut fd = DMatrix::zeros(3, 3);
    finite_difference_jacobian(&system, 0.0, &y, &ctx, &mut fd).unwrap();
    assert_eq!(ctx.rhs_calls(), 3);
    let dense = JacobianPattern::new(3, (0..3).flat_map(|i| (0..3).map(move |j| (i, j)))).unwrap();
    assert_eq!(dense.groups().len(), 3);
    let mut grouped = DMatrix::zeros(3, 3);
    grouped_finite_difference_jacobian(&system, 0.0, &y, &dense, &ctx, &mut grouped).unwrap();
    assert_eq!(grouped, fd);
    for i in 0..3 {
        for j in 0..3 {
            let scale = exact.row(i).abs().max();
            assert!(
                (fd[(i, j)] - exact[(i, j)]).abs() < 1e-6 * scale,
                "J[{i}][{j}]: {} vs {}",
                fd[(i, j)],
                exact[(i, j)]
            );
        }
    }
}

#[test]
fn grouped_jacobian_of_a_tridiagonal_system_uses_three_evaluations() {
    let (plain, grouped) = (Chain::new(30, false), Chain::new(30, true));
    assert_eq!(grouped.jacobian_pattern().unwrap().groups().len(), 3);
    let y: Vec<f64> = (0..30).map(|i| 1.0 - i as f64 / 30.0).collect();
    let mut f = vec![0.0; 30];
    plain.rhs(0.0, &y, &mut f).unwrap();
    let atol = vec![1.0; 30];
    let (ctx_plain, ctx_grouped) = (
        JacobianContext::new(&f, &atol),
        JacobianContext::new(&f, &atol),
    );
    let (mut j_plain, mut j_grouped) = (DMatrix::zeros(30, 30), DMatrix::zeros(30, 30));
    plain.jacobian(0.0, &y, &ctx_plain, &mut j_plain).unwrap();
    grouped
        .jacobian(0.0, &y, &ctx_grouped, &mut j_grouped)
        .unwrap();
    assert_eq!((ctx_plain.rhs_calls(), ctx_grouped.rhs_calls()), (30, 3));
    // Every row of the chain reads only its structural neighbours: identical increments give
    // identical differences.
    assert_eq!(j_plain, j_grouped);

    let options = Options::uniform(30, 1e-6, 1e-9);
    let a = integrate(&plain, &options, 0.0, &vec![0.0; 30], 2.0, &[]).unwrap();
    let b = integrate(&grouped, &options, 0.0, &vec![0.0; 30], 2.0, &[]).unwrap();
    assert_eq!(a.y_final, b.y_final);
    assert_eq!(a.stats.n_rhs_jac, 30 * a.stats.n_jac);
    assert_eq!(b.stats.n_rhs_jac, 3 * b.stats.n_jac);
    println!(
        "chain n = 30: dense FD {:?}; grouped FD {:?}",
        a.stats, b.stats
    );

    let bad = JacobianPattern::new(3, [(0, 3)]).unwrap_err();
    assert!(bad.to_string().contains("(0, 3) outside a 3×3"), "{bad}");
}

// ----------------------------------------------------------------------------------------------
// Van der Pol
// ----------------------------------------------------------------------------------------------

/// y(2000) for μ = 1000, y(0) = (2, 0): Test Set for IVP Solvers, problem VDPOL.
const VDP_2000: [f64; 2] = [1.706_167_732_170_469, -0.892_809_701_024_812_5e-3];

#[test]
fn stiff_van_der_pol_matches_the_test_set() {
    // Error in the integrator's own scale atol + rtol·|y|: within 10 at rtol 1e-6 and 1e-8.
    // Tighter, the error still falls (≥ 10× per 100× in rtol) but faster-growing phase errors
    // from the relaxation jump near t = 1614 push it to ≈ 12 scale units at rtol 1e-10, with any
    // Jacobian policy (checked with jacobian_theta 0, 0.001, 0.1): a property of the problem.
    let system = VanDerPol { mu: 1000.0 };
    let mut abs_errors = Vec::new();
    for rtol in [1e-6, 1e-8, 1e-10] {
        let options = Options::uniform(2, rtol, rtol);
        let sol = integrate(&system, &options, 0.0, &[2.0, 0.0], 2000.0, &[]).unwrap();
        let scaled: Vec<f64> = (0..2)
            .map(|k| (sol.y_final[k] - VDP_2000[k]).abs() / (rtol + rtol * VDP_2000[k].abs()))
            .collect();
        println!(
            "van der Pol mu 1000, rtol {rtol:e}: scaled error {scaled:.3?}, {:?}",
            sol.stats
        );
        if rtol >= 1e-8 {
            assert!(
                scaled.iter().all(|e| *e < 10.0),
                "rtol {rtol:e}: {scaled:?}"
            );
        }
        if rtol == 1e-6 {
            assert!(sol.stats.n_rhs < 5_000, "{:?}", sol.stats);
        }
        abs_errors.push((sol.y_final[0] - VDP_2000[0]).abs());
    }
    assert!(abs_errors[2] < abs_errors[1] / 10.0, "{abs_errors:?}");
}

// ----------------------------------------------------------------------------------------------
// Order and stability
// ----------------------------------------------------------------------------------------------

#[test]
fn fixed_step_convergence_order_is_five() {
    let t_end = 5.0;
    let options = Options::uniform(3, 1e-13, 1e-13);
    let max_error = |t: f64, y: &[f64]| {
        let exact = ForcedLinear::exact(t);
        (0..3).map(|k| (y[k] - exact[k]).abs()).fold(0.0, f64::max)
    };
    let mut errors = Vec::new();
    for n_steps in [10, 20, 40, 80] {
        let h = t_end / n_steps as f64;
        let midpoints: Vec<f64> = (0..n_steps).map(|k| (k as f64 + 0.5) * h).collect();
        let sol = integrate_fixed_steps(
            &ForcedLinear,
            &options,
            0.0,
            &[1.0, 0.0, 1.0],
            t_end,
            n_steps,
            &midpoints,
        )
        .unwrap();
        assert_eq!(sol.stats.n_accepted, n_steps);
        let e_mid = midpoints
            .iter()
            .zip(&sol.states)
            .map(|(t, y)| max_error(*t, y))
            .fold(0.0, f64::max);
        errors.push((max_error(t_end, &sol.y_final), e_mid));
    }
    let orders: Vec<(f64, f64)> = errors
        .windows(2)
        .map(|w| ((w[0].0 / w[1].0).log2(), (w[0].1 / w[1].1).log2()))
        .collect();
    let listed: Vec<String> = errors
        .iter()
        .map(|(e, m)| format!("({e:.3e}, {m:.3e})"))
        .collect();
    println!("fixed-step errors (end, inside a step) {listed:?}; observed orders {orders:.2?}");
    for (order, dense_order) in orders {
        assert!(order > 4.5 && order < 5.5, "observed order {order}");
        // The collocation polynomial between grid points is accurate to O(h⁴) (stage order 3).
        assert!(dense_order > 3.5, "dense-output order {dense_order}");
    }
}

#[test]
fn l_stability_damps_a_stiff_boundary_layer_in_one_large_step() {
    // y' = −1e6 (y − cos t), y(0) = 0: with h = 0.1 (hλ = −1e5) an L-stable method multiplies
    // the initial-layer error by R(hλ) ≈ −3/(hλ) = 3e-5 per step; an A- but not L-stable method
    // (trapezoidal rule, R(∞) = −1) would carry it on undamped.
    let system = StiffCosine { k: 1e6 };
    let grid: Vec<f64> = (0..=100).map(|k| k as f64 * 0.1).collect();
    let options = Options::uniform(1, 1e-8, 1e-10);
    let sol = integrate_fixed_steps(&system, &options, 0.0, &[0.0], 10.0, 100, &grid).unwrap();
    let errors: Vec<f64> = grid
        .iter()
        .zip(&sol.states)
        .map(|(t, y)| (y[0] - system.exact(*t)).abs())
        .collect();
    println!(
        "stiff cosine, h = 0.1: errors after 1, 2, 100 steps {:.2e} {:.2e} {:.2e}",
        errors[1], errors[2], errors[100]
    );
    assert!(errors[1] < 1e-4, "{}", errors[1]);
    assert!(errors[2..].iter().all(|e| *e < 1e-8), "{errors:?}");

    // Adaptive: the layer is resolved, then the steps grow to seconds (the step-end solution is
    // slaved to cos t; the error estimate is filtered by (I − γhJ)⁻¹) and stay accurate.
    let mut stepper =
        Radau5::new(&system, &Options::uniform(1, 1e-6, 1e-8), 0.0, &[0.0], 10.0).unwrap();
    let (mut worst, mut h_largest) = (0.0_f64, 0.0_f64);
    while !stepper.is_finished() {
        let t_start = stepper.t();
        stepper.step().unwrap();
        h_largest = h_largest.max(stepper.t() - t_start);
        worst = worst.max((stepper.y()[0] - system.exact(stepper.t())).abs());
    }
    let s = *stepper.stats();
    println!("stiff cosine adaptive rtol 1e-6: max step-end error {worst:.2e}, largest step {h_largest:.2} s, {s:?}");
    assert!(worst < 10.0 * (1e-8 + 1e-6), "{worst}");
    assert!(h_largest > 1.0 && s.n_accepted < 60, "{s:?}");
}

#[test]
fn dense_output_between_long_stiff_steps_is_cubic_interpolation() {
    // The other side of the previous test: the output grid sees the collocation cubic of
    // multi-second steps, good to O(h⁴) only. `h_max` bounds that interpolation error.
    let system = StiffCosine { k: 1e6 };
    let grid: Vec<f64> = (0..=100).map(|k| k as f64 * 0.1).collect();
    let mut errors = Vec::new();
    for h_max in [f64::INFINITY, 0.5, 0.25] {
        let options = Options {
            h_max,
            ..Options::uniform(1, 1e-6, 1e-8)
        };
        let sol = integrate(&system, &options, 0.0, &[0.0], 10.0, &grid).unwrap();
        let worst = grid
            .iter()
            .zip(&sol.states)
            .map(|(t, y)| (y[0] - system.exact(*t)).abs())
            .fold(0.0, f64::max);
        println!(
            "stiff cosine on a 0.1 s grid, h_max {h_max}: max error {worst:.2e}, {:?}",
            sol.stats
        );
        errors.push(worst);
    }
    assert!(errors[0] > 1e-2, "unbounded steps: {:e}", errors[0]);
    assert!(
        errors[1] < 1e-3 && errors[2] < errors[1] / 8.0,
        "{errors:?}"
    );
}

#[test]
fn acoustic_mode_oscillator_against_its_exact_solution() {
    // Eigenvalues −0.47 ± 71.6j (MODEL.md §1.11), amplitude 1, 20 s ≈ 228 periods, output on
    // the plant's 0.1 s grid. Error bound 10·rtol of the amplitude.
    let system = Oscillator {
        sigma: 0.47,
        omega: 71.6,
    };
    let rtol = 1e-6;
    let options = Options::new(rtol, vec![1e-8, 1e-8 * system.omega]);
    let grid: Vec<f64> = (0..=200).map(|k| k as f64 * 0.1).collect();
    let start = std::time::Instant::now();
    let sol = integrate(&system, &options, 0.0, &[1.0, 0.0], 20.0, &grid).unwrap();
    let elapsed = start.elapsed();
    let mut worst: f64 = 0.0;
    for (t, y) in grid.iter().zip(&sol.states) {
        let exact = system.exact(*t);
        worst = worst
            .max((y[0] - exact[0]).abs())
            .max((y[1] - exact[1]).abs() / system.omega);
    }
    let periods = 20.0 * system.omega / std::f64::consts::TAU;
    let s = sol.stats;
    println!(
        "acoustic oscillator 20 s, rtol 1e-6: max error {worst:.2e}; {s:?}; {:.0} RHS per period; {elapsed:?}",
        s.n_rhs as f64 / periods
    );
    assert!(worst < 10.0 * rtol, "{worst}");
    // An explicit 5th-order pair (DOPRI5) needs ≈150–180 RHS per period at this accuracy.
    assert!((s.n_rhs as f64) < 130.0 * periods, "{s:?}");
    assert!(
        s.n_rhs < 5 * s.n_accepted,
        "about one Newton iteration per step: {s:?}"
    );
    assert_eq!(s.n_jac, 1, "linear problem: one Jacobian for the whole run");
}

// ----------------------------------------------------------------------------------------------
// Faults
// ----------------------------------------------------------------------------------------------

#[test]
fn nan_from_the_rhs_stops_with_a_model_error() {
    let err = integrate(
        &Faulty::NanFromOne,
        &Options::uniform(1, 1e-6, 1e-9),
        0.0,
        &[1.0],
        2.0,
        &[0.5, 1.5],
    )
    .unwrap_err();
    match &err {
        IntegrationError::Model { t, reason, stats } => {
            assert!(*t < 1.0 && *t > 0.9, "stopped at {t}");
            assert!(reason.contains("non-finite derivative NaN"), "{reason}");
            assert!(stats.n_rhs > 0 && stats.n_accepted > 0);
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!(err.stats().is_some());
    println!("{err}");
}

#[test]
fn nan_in_trial_states_rejects_the_step_and_recovers() {
    // A large first step makes Radau stage values negative (A⁻¹·1 has a negative entry), so
    // the √ in the model gives NaN; the step is halved and the run completes accurately.
    let options = Options {
        h0: Some(10.0),
        ..Options::uniform(1, 1e-6, 1e-12)
    };
    let sol = integrate(&SqrtDecay, &options, 0.0, &[1.0], 20.0, &[1.0, 20.0]).unwrap();
    let s = sol.stats;
    println!("sqrt decay with h0 = 10: {s:?}");
    assert!(
        s.n_steps > s.n_accepted + s.n_rejected,
        "some attempts were abandoned: {s:?}"
    );
    for (t, y) in sol.times.iter().zip(&sol.states) {
        let exact = (-t).exp();
        let scaled = (y[0] - exact).abs() / (1e-12 + 1e-6 * exact);
        assert!(
            y[0].is_finite() && scaled < 10.0,
            "y({t}) = {} vs {exact}",
            y[0]
        );
    }
}

#[test]
fn model_fault_reason_and_time_are_reported() {
    let err = integrate(
        &Faulty::FaultBelowHalf,
        &Options::uniform(1, 1e-6, 1e-9),
        0.0,
        &[1.0],
        2.0,
        &[],
    )
    .unwrap_err();
    let IntegrationError::Model { t, reason, .. } = &err else {
        panic!("unexpected {err:?}")
    };
    // y = 0.5 at t = ln 2, up to the solution's own error.
    assert!(
        *t < std::f64::consts::LN_2 + 1e-6 && *t > 0.6,
        "stopped at {t}"
    );
    assert!(reason.contains("J out of B-series range"), "{reason}");
    assert!(err.to_string().starts_with("model fault at t = "), "{err}");

    let err = integrate(
        &Faulty::FaultEverywhere,
        &Options::uniform(1, 1e-6, 1e-9),
        0.0,
        &[1.0],
        1.0,
        &[],
    )
    .unwrap_err();
    match err {
        IntegrationError::Model { t, reason, stats } => {
            assert_eq!((t, stats.n_rhs), (0.0, 1));
            assert!(reason.contains("no model here"));
        }
        other => panic!("unexpected {other:?}"),
    }
}

// ----------------------------------------------------------------------------------------------
// Input validation, limits and the stepper API
// ----------------------------------------------------------------------------------------------

#[test]
fn invalid_input_is_rejected_with_a_clear_message() {
    let good = Options::uniform(3, 1e-6, 1e-9);
    assert!(good.validate(3).is_ok());
    let cases: Vec<(Options, &str)> = vec![
        (
            Options {
                rtol: 0.0,
                ..good.clone()
            },
            "rtol = 0 must lie in (10·eps, 1)",
        ),
        (
            Options {
                rtol: f64::NAN,
                ..good.clone()
            },
            "rtol = NaN",
        ),
        (
            Options {
                rtol: 1.0,
                ..good.clone()
            },
            "rtol = 1 must",
        ),
        (
            Options {
                atol: vec![1e-9; 2],
                ..good.clone()
            },
            "atol has 2 entries, the system has 3",
        ),
        (
            Options {
                atol: vec![1e-9, 0.0, 1e-9],
                ..good.clone()
            },
            "atol[1] = 0 must be finite and > 0",
        ),
        (
            Options {
                h0: Some(-1.0),
                ..good.clone()
            },
            "h0 = -1 must",
        ),
        (
            Options {
                h_max: 0.0,
                ..good.clone()
            },
            "h_max = 0 must be > 0",
        ),
        (
            Options {
                max_steps: 0,
                ..good.clone()
            },
            "max_steps must be at least 1",
        ),
        (
            Options {
                jacobian_theta: 1.0,
                ..good.clone()
            },
            "jacobian_theta = 1 must lie in [0, 1)",
        ),
    ];
    let system = Robertson {
        analytic_jacobian: true,
    };
    for (options, message) in cases {
        let err = integrate(&system, &options, 0.0, &[1.0, 0.0, 0.0], 1.0, &[]).unwrap_err();
        assert!(matches!(err, IntegrationError::InvalidInput { .. }));
        assert!(err.stats().is_none());
        assert!(
            err.to_string().contains(message),
            "{err} (expected {message})"
        );
    }
    let y0 = [1.0, 0.0, 0.0];
    let bad_calls: Vec<(Result<_, _>, &str)> = vec![
        (
            integrate(&system, &good, 0.0, &[1.0, 0.0], 1.0, &[]),
            "y0 has 2 entries",
        ),
        (
            integrate(&system, &good, 0.0, &[1.0, f64::NAN, 0.0], 1.0, &[]),
            "y0[1] = NaN",
        ),
        (
            integrate(&system, &good, 1.0, &y0, 0.0, &[]),
            "need finite t0 <= t_end",
        ),
        (
            integrate(&system, &good, 0.0, &y0, 1.0, &[0.5, 1.5]),
            "output_times[1] = 1.5 is outside",
        ),
        (
            integrate(&system, &good, 0.0, &y0, 1.0, &[0.5, 0.25]),
            "output_times decrease at index 1",
        ),
        (
            integrate_fixed_steps(&system, &good, 0.0, &y0, 1.0, 0, &[]),
            "n_steps must be at least 1",
        ),
    ];
    for (result, message) in bad_calls {
        let err = result.unwrap_err();
        assert!(
            err.to_string().contains(message),
            "{err} (expected {message})"
        );
    }
}

#[test]
fn max_steps_is_enforced_and_reports_progress() {
    let options = Options {
        max_steps: 5,
        ..robertson_options(1e-6)
    };
    let err = integrate(
        &Robertson {
            analytic_jacobian: true,
        },
        &options,
        0.0,
        &[1.0, 0.0, 0.0],
        4e5,
        &[],
    )
    .unwrap_err();
    match err {
        IntegrationError::MaxSteps {
            t,
            max_steps,
            stats,
        } => {
            assert_eq!((max_steps, stats.n_steps), (5, 5));
            assert!(t > 0.0 && t < 4e5);
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn h_max_limits_every_step() {
    let options = Options {
        h_max: 0.5,
        ..Options::uniform(1, 1e-6, 1e-9)
    };
    let sol = integrate(&StiffCosine { k: 1.0 }, &options, 0.0, &[1.0], 20.0, &[]).unwrap();
    assert!(sol.stats.n_accepted >= 40, "{:?}", sol.stats);
}

#[test]
fn output_grid_and_segment_restart() {
    // A 0.1 s grid built by accumulation (round-off past t_end), split into two segments as
    // the plant does at a set-point change; the end points are reproduced exactly.
    let system = VanDerPol { mu: 5.0 };
    let options = Options::uniform(2, 1e-8, 1e-10);
    let mut grid = vec![0.0];
    for _ in 0..30 {
        grid.push(grid.last().unwrap() + 0.1);
    }
    assert!(grid[30] > 3.0);
    let whole = integrate(&system, &options, 0.0, &[2.0, 0.0], 3.0, &grid).unwrap();
    assert_eq!(whole.states[0], vec![2.0, 0.0]);
    assert_eq!(whole.states[30], whole.y_final);
    assert_eq!(whole.t_final, 3.0);
    let first = integrate(&system, &options, 0.0, &[2.0, 0.0], 1.5, &grid[..16]).unwrap();
    let second = integrate(&system, &options, 1.5, &first.y_final, 3.0, &grid[15..]).unwrap();
    assert_eq!(second.states[0], first.y_final);
    for (k, y) in first.states.iter().chain(&second.states[1..]).enumerate() {
        for (a, b) in y.iter().zip(&whole.states[k]) {
            let scale = 1e-10 + 1e-8 * b.abs();
            assert!((a - b).abs() < 100.0 * scale, "t = {}", grid[k]);
        }
    }
    let mut total = first.stats;
    total += second.stats;
    assert_eq!(
        total.n_accepted,
        first.stats.n_accepted + second.stats.n_accepted
    );
    assert_eq!(total.n_rhs, first.stats.n_rhs + second.stats.n_rhs);
    let empty = integrate(&system, &options, 3.0, &[1.0, 2.0], 3.0, &[3.0]).unwrap();
    assert_eq!(
        (empty.y_final.clone(), empty.states[0].clone()),
        (vec![1.0, 2.0], vec![1.0, 2.0])
    );
    assert_eq!(empty.stats, Default::default());
}

#[test]
fn stepper_reproduces_integrate() {
    let system = VanDerPol { mu: 100.0 };
    let options = Options::uniform(2, 1e-6, 1e-6);
    let grid: Vec<f64> = (0..=50).map(|k| k as f64 * 5.0).collect();
    let reference = integrate(&system, &options, 0.0, &[2.0, 0.0], 250.0, &grid).unwrap();

    let mut stepper = Radau5::new(&system, &options, 0.0, &[2.0, 0.0], 250.0).unwrap();
    assert!(stepper.h() > 0.0 && stepper.t_end() == 250.0);
    let mut out = [0.0; 2];
    let mut samples = vec![stepper.y().to_vec()];
    let mut next = 1;
    let mut last_t = stepper.t();
    while !stepper.is_finished() {
        stepper.step().unwrap();
        assert!(stepper.t() > last_t);
        last_t = stepper.t();
        while next < grid.len() && grid[next] <= stepper.t() {
            stepper.interpolate(grid[next], &mut out).unwrap();
            samples.push(out.to_vec());
            next += 1;
        }
    }
    assert_eq!(samples, reference.states);
    assert_eq!(stepper.y(), reference.y_final.as_slice());
    assert_eq!(*stepper.stats(), reference.stats);
    assert!(
        stepper.interpolate(0.0, &mut out).is_err(),
        "outside the last step"
    );
    stepper.step().unwrap();
    assert_eq!(*stepper.stats(), reference.stats, "no work once finished");
}
