//! The resistance method of a loading condition and the hull particulars of Holtrop–Mennen
//! (MODEL.md §1.4): validated parameters, SI; the formulas are in [`crate::model::resistance`].

/// The resistance method of one loading condition (`method` of `[condition.<name>]`).
#[derive(Debug, Clone, PartialEq)]
pub enum Method {
    /// The documented simple method of MODEL.md §1.4.1 on the condition's draft, block
    /// coefficient, form factor and wave coefficient.
    Regression,
    /// Holtrop & Mennen (1982) / Holtrop (1984) from principal particulars (§1.4.4).
    HoltropMennen {
        /// The hull particulars and the variant.
        hull: Box<HmHull>,
        /// Lowest and highest speed the study covers [m/s] (`min_speed_kn`, `max_speed_kn`):
        /// profile bins and scenarios lie inside it, the plausibility checks run over it.
        speed_range: [f64; 2],
    },
    /// A speed–resistance table (§1.4.5), interpolated by a monotone cubic Hermite (§7.1).
    Table {
        /// Ship speeds [m/s], increasing.
        speeds: Vec<f64>,
        /// Calm-water resistance at each speed \[N\].
        resistances: Vec<f64>,
    },
}

impl Method {
    /// The name used in study files.
    pub fn name(&self) -> &'static str {
        match self {
            Method::Regression => "regression",
            Method::HoltropMennen { .. } => "holtrop_mennen",
            Method::Table { .. } => "table",
        }
    }
}

/// The formulas of the method (MODEL.md §1.4.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variant {
    /// Holtrop & Mennen (1982): form factor HM82 (3)–(4), wave resistance HM82 (8)–(10) with
    /// m₂ = c₁₅ C_P² exp(−0.1 Fn⁻²).
    Hm1982,
    /// Holtrop (1984): form factor H84 (1), wave resistance with m₄ = 0.4 c₁₅ exp(−0.034 Fn⁻³·²⁹)
    /// and the high-speed fit R_W-B for Fn > 0.55, interpolated in between.
    H1984,
}

impl Variant {
    /// The name used in study files (`variant = "1982" | "1984"`).
    pub fn name(self) -> &'static str {
        match self {
            Variant::Hm1982 => "1982",
            Variant::H1984 => "1984",
        }
    }

    /// Highest Froude number inside the data of the variant: 0.45 for 1982 (the fastest ship type
    /// of the method's table of ranges), 1.0 for 1984 (the re-analysis adds fast displacement
    /// hulls up to Fn ≈ 1 and the fit R_W-B "for Fn > 0.55").
    pub fn max_froude(self) -> f64 {
        match self {
            Variant::Hm1982 => 0.45,
            Variant::H1984 => 1.0,
        }
    }
}

/// Principal particulars of one loading condition for the method, SI (MODEL.md §1.4.4).
#[derive(Debug, Clone, PartialEq)]
pub struct HmHull {
    /// Formulas used.
    pub variant: Variant,
    /// Waterline length L \[m\].
    pub l_wl: f64,
    /// Moulded breadth B \[m\].
    pub beam: f64,
    /// Draft at the forward perpendicular T_F \[m\].
    pub t_f: f64,
    /// Draft at the aft perpendicular T_A \[m\].
    pub t_a: f64,
    /// Displacement volume ∇ \[m³\].
    pub volume: f64,
    /// Centre of buoyancy forward of ½L, in % of L (negative aft) [-].
    pub lcb_pct: f64,
    /// Midship section coefficient C_M [-].
    pub c_m: f64,
    /// Waterplane area coefficient C_WP [-].
    pub c_wp: f64,
    /// Transverse area of the bulb at the forward perpendicular A_BT \[m²\].
    pub a_bt: f64,
    /// Height of the centre of A_BT above the keel h_B \[m\].
    pub h_b: f64,
    /// Immersed transom area at rest A_T \[m²\].
    pub a_transom: f64,
    /// Wetted area of the appendages S_APP \[m²\].
    pub s_app: f64,
    /// Equivalent appendage form factor 1 + k₂ [-].
    pub one_plus_k2: f64,
    /// Stern shape coefficient C_stern [-] (−25 pram with gondola … +10 U sections).
    pub c_stern: f64,
    /// Wetted surface of the bare hull S \[m²\], given or HM82 (11).
    pub wetted: f64,
    /// Half angle of entrance of the waterline i_E \[deg\], given or HM82 (12).
    pub i_e_deg: f64,
}
