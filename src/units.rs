//! Unit conversions used at the file and terminal boundary only; everything inside is SI.

/// Metres per second in one knot (1 kn = 1852/3600 m/s exactly, MODEL.md §0.1).
pub const MPS_PER_KN: f64 = 1852.0 / 3600.0;

/// Knots → m/s.
pub fn kn_to_mps(speed_kn: f64) -> f64 {
    speed_kn * MPS_PER_KN
}

/// m/s → knots.
pub fn mps_to_kn(speed: f64) -> f64 {
    speed / MPS_PER_KN
}

/// Seconds per minute: rpm → rev/s.
pub const S_PER_MIN: f64 = 60.0;
/// W per kW.
pub const W_PER_KW: f64 = 1e3;
/// Pa per bar (MODEL.md §0.1).
pub const PA_PER_BAR: f64 = 1e5;
/// J/kg per MJ/kg.
pub const J_PER_MJ: f64 = 1e6;
/// g/kWh per kg/J: J per kWh (3.6e6) × g per kg (1e3).
pub const G_PER_KWH_PER_KG_PER_J: f64 = 3.6e9;

/// Specific fuel consumption kg/J → g/kWh (factor [`G_PER_KWH_PER_KG_PER_J`], MODEL.md §1.7.8).
pub fn kg_per_j_to_g_per_kwh(sfoc: f64) -> f64 {
    sfoc * G_PER_KWH_PER_KG_PER_J
}

/// Seconds per hour.
pub const S_PER_H: f64 = 3600.0;
