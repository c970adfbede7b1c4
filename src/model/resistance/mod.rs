//! Resistance methods of a loading condition (MODEL.md §1.4): the documented regression method
//! (§1.4.1), Holtrop–Mennen (§1.4.4) and a user's speed–resistance table (§1.4.5). The plant uses
//! each method's calm-water resistance itself (§7.1: the P19 cubic only for the regression
//! method), and the air layer acts on the flat-plate friction R_F (P9) the same way for every
//! method.

pub mod holtrop_mennen;
pub mod table;

// Declared with the other plant parameters (the parameter layer does not depend on the model).
pub use crate::params::resistance::Method;

/// The components of a condition's resistance at one speed, SI; terms a method does not have
/// are 0 (MODEL.md §1.4).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Breakdown {
    /// Friction coefficient C_F (ITTC-1957) [-].
    pub c_f: f64,
    /// Form factor 1 + k₁ [-] (1 + k of §1.4.1; 0 for a table).
    pub one_plus_k1: f64,
    /// Flat-plate friction of the bare hull R_F = ½ ρ_w S V² C_F \[N\] (the air layer acts on it).
    pub r_f: f64,
    /// Wave (residual) resistance R_W \[N\].
    pub r_w: f64,
    /// Appendage resistance R_APP \[N\].
    pub r_app: f64,
    /// Bulb resistance R_B \[N\].
    pub r_b: f64,
    /// Transom resistance R_TR \[N\].
    pub r_tr: f64,
    /// Correlation resistance R_A \[N\].
    pub r_a: f64,
    /// Wind resistance R_wind = ½ ρ_air C_DA A_T V² \[N\].
    pub r_wind: f64,
    /// Total calm-water resistance of the method R_total \[N\] (for a table: its interpolant,
    /// §7.1).
    pub r_total: f64,
}
