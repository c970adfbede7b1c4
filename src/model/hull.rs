//! Hull resistance, its regression (P19) and the air-layer drag reduction (P6, P9), MODEL.md §1.4.
//! The resistance method of a condition (§1.4.1 regression, §1.4.4 Holtrop–Mennen, §1.4.5 table)
//! sets its displacement, wetted surface, friction and the resistance R_t(V) the plant uses
//! (§7.1: the P19 cubic for the regression method, the method itself for the others, with the
//! condition's sea margin).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};
use nalgebra::{DMatrix, DVector};

use crate::model::gas::AIR;
use crate::model::injector::outlet_pressure;
use crate::model::resistance::holtrop_mennen as hm;
use crate::model::resistance::{table, Breakdown, Method};
use crate::params::{AlsDrag, Environment, Hull, LoadingCondition};
use crate::units::kn_to_mps;

/// Displacement volume ∇ \[m³\]: C_b L_pp B T (§1.4.1), or the Holtrop–Mennen condition's own
/// (§1.4.4).
pub fn displacement_volume(hull: &Hull, cond: &LoadingCondition) -> f64 {
    match &cond.method {
        Method::HoltropMennen { hull: h, .. } => h.volume,
        Method::Regression | Method::Table { .. } => cond.c_b * hull.l_pp * hull.beam * cond.draft,
    }
}

/// Displacement mass Δ = ρ_w ∇ \[kg\] (P8).
pub fn displacement_mass(env: &Environment, hull: &Hull, cond: &LoadingCondition) -> f64 {
    env.rho_w * displacement_volume(hull, cond)
}

/// Surge inertia M_t = Δ (1 + m_add) \[kg\] (P8).
pub fn surge_mass(env: &Environment, hull: &Hull, cond: &LoadingCondition) -> f64 {
    displacement_mass(env, hull, cond) * (1.0 + hull.m_add)
}

/// Wetted surface S \[m²\]: Mumford's 1.7 L_pp T + ∇/T (§1.4.1), or the Holtrop–Mennen
/// condition's bare-hull S (given, or HM82 (11), §1.4.4).
pub fn wetted_surface(hull: &Hull, cond: &LoadingCondition) -> f64 {
    match &cond.method {
        Method::HoltropMennen { hull: h, .. } => h.wetted,
        Method::Regression | Method::Table { .. } => {
            1.7 * hull.l_pp * cond.draft + displacement_volume(hull, cond) / cond.draft
        }
    }
}

/// ITTC-1957 friction line C_F = 0.075/(log10 Re − 2)² with Re = V L_pp/ν_w (§1.4.1).
pub fn friction_coefficient(env: &Environment, hull: &Hull, speed: f64) -> f64 {
    let re = speed * hull.l_pp / env.nu_w;
    0.075 / (re.log10() - 2.0).powi(2)
}

/// Components of the documented resistance method at one speed (§1.4.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MethodResistance {
    /// ITTC-1957 friction coefficient C_F [-].
    pub c_f: f64,
    /// Flat-plate friction resistance of the whole hull R_F \[N\].
    pub r_f: f64,
    /// Total resistance of the method R_method \[N\] (friction with form factor, correlation,
    /// wave and wind).
    pub r_method: f64,
}

/// The resistance of the condition's method at ship speed `speed` [m/s] (> 0): §1.4.1 for the
/// regression method (the data its P19 fit is made from), R_total + R_wind of Holtrop–Mennen
/// (§1.4.4), the table's interpolant (§1.4.5, §7.1).
pub fn method_resistance(
    env: &Environment,
    hull: &Hull,
    cond: &LoadingCondition,
    speed: f64,
) -> MethodResistance {
    let b = breakdown(env, hull, cond, speed);
    MethodResistance {
        c_f: b.c_f,
        r_f: b.r_f,
        r_method: b.r_total,
    }
}

/// The components of the condition's resistance at ship speed `speed` [m/s] (> 0); terms the
/// method does not have are 0 (§1.4.1, §1.4.4, §1.4.5).
pub fn breakdown(env: &Environment, hull: &Hull, cond: &LoadingCondition, speed: f64) -> Breakdown {
    let r_wind = wind_resistance(env, hull, cond, speed);
    match &cond.method {
        Method::Regression => regression_method(env, hull, cond, speed, r_wind),
        Method::HoltropMennen { hull: h, .. } => {
            let r = hm::resistance(env, h, speed);
            Breakdown {
                c_f: r.c_f,
                one_plus_k1: r.one_plus_k1,
                r_f: r.r_f,
                r_w: r.r_w,
                r_app: r.r_app,
                r_b: r.r_b,
                r_tr: r.r_tr,
                r_a: r.r_a,
                r_wind,
                r_total: r.r_total + r_wind,
            }
        }
        Method::Table {
            speeds,
            resistances,
        } => {
            let c_f = friction_coefficient(env, hull, speed);
            Breakdown {
                c_f,
                r_f: 0.5 * env.rho_w * wetted_surface(hull, cond) * speed * speed * c_f,
                r_total: table::interpolate(speeds, resistances, speed),
                ..Breakdown::default()
            }
        }
    }
}

/// Wind resistance R_wind = ½ ρ_air,amb C_DA A_T V² \[N\] at `speed` [m/s] (§1.4.1).
pub fn wind_resistance(env: &Environment, hull: &Hull, cond: &LoadingCondition, speed: f64) -> f64 {
    0.5 * env.rho_air_amb * hull.c_da * cond.a_t * speed * speed
}

/// Calm-water resistance the plant uses at ship speed `speed` [m/s] (> 0), MODEL.md §7.1: the
/// P19 cubic for the regression method (§1.4.2); the Holtrop–Mennen terms at V, R_total + R_wind
/// (§1.4.4); the table's monotone cubic Hermite interpolant (§1.4.5). Equal to the
/// [`breakdown`]'s `r_total` for Holtrop–Mennen (from [`MIN_HM_SPEED`] up) and tables (inside
/// their rows).
pub fn calm_resistance(env: &Environment, hull: &Hull, cond: &LoadingCondition, speed: f64) -> f64 {
    match &cond.method {
        Method::Regression => regression_resistance(&cond.k, speed),
        Method::HoltropMennen { hull: h, .. } => {
            let v = speed.max(MIN_HM_SPEED);
            let r = hm::resistance(env, h, v).r_total + wind_resistance(env, hull, cond, v);
            if speed < MIN_HM_SPEED {
                r * (speed / MIN_HM_SPEED).powi(2)
            } else {
                r
            }
        }
        Method::Table {
            speeds,
            resistances,
        } => table::interpolate(speeds, resistances, speed),
    }
}

/// The particulars of the condition outside its method's statistical data (MODEL.md §7.1):
/// those of a Holtrop–Mennen hull ([`hm::outside_data`]); none for the other methods.
pub fn outside_method_data(cond: &LoadingCondition) -> Vec<hm::OutsideData> {
    match &cond.method {
        Method::HoltropMennen { hull: h, .. } => hm::outside_data(h),
        Method::Regression | Method::Table { .. } => Vec::new(),
    }
}

/// Speed below which the plant scales a Holtrop–Mennen resistance as V² from its value here
/// [m/s] (the lower end of the mode-N speed bracket, §1.12): at V → 0 the method's terms lose
/// their meaning (the Reynolds number of C_F falls below 100, Fn⁻² in the wave term grows
/// without bound). No steady point, profile bin or scenario lies below it (`min_speed_kn` ≥ 1 kn).
pub const MIN_HM_SPEED: f64 = 0.5;

/// Resistance R_t(V) of the plant in (P8), (P9), (P19) at ship speed `speed` [m/s] (> 0): the
/// calm-water resistance with the condition's sea margin, R_t = (1 + m_sea) R_calm (§7.1).
pub fn total_resistance(
    env: &Environment,
    hull: &Hull,
    cond: &LoadingCondition,
    speed: f64,
) -> f64 {
    (1.0 + cond.sea_margin) * calm_resistance(env, hull, cond, speed)
}

/// The documented method of §1.4.1: R_method(V) = ½ ρ_w S V² [(1 + k) C_F + C_A + C_W] + R_wind,
/// C_W = C_W,ref (Fn/Fn_ref)⁴.
fn regression_method(
    env: &Environment,
    hull: &Hull,
    cond: &LoadingCondition,
    speed: f64,
    r_wind: f64,
) -> Breakdown {
    let s = wetted_surface(hull, cond);
    let c_f = friction_coefficient(env, hull, speed);
    let froude = speed / (env.g * hull.l_pp).sqrt();
    let c_w = cond.c_w_ref * (froude / hull.fn_ref).powi(4);
    let dyn_pressure = 0.5 * env.rho_w * s * speed * speed;
    Breakdown {
        c_f,
        one_plus_k1: 1.0 + cond.form_k,
        r_f: dyn_pressure * c_f,
        r_w: dyn_pressure * c_w,
        r_a: dyn_pressure * hull.c_a,
        r_wind,
        r_total: dyn_pressure * ((1.0 + cond.form_k) * c_f + hull.c_a + c_w) + r_wind,
        ..Breakdown::default()
    }
}

/// Flat-plate friction of the whole hull R_F = ½ ρ_w S V² C_F \[N\] at `speed` [m/s] (> 0), C_F on
/// L_pp (§1.4.1, table) or on L_WL (Holtrop–Mennen), the friction the air layer reduces (P9).
pub fn friction_resistance(
    env: &Environment,
    hull: &Hull,
    cond: &LoadingCondition,
    speed: f64,
) -> f64 {
    let c_f = match &cond.method {
        Method::HoltropMennen { hull: h, .. } => hm::friction_coefficient(env, h, speed),
        Method::Regression | Method::Table { .. } => friction_coefficient(env, hull, speed),
    };
    let dyn_pressure = 0.5 * env.rho_w * wetted_surface(hull, cond) * speed * speed;
    dyn_pressure * c_f
}

/// Regression resistance R_t(V) = k1 V + k2 V² + k3 V³ \[N\] (P19).
pub fn regression_resistance(k: &[f64; 3], speed: f64) -> f64 {
    speed * (k[0] + speed * (k[1] + speed * k[2]))
}

/// Derivative dR_t/dV of the regression (P19) [N s/m].
pub fn regression_resistance_slope(k: &[f64; 3], speed: f64) -> f64 {
    k[0] + speed * (2.0 * k[1] + 3.0 * speed * k[2])
}

/// The speeds of the reference regression: 5.0, 5.5, …, 16.0 kn, in m/s (§1.4.2).
pub fn regression_speeds() -> Vec<f64> {
    (0..23).map(|i| kn_to_mps(5.0 + 0.5 * i as f64)).collect()
}

/// Why a resistance regression could not be fitted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    /// Fewer than three usable points, or non-finite data.
    #[error("resistance data unusable: {0}")]
    BadData(String),
    /// The QP solver did not reach a solution.
    #[error("non-negative least-squares fit failed: solver status {0}")]
    Solver(String),
}

/// Fits (P19) to resistance data by least squares with k_i ≥ 0 (§1.4.2).
///
/// Solved as the convex QP min ½‖A k − R‖² s.t. k ≥ 0 with clarabel, on columns scaled to unit norm
/// and a unit-norm right-hand side so that the interior-point tolerances are relative. Clarabel's
/// answer identifies the active set; the coefficients are then polished by an exact least-squares
/// solve (QR) on the free columns, and the KKT sign condition of the fixed ones is checked. The
/// polish makes the unconstrained case (every k_i > 0, the reference ship) reproduce the plain
/// least-squares solution to rounding, and a user's data that would give a negative coefficient
/// still yields a physical (non-negative) curve.
pub fn fit_nonnegative_cubic(speeds: &[f64], resistances: &[f64]) -> Result<[f64; 3], FitError> {
    if speeds.len() != resistances.len() || speeds.len() < 3 {
        return Err(FitError::BadData(format!(
            "{} speeds and {} resistances (need at least 3 pairs)",
            speeds.len(),
            resistances.len()
        )));
    }
    if speeds
        .iter()
        .chain(resistances)
        .any(|x| !x.is_finite() || *x < 0.0)
    {
        return Err(FitError::BadData(
            "speeds and resistances must be finite and non-negative".into(),
        ));
    }
    let m = speeds.len();
    let a = DMatrix::from_fn(m, 3, |i, j| speeds[i].powi(j as i32 + 1));
    let col_norm: Vec<f64> = (0..3).map(|j| a.column(j).norm()).collect();
    if col_norm.contains(&0.0) {
        return Err(FitError::BadData("all speeds are zero".into()));
    }
    let b = DVector::from_column_slice(resistances);
    let b_norm = b.norm().max(f64::MIN_POSITIVE);
    let a_s = DMatrix::from_fn(m, 3, |i, j| a[(i, j)] / col_norm[j]);
    let b_s = &b / b_norm;
    let p = a_s.transpose() * &a_s;
    let q: Vec<f64> = (-(a_s.transpose() * &b_s)).iter().copied().collect();
    // Upper triangle of P, as clarabel expects.
    let p_rows: Vec<[f64; 3]> = (0..3)
        .map(|i| [0, 1, 2].map(|j| if j >= i { p[(i, j)] } else { 0.0 }))
        .collect();
    let p_csc = CscMatrix::from(&[p_rows[0], p_rows[1], p_rows[2]]);
    let a_csc = CscMatrix::from(&[[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]]);
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-12)
        .tol_gap_rel(1e-12)
        .tol_feas(1e-12)
        .build()
        .map_err(|e| FitError::Solver(format!("{e:?}")))?;
    let cones = [NonnegativeConeT(3)];
    let mut solver = DefaultSolver::new(&p_csc, &q, &a_csc, &[0.0; 3], &cones, settings)
        .map_err(|e| FitError::Solver(format!("{e:?}")))?;
    solver.solve();
    let status = solver.solution.status;
    if !matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved) {
        return Err(FitError::Solver(format!("{status:?}")));
    }
    let z_ipm: Vec<f64> = solver.solution.x.clone();
    let z = polish_active_set(&a_s, &b_s, &z_ipm).unwrap_or(z_ipm);
    Ok([0, 1, 2].map(|j| (z[j].max(0.0)) * b_norm / col_norm[j]))
}

/// Exact least squares on the columns the interior-point solution leaves free (z_j > 1e-7 on the
/// unit-scaled problem); `None` if the result breaks feasibility or the KKT sign condition.
fn polish_active_set(a: &DMatrix<f64>, b: &DVector<f64>, z_ipm: &[f64]) -> Option<Vec<f64>> {
    let free: Vec<usize> = (0..3).filter(|&j| z_ipm[j] > 1e-7).collect();
    let mut z = vec![0.0; 3];
    if !free.is_empty() {
        let sub = DMatrix::from_fn(a.nrows(), free.len(), |i, k| a[(i, free[k])]);
        // QR of the rectangular block (not the normal equations, which square the condition).
        let qr = sub.qr();
        let qtb = qr.q().transpose() * b;
        let zf = qr.r().solve_upper_triangular(&qtb)?;
        for (k, &j) in free.iter().enumerate() {
            if zf[k] < 0.0 {
                return None;
            }
            z[j] = zf[k];
        }
    }
    let zv = DVector::from_column_slice(&z);
    let grad = a.transpose() * (a * &zv - b);
    let kkt_ok = (0..3)
        .filter(|j| !free.contains(j))
        .all(|j| grad[j] >= -1e-9);
    kkt_ok.then_some(z)
}

/// Speeds spanning the range a condition's method covers [m/s]: those of [`regression_speeds`]
/// (§1.4.2, where the P19 fit is made); 23 evenly spaced speeds over `min_speed_kn`–
/// `max_speed_kn` of a Holtrop–Mennen condition; a table's own speeds. The plausibility checks
/// of MODEL.md §4.6 run over them.
pub fn range_speeds(cond: &LoadingCondition) -> Vec<f64> {
    match &cond.method {
        Method::Regression => regression_speeds(),
        Method::HoltropMennen {
            speed_range: [lo, hi],
            ..
        } => (0..23).map(|i| lo + (hi - lo) * i as f64 / 22.0).collect(),
        Method::Table { speeds, .. } => speeds.clone(),
    }
}

/// Lowest and highest speed of [`range_speeds`] [m/s]: the speeds a profile bin, a scenario and a
/// steady point of the condition may have (§1.4.2 for the regression, the study's stated range
/// for Holtrop–Mennen, the table's first and last row, §7.1).
pub fn speed_range(cond: &LoadingCondition) -> (f64, f64) {
    let speeds = range_speeds(cond);
    (
        speeds.iter().copied().fold(f64::INFINITY, f64::min),
        speeds.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    )
}

/// The P19 coefficients of one condition: for the regression method, (P19) fitted to the
/// §1.4.1 method at the speeds of [`regression_speeds`] (§1.4.2). Holtrop–Mennen and tables have
/// no cubic (the plant uses the method itself, §7.1): zeros.
pub fn fit_condition(
    env: &Environment,
    hull: &Hull,
    cond: &LoadingCondition,
) -> Result<[f64; 3], FitError> {
    if !matches!(cond.method, Method::Regression) {
        return Ok([0.0; 3]);
    }
    let speeds = regression_speeds();
    let r: Vec<f64> = speeds
        .iter()
        .map(|&v| method_resistance(env, hull, cond, v).r_method)
        .collect();
    fit_nonnegative_cubic(&speeds, &r)
}

/// Air-layer thickness t_a = Q_air/(B max(V_s, 0.1)), Q_air = G_inj R_a T_w/P_out \[m\] (P6, fixed
/// to volumetric flow, §1.4.3). Negative injection flow counts as zero.
pub fn air_layer_thickness(
    env: &Environment,
    hull: &Hull,
    cond: &LoadingCondition,
    g_inj: f64,
    speed: f64,
) -> f64 {
    let q_air = g_inj.max(0.0) * AIR.r * env.t_w / outlet_pressure(env, cond);
    q_air / (hull.beam * speed.max(0.1))
}

/// Local friction reduction DR(t_a) = DR_max (1 − exp(−t_a/t_0)) [-] (§1.4.3 closure).
pub fn drag_reduction(als: &AlsDrag, t_a: f64) -> f64 {
    als.dr_max * (1.0 - (-t_a / als.t_0).exp())
}

/// Resistance ratio C_r = 1 − DR(t_a) (A_cov/S) R_F(V)/R_t(V) (P9): only the flat-plate friction
/// of the covered bottom is reduced; R_t is the plant's [`total_resistance`] with its sea margin
/// (§7.1: the weather addition is not reduced by the air layer).
pub fn resistance_ratio(
    env: &Environment,
    hull: &Hull,
    cond: &LoadingCondition,
    als: &AlsDrag,
    t_a: f64,
    speed: f64,
) -> f64 {
    if t_a <= 0.0 {
        return 1.0;
    }
    let v = speed.max(0.1);
    let a_cov = als.a_cov / wetted_surface(hull, cond);
    let r_f = friction_resistance(env, hull, cond, v);
    1.0 - drag_reduction(als, t_a) * a_cov * r_f / total_resistance(env, hull, cond, v)
}
