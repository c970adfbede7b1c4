//! The engine parameters `airlube calibrate` may fit (the TU values of MODEL.md §3 `[engine]`) and
//! the ones it derives from the fitted ones by their definitions (MODEL.md §1.13).

use crate::model::engine::{self, EFFICIENCY_CURVATURE};
use crate::params::Engine;

/// A fitted engine parameter (MODEL.md §1.13, §3 source TU).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Param {
    /// Effective flow area of the cylinders μA_e \[m²\] (§1.7.4).
    CylinderFlowArea,
    /// Effective flow area of the turbine μA_T \[m²\] (§1.7.7).
    TurbineFlowArea,
    /// Turbine isentropic efficiency η_iT [-] (P16).
    TurbineEfficiency,
    /// Nominal indicated efficiency η_i0 [-] (P13).
    IndicatedEfficiency,
    /// Part-load efficiency curvature κ [-] (§1.7.8).
    EfficiencyCurvature,
    /// Constant FMEP term FMEP_0 \[Pa\] (§1.7.8).
    FmepConstant,
    /// Speed-squared FMEP term FMEP_n \[Pa\] (§1.7.8).
    FmepSpeed,
    /// Fuel-rack FMEP term FMEP_F \[Pa\] (§1.7.8).
    FmepRack,
}

impl Param {
    /// Every fitted parameter, in report order.
    pub const ALL: [Param; 8] = [
        Param::CylinderFlowArea,
        Param::TurbineFlowArea,
        Param::TurbineEfficiency,
        Param::IndicatedEfficiency,
        Param::EfficiencyCurvature,
        Param::FmepConstant,
        Param::FmepSpeed,
        Param::FmepRack,
    ];

    /// The `[engine]` key of the study file.
    pub fn key(self) -> &'static str {
        match self {
            Param::CylinderFlowArea => "cylinder_flow_area_m2",
            Param::TurbineFlowArea => "turbine_flow_area_m2",
            Param::TurbineEfficiency => "turbine_efficiency",
            Param::IndicatedEfficiency => "indicated_efficiency",
            Param::EfficiencyCurvature => "part_load_efficiency_curvature",
            Param::FmepConstant => "fmep_constant_bar",
            Param::FmepSpeed => "fmep_speed_bar",
            Param::FmepRack => "fmep_rack_bar",
        }
    }

    /// Factor from SI to the study file's unit (bar for the FMEP terms).
    pub fn file_factor(self) -> f64 {
        match self {
            Param::FmepConstant | Param::FmepSpeed | Param::FmepRack => 1e-5,
            Param::CylinderFlowArea
            | Param::TurbineFlowArea
            | Param::TurbineEfficiency
            | Param::IndicatedEfficiency
            | Param::EfficiencyCurvature => 1.0,
        }
    }

    /// The value in `e` \[SI\].
    pub fn get(self, e: &Engine) -> f64 {
        match self {
            Param::CylinderFlowArea => e.mu_a_e,
            Param::TurbineFlowArea => e.mu_a_t,
            Param::TurbineEfficiency => e.eta_it,
            Param::IndicatedEfficiency => e.eta_i0,
            Param::EfficiencyCurvature => e.eta_curv,
            Param::FmepConstant => e.fmep_0,
            Param::FmepSpeed => e.fmep_n,
            Param::FmepRack => e.fmep_f,
        }
    }

    /// Sets the value in `e` \[SI\].
    pub fn set(self, e: &mut Engine, v: f64) {
        let slot = match self {
            Param::CylinderFlowArea => &mut e.mu_a_e,
            Param::TurbineFlowArea => &mut e.mu_a_t,
            Param::TurbineEfficiency => &mut e.eta_it,
            Param::IndicatedEfficiency => &mut e.eta_i0,
            Param::EfficiencyCurvature => &mut e.eta_curv,
            Param::FmepConstant => &mut e.fmep_0,
            Param::FmepSpeed => &mut e.fmep_n,
            Param::FmepRack => &mut e.fmep_f,
        };
        *slot = v;
    }

    /// Bounds of the fit \[SI\]: the study file's accepted range, narrowed where a wider value is
    /// no longer a two-stroke engine with a turbocharger (MODEL.md §1.13).
    pub fn bounds(self) -> (f64, f64) {
        match self {
            Param::CylinderFlowArea | Param::TurbineFlowArea => (1e-4, 1.0),
            Param::TurbineEfficiency => (0.5, 1.0),
            Param::IndicatedEfficiency => (0.3, 0.7),
            Param::EfficiencyCurvature => EFFICIENCY_CURVATURE,
            Param::FmepConstant | Param::FmepSpeed | Param::FmepRack => (0.0, 3e5),
        }
    }

    /// The scale of the fit's unknown θ = value/scale: the study value, or half the range for a
    /// study value of zero (so that a standard error is judged against the range, not against 0).
    pub fn scale(self, start: f64) -> f64 {
        let (lo, hi) = self.bounds();
        if start.abs() > 1e-3 * (hi - lo) {
            start.abs()
        } else {
            0.5 * (hi - lo)
        }
    }
}

/// IMEP at the MCR rack by its definition (MODEL.md §3): IMEP_MCR = BMEP_MCR + FMEP(n_MCR, F_p = 1),
/// BMEP_MCR = P_MCR/(z_c V_c n_MCR) \[Pa\].
pub fn defined_imep_mcr(e: &Engine) -> f64 {
    let bmep = e.p_mcr / (e.cylinders * engine::swept_volume(e) * e.n_mcr);
    bmep + engine::friction_mep(e, e.n_mcr, 1.0)
}
