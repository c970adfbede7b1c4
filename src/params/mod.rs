//! Validated plant parameters, SI throughout (MODEL.md §3).
//!
//! These structs are what the physics sees. They are built once, at the boundary, from a study file
//! (`crate::study`) after every value has been checked against its physical range; the model code
//! never re-validates them.

pub mod gains;
pub mod resistance;

use resistance::Method;

/// Ambient and sea-water properties (MODEL.md §1.1).
#[derive(Debug, Clone, PartialEq)]
pub struct Environment {
    /// Ambient (and compressor inlet) pressure P_a [Pa].
    pub p_a: f64,
    /// Ambient (and compressor inlet) temperature T_a [K].
    pub t_a: f64,
    /// Sea-water temperature T_w [K] (air in the injected layer).
    pub t_w: f64,
    /// Gravitational acceleration g [m/s²].
    pub g: f64,
    /// Sea-water density ρ_w [kg/m³].
    pub rho_w: f64,
    /// Sea-water kinematic viscosity ν_w [m²/s].
    pub nu_w: f64,
    /// Ambient air density for wind resistance ρ_air,amb [kg/m³].
    pub rho_air_amb: f64,
}

/// Hull data common to every loading condition (MODEL.md §1.4.1, §3 `[hull]`).
#[derive(Debug, Clone, PartialEq)]
pub struct Hull {
    /// Length between perpendiculars L_pp [m].
    pub l_pp: f64,
    /// Moulded breadth B [m].
    pub beam: f64,
    /// Correlation allowance C_A [-].
    pub c_a: f64,
    /// Froude number at which the residual coefficient is given, Fn_ref [-].
    pub fn_ref: f64,
    /// Wind drag coefficient C_DA [-].
    pub c_da: f64,
    /// Surge added-mass fraction m_add [-] (P8).
    pub m_add: f64,
}

/// Draft-dependent data of one loading condition (MODEL.md §3, `_laden` / `_ballast` keys), with
/// its resistance method (MODEL.md §1.4).
#[derive(Debug, Clone, PartialEq)]
pub struct LoadingCondition {
    /// Name used by the CLI and the profiles (e.g. `laden`).
    pub name: String,
    /// Resistance method and its data (§1.4.1 regression, §1.4.4 Holtrop–Mennen, §1.4.5 table).
    pub method: Method,
    /// Even-keel draft T [m] (Holtrop–Mennen: the mean of T_F and T_A).
    pub draft: f64,
    /// Block coefficient C_b [-] (on L_pp; Holtrop–Mennen: ∇/(L_WL B T)).
    pub c_b: f64,
    /// Form factor k [-] (the viscous resistance is (1 + k) C_F; Holtrop–Mennen: k₁; 0 for a
    /// table).
    pub form_k: f64,
    /// Residual (wave) resistance coefficient at Fn_ref, C_W,ref [-] (regression method only; 0
    /// for the others).
    pub c_w_ref: f64,
    /// Transverse projected area above water A_T [m²].
    pub a_t: f64,
    /// Taylor wake fraction w [-].
    pub wake: f64,
    /// Thrust deduction fraction t_p [-].
    pub thrust_deduction: f64,
    /// Relative rotative efficiency η_R of the propeller behind this condition's hull [-]: the
    /// study's `relative_rotative_efficiency`, HM82 (25) for Holtrop–Mennen if none is given, else
    /// the propeller's.
    pub eta_r: f64,
    /// Resistance regression coefficients [k1, k2, k3] of (P19), fitted at validation.
    pub k: [f64; 3],
}

/// Air-layer drag reduction data (MODEL.md §1.4.3).
#[derive(Debug, Clone, PartialEq)]
pub struct AlsDrag {
    /// Bottom area covered by the air layer A_cov [m²].
    pub a_cov: f64,
    /// Maximum local friction reduction DR_max [-].
    pub dr_max: f64,
    /// Air-layer saturation thickness t_0 [m].
    pub t_0: f64,
}

/// Fixed-pitch Wageningen B-series propeller and shaft line (MODEL.md §1.2, §1.5).
#[derive(Debug, Clone, PartialEq)]
pub struct Propeller {
    /// Diameter D_p [m].
    pub diameter: f64,
    /// Number of blades Z [-].
    pub blades: f64,
    /// Expanded area ratio A_E/A_0 [-].
    pub ear: f64,
    /// Pitch ratio P/D [-].
    pub pitch_ratio: f64,
    /// Relative rotative efficiency η_R [-].
    pub eta_r: f64,
    /// Shaft-line efficiency η_s [-].
    pub eta_s: f64,
    /// Total rotating inertia I_e [kg m²].
    pub inertia: f64,
}

/// Two-stroke mean-value engine with turbocharger (MODEL.md §1.7, §3 `[engine]`).
#[derive(Debug, Clone, PartialEq)]
pub struct Engine {
    /// Number of cylinders z_c [-].
    pub cylinders: f64,
    /// Bore [m].
    pub bore: f64,
    /// Stroke [m].
    pub stroke: f64,
    /// Speed at MCR n_MCR [rev/s].
    pub n_mcr: f64,
    /// Brake power at MCR P_MCR [W].
    pub p_mcr: f64,
    /// Indicated mean effective pressure at full rack IMEP_MCR [Pa].
    pub imep_mcr: f64,
    /// Lower heating value of the fuel LHV [J/kg].
    pub lhv: f64,
    /// Nominal indicated efficiency η_i0 [-].
    pub eta_i0: f64,
    /// Part-load efficiency curvature κ [-] of φ(F_p) (§1.7.8); 0: none.
    pub eta_curv: f64,
    /// Constant friction mean effective pressure FMEP_0 [Pa].
    pub fmep_0: f64,
    /// Speed-squared FMEP coefficient FMEP_n [Pa].
    pub fmep_n: f64,
    /// Load FMEP coefficient FMEP_F [Pa].
    pub fmep_f: f64,
    /// Air–fuel ratio at which combustion efficiency vanishes AFR_0 [-].
    pub afr_0: f64,
    /// Air–fuel ratio scale of the combustion efficiency AFR_s [-].
    pub afr_s: f64,
    /// Floor of the relative thermal efficiency η_c,min [-].
    pub eta_c_min: f64,
    /// Heat-loss fraction of the fuel energy ξ_w [-].
    pub xi_w: f64,
    /// Reference temperature of the cylinder energy balance T_ref [K].
    pub t_ref: f64,
    /// Scavenge-air temperature after the cooler T_s [K].
    pub t_s: f64,
    /// Scavenge receiver volume V_ar [m³].
    pub v_ar: f64,
    /// Exhaust receiver volume V_er [m³].
    pub v_er: f64,
    /// Effective flow area of the cylinders μA_e [m²].
    pub mu_a_e: f64,
    /// Effective flow area of the turbine μA_T [m²].
    pub mu_a_t: f64,
    /// Compressor isentropic efficiency η_ic [-].
    pub eta_ic: f64,
    /// Turbine isentropic efficiency η_iT [-].
    pub eta_it: f64,
    /// Charge-air cooler pressure drop at MCR flow ΔP_cool,MCR [Pa].
    pub dp_cool_mcr: f64,
    /// Turbocharger power lag τ_tc [s].
    pub tau_tc: f64,
    /// Maximum fuel-rack index F_max [-].
    pub f_max: f64,
    /// Nominal (MCR) engine air flow G_nom [kg/s]; base of the bleed fraction.
    pub g_nom: f64,
}

/// ALS air distribution: bypass valve, pipe and injectors (MODEL.md §1.8).
#[derive(Debug, Clone, PartialEq)]
pub struct AirDistribution {
    /// Pipe length L_p [m].
    pub length: f64,
    /// Pipe (and valve nominal bore) diameter d_p [m].
    pub diameter: f64,
    /// Absolute wall roughness ε [m].
    pub roughness: f64,
    /// Number of pipe nodes N of the method of lines [-].
    pub nodes: usize,
    /// Valve discharge coefficient at r = 1, μ_v0 [-].
    pub mu_v0: f64,
    /// Slope of the valve discharge coefficient with (1 − r), μ_v1 [-].
    pub mu_v1: f64,
    /// Valve actuator time constant τ_v [s].
    pub tau_v: f64,
    /// Effective injector area (C_d A)_inj [m²].
    pub cda_inj: f64,
}

/// Turbocharger assist motor, its controller gains and the gensets feeding it (MODEL.md §1.9.4, §1.10).
#[derive(Debug, Clone, PartialEq)]
pub struct Assist {
    /// Assist rating W_as,max [W] (mechanical, on the turbocharger shaft).
    pub w_as_max: f64,
    /// Motor and converter efficiency η_el [-].
    pub eta_el: f64,
    /// Genset specific fuel consumption SFOC_gen [kg/J].
    pub sfoc_gen: f64,
    /// Droop gain K_d [W/Pa].
    pub k_d: f64,
    /// Astatic PI proportional gain K_pa [W/Pa].
    pub k_pa: f64,
    /// Astatic PI integral gain K_ia [W/(Pa s)].
    pub k_ia: f64,
}

/// Controller gains and limits (MODEL.md §1.9, §3 `[controllers]`).
#[derive(Debug, Clone, PartialEq)]
pub struct Controllers {
    /// Speed governor proportional gain K_pn [-].
    pub k_pn: f64,
    /// Speed governor integral gain K_in [1/s].
    pub k_in: f64,
    /// Speed governor derivative gain K_dn [s].
    pub k_dn: f64,
    /// Derivative filter time constant τ_d [s].
    pub tau_d: f64,
    /// Anti-windup back-calculation time constant T_aw [s] (all loops).
    pub t_aw: f64,
    /// Bypass-valve PI proportional gain K_pv [-].
    pub k_pv: f64,
    /// Bypass-valve PI integral gain K_iv [1/s].
    pub k_iv: f64,
    /// Ship-speed PI proportional gain K_pV [-].
    pub k_pvs: f64,
    /// Ship-speed PI integral gain K_iV [1/s].
    pub k_ivs: f64,
    /// Lowest engine speed reference n_min [rev/s].
    pub n_min: f64,
    /// Highest engine speed reference n_max [rev/s].
    pub n_max: f64,
    /// Whether the scavenge-air fuel limiter of §1.9.1 is active.
    pub scavenge_limiter: bool,
}

/// Steady and transient operating limits (MODEL.md §4.3, §4.5).
#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    /// Minimum steady air–fuel ratio AFR_min [-].
    pub afr_min: f64,
    /// Maximum exhaust receiver temperature T_exh,max [K].
    pub t_exh_max: f64,
    /// Maximum steady scavenge-pressure deficit versus P_ref [Pa].
    pub dps_max: f64,
    /// Maximum air velocity in the pipe [m/s].
    pub u_pipe_max: f64,
    /// Bleed limit β_lim [-].
    pub beta_lim: f64,
    /// Minimum transient air–fuel ratio [-].
    pub afr_min_tr: f64,
    /// Maximum transient scavenge-pressure dip below P_ref [Pa].
    pub dps_max_tr: f64,
    /// Maximum transient relative engine-speed deviation |n − n_ref|/n_MCR [-].
    pub dn_max_tr: f64,
    /// Maximum settling time [s].
    pub t_settle_max: f64,
    /// Highest propeller advance ratio J in scope of the open-water data J_max [-] (MODEL.md §1.5,
    /// §4.3 item 10): a steady point beyond it is outside the model's validity.
    pub j_max: f64,
}

/// The whole plant: everything the steady solver and the transient integrator need.
#[derive(Debug, Clone, PartialEq)]
pub struct Plant {
    /// Ambient data.
    pub env: Environment,
    /// Hull data common to all conditions.
    pub hull: Hull,
    /// Loading conditions by name (at least one).
    pub conditions: Vec<LoadingCondition>,
    /// Air-layer drag reduction.
    pub als_drag: AlsDrag,
    /// Propeller and shaft line.
    pub propeller: Propeller,
    /// Main engine and turbocharger.
    pub engine: Engine,
    /// ALS air distribution.
    pub air: AirDistribution,
    /// Turbocharger assist and gensets.
    pub assist: Assist,
    /// Controllers.
    pub controllers: Controllers,
    /// Operating limits.
    pub limits: Limits,
}

impl Plant {
    /// The loading condition called `name`, if the study defines it.
    pub fn condition(&self, name: &str) -> Option<&LoadingCondition> {
        self.conditions.iter().find(|c| c.name == name)
    }
}
