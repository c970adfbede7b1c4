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

/// Specific fuel consumption kg/J → g/kWh (factor 3.6e9, MODEL.md §1.7.8).
pub fn kg_per_j_to_g_per_kwh(sfoc: f64) -> f64 {
    sfoc * 3.6e9
}

/// Seconds per hour.
pub const S_PER_H: f64 = 3600.0;
