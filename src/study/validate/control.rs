//! `[controllers]` and `[limits]` (MODEL.md §1.9, §4.3).

use super::*;

pub(super) const MAX_ADVANCE_RATIO: KeySpec = KeySpec::new(
    "max_advance_ratio",
    0.1,
    1.6,
    "",
    "highest propeller advance ratio J in scope",
    Scale::Same,
);
/// Accepted maximum transient speed deviation max |n − n_ref|/n_MCR [-] (§4.5).
pub(in crate::study) const SPEED_DEVIATION_TRANSIENT: (f64, f64) = (1e-4, 0.5);
pub(in crate::study) const MIN_AFR: KeySpec = KeySpec::new(
    "min_afr",
    10.0,
    80.0,
    "",
    "minimum steady air-fuel ratio",
    Scale::Same,
);
pub(in crate::study) const MAX_EXHAUST_TEMPERATURE_K: KeySpec = KeySpec::new(
    "max_exhaust_temperature_k",
    500.0,
    1000.0,
    "K",
    "maximum exhaust receiver temperature",
    Scale::Same,
);
pub(in crate::study) const MAX_SCAVENGE_DEFICIT_PA: KeySpec = KeySpec::new(
    "max_scavenge_deficit_pa",
    100.0,
    300000.0,
    "Pa",
    "maximum steady scavenge-pressure deficit",
    Scale::Same,
);
pub(in crate::study) const MAX_PIPE_VELOCITY_M_PER_S: KeySpec = KeySpec::new(
    "max_pipe_velocity_m_per_s",
    1.0,
    150.0,
    "m/s",
    "maximum air velocity in the pipe",
    Scale::Same,
);
pub(in crate::study) const MIN_AFR_TRANSIENT: KeySpec = KeySpec::new(
    "min_afr_transient",
    10.0,
    80.0,
    "",
    "minimum transient air-fuel ratio",
    Scale::Same,
);
pub(in crate::study) const MAX_SCAVENGE_DIP_TRANSIENT_PA: KeySpec = KeySpec::new(
    "max_scavenge_dip_transient_pa",
    100.0,
    300000.0,
    "Pa",
    "maximum transient scavenge-pressure dip",
    Scale::Same,
);
pub(in crate::study) const MAX_SETTLING_TIME_S: KeySpec = KeySpec::new(
    "max_settling_time_s",
    1.0,
    86400.0,
    "s",
    "maximum settling time",
    Scale::Same,
);

pub(super) const GOVERNOR_KP: KeySpec = KeySpec::new(
    "governor_kp",
    0.0,
    100.0,
    "",
    "governor proportional gain, per unit speed error",
    Scale::Same,
);
pub(super) const GOVERNOR_KI_PER_S: KeySpec = KeySpec::new(
    "governor_ki_per_s",
    0.0,
    100.0,
    "1/s",
    "governor integral gain",
    Scale::Same,
);
pub(super) const GOVERNOR_KD_S: KeySpec = KeySpec::new(
    "governor_kd_s",
    0.0,
    10.0,
    "s",
    "governor derivative gain",
    Scale::Same,
);
pub(super) const DERIVATIVE_FILTER_S: KeySpec = KeySpec::new(
    "derivative_filter_s",
    0.01,
    10.0,
    "s",
    "derivative filter time constant",
    Scale::Same,
);
pub(super) const ANTI_WINDUP_S: KeySpec = KeySpec::new(
    "anti_windup_s",
    0.01,
    100.0,
    "s",
    "anti-windup time constant",
    Scale::Same,
);
pub(super) const VALVE_KP: KeySpec = KeySpec::new(
    "valve_kp",
    0.0,
    100.0,
    "",
    "bypass-valve proportional gain, per unit of G_nom",
    Scale::Same,
);
pub(super) const VALVE_KI_PER_S: KeySpec = KeySpec::new(
    "valve_ki_per_s",
    0.0,
    100.0,
    "1/s",
    "bypass-valve integral gain",
    Scale::Same,
);
pub(super) const SPEED_KP: KeySpec = KeySpec::new(
    "speed_kp",
    0.0,
    100.0,
    "",
    "ship-speed proportional gain",
    Scale::Same,
);
pub(super) const SPEED_KI_PER_S: KeySpec = KeySpec::new(
    "speed_ki_per_s",
    0.0,
    10.0,
    "1/s",
    "ship-speed integral gain",
    Scale::Same,
);

/// `[controllers]` (MODEL.md §1.9); speed references need n_min < n_MCR < n_max.
pub(super) fn controllers(
    r: &RawControllers,
    c: &Checker<'_>,
    engine: &Engine,
) -> Result<Controllers, InputError> {
    let n_mcr_rpm = engine.n_mcr * S_PER_MIN;
    let n_min = c.within(
        "min_speed_rpm",
        &r.min_speed_rpm,
        Interval {
            lo: Bound::Closed(MIN_SPEED_REFERENCE * n_mcr_rpm),
            hi: Bound::Open(n_mcr_rpm),
        },
        "rpm",
        "lowest engine speed reference; at least 0.1 and below engine.mcr_speed_rpm",
    )?;
    let n_max = c.within(
        "max_speed_rpm",
        &r.max_speed_rpm,
        Interval {
            lo: Bound::Open(n_mcr_rpm),
            hi: Bound::Closed(MAX_SPEED_REFERENCE * n_mcr_rpm),
        },
        "rpm",
        "highest engine speed reference; above engine.mcr_speed_rpm and at most 1.2 times it",
    )?;
    Ok(Controllers {
        k_pn: c.spec(&GOVERNOR_KP, &r.governor_kp)?,
        k_in: c.spec(&GOVERNOR_KI_PER_S, &r.governor_ki_per_s)?,
        k_dn: c.spec(&GOVERNOR_KD_S, &r.governor_kd_s)?,
        tau_d: c.spec(&DERIVATIVE_FILTER_S, &r.derivative_filter_s)?,
        t_aw: c.spec(&ANTI_WINDUP_S, &r.anti_windup_s)?,
        k_pv: c.spec(&VALVE_KP, &r.valve_kp)?,
        k_iv: c.spec(&VALVE_KI_PER_S, &r.valve_ki_per_s)?,
        k_pvs: c.spec(&SPEED_KP, &r.speed_kp)?,
        k_ivs: c.spec(&SPEED_KI_PER_S, &r.speed_ki_per_s)?,
        n_min: n_min / S_PER_MIN,
        n_max: n_max / S_PER_MIN,
        scavenge_limiter: r.scavenge_limiter,
    })
}

/// `[limits]` (MODEL.md §4.3, §4.5) and J_max, with the bleed limit from the design start.
pub(super) fn limits(
    r: &RawLimits,
    c: &Checker<'_>,
    design: &DesignSpace,
) -> Result<Limits, InputError> {
    let limits = Limits {
        afr_min: c.spec(&MIN_AFR, &r.min_afr)?,
        t_exh_max: c.spec(&MAX_EXHAUST_TEMPERATURE_K, &r.max_exhaust_temperature_k)?,
        dps_max: c.spec(&MAX_SCAVENGE_DEFICIT_PA, &r.max_scavenge_deficit_pa)?,
        u_pipe_max: c.spec(&MAX_PIPE_VELOCITY_M_PER_S, &r.max_pipe_velocity_m_per_s)?,
        beta_lim: design.bleed_limit.start,
        afr_min_tr: c.spec(&MIN_AFR_TRANSIENT, &r.min_afr_transient)?,
        dps_max_tr: c.spec(
            &MAX_SCAVENGE_DIP_TRANSIENT_PA,
            &r.max_scavenge_dip_transient_pa,
        )?,
        dn_max_tr: c.within(
            "max_speed_deviation_transient",
            &r.max_speed_deviation_transient,
            Interval::closed(SPEED_DEVIATION_TRANSIENT.0, SPEED_DEVIATION_TRANSIENT.1),
            "",
            "maximum transient |n - n_ref|/n_MCR",
        )?,
        t_settle_max: c.spec(&MAX_SETTLING_TIME_S, &r.max_settling_time_s)?,
        j_max: c.spec(&MAX_ADVANCE_RATIO, &r.max_advance_ratio)?,
    };
    Ok(limits)
}
