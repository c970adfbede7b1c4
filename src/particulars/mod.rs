//! `airlube new`: a complete study (MODEL.md §3) from a short particulars file — ship type, main
//! dimensions, drafts and block coefficients, design speed, main engine and propeller.
//!
//! Every other value of the study is derived, and the written study says how in a comment on its
//! line:
//! * resistance by the Holtrop–Mennen method (MODEL.md §1.4.4) with the particulars it needs
//!   estimated by standard early-design relations ([`mod@derive`]: C_M by Kerlen, C_WP and lcb by
//!   Schneekluth & Bertram, the wetted surface by Holtrop–Mennen's own formula, ∇ = C_B L B T,
//!   the rudder area by the DNV rule, the bulb by Kracht's area ratio) and the wake, thrust
//!   deduction and η_R by the method's own estimates;
//! * the engine scaled from the reference engine of `studies/bulker60k.toml` by stated laws
//!   ([`derive::engine`]);
//! * the pitch ratio solved with the plant's own propeller curve (MODEL.md §4.6) so that the
//!   laden calm-water propeller curve absorbs P_MCR at n_MCR;
//! * the ALS layout scaled with the hull ([`text`]); economics, controllers, limits and optimiser
//!   settings those of the reference study.
//!
//! The written text is then loaded with the project's own study loader (every range and the
//! plausibility checks of MODEL.md §4.6) before it is written, with
//! [`crate::outdir::write_new`], which never replaces a file.

pub mod derive;
pub mod input;
pub mod text;

use std::fmt;
use std::path::Path;

use crate::cii::ShipType;
use crate::study::InputError;

pub use input::{load, parse};

/// The reference study whose engine, ALS, economics and controllers a new study scales: the
/// shipped `studies/bulker60k.toml`, built into the program.
pub const REFERENCE_STUDY: &str = include_str!("../../studies/bulker60k.toml");
/// The name of [`REFERENCE_STUDY`] in messages and comments.
pub const REFERENCE_PATH: &str = "studies/bulker60k.toml";

/// One loading condition of the particulars [m, -].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Draft {
    /// Draft at the forward perpendicular T_F \[m\].
    pub t_f: f64,
    /// Draft at the aft perpendicular T_A \[m\].
    pub t_a: f64,
    /// Block coefficient on L_pp at the mean draft [-].
    pub c_b: f64,
}

impl Draft {
    /// Mean draft T = (T_F + T_A)/2 \[m\].
    pub fn mean(&self) -> f64 {
        0.5 * (self.t_f + self.t_a)
    }
}

/// The main engine of the particulars, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EngineParticulars {
    /// Brake power at MCR P_MCR \[W\].
    pub p_mcr: f64,
    /// Engine speed at MCR n_MCR [rev/s].
    pub n_mcr: f64,
    /// Number of cylinders z_c [-].
    pub cylinders: f64,
    /// Bore \[m\].
    pub bore: f64,
    /// Stroke \[m\].
    pub stroke: f64,
}

impl EngineParticulars {
    /// Swept volume of one cylinder V_c = π/4 B² S \[m³\] (MODEL.md §1.7).
    pub fn swept_volume(&self) -> f64 {
        std::f64::consts::FRAC_PI_4 * self.bore * self.bore * self.stroke
    }

    /// BMEP at MCR = P_MCR/(V_c z_c n_MCR) \[Pa\] (two-stroke: one cycle per revolution, P17).
    pub fn bmep(&self) -> f64 {
        self.p_mcr / (self.swept_volume() * self.cylinders * self.n_mcr)
    }
}

/// The propeller of the particulars.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PropellerParticulars {
    /// Diameter D \[m\].
    pub diameter: f64,
    /// Number of blades Z [-].
    pub blades: f64,
}

/// A checked particulars file, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Particulars {
    /// Study name: 1–40 characters a-z 0-9 _ -.
    pub name: String,
    /// One-line description (may be empty).
    pub description: String,
    /// Profile file relative to the written study, if given.
    pub profile: Option<String>,
    /// CII ship type.
    pub ship_type: ShipType,
    /// Summer deadweight \[t\].
    pub deadweight_t: f64,
    /// Length between perpendiculars L_pp \[m\].
    pub l_pp: f64,
    /// Moulded breadth B \[m\].
    pub beam: f64,
    /// Design (service) speed laden V_d [m/s].
    pub design_speed: f64,
    /// Laden condition.
    pub laden: Draft,
    /// Ballast condition.
    pub ballast: Draft,
    /// Main engine.
    pub engine: EngineParticulars,
    /// Propeller.
    pub propeller: PropellerParticulars,
}

/// Why `airlube new` wrote no study.
#[derive(Debug)]
pub enum NewError {
    /// The particulars file was refused (exit 2).
    Input(InputError),
    /// The output path was refused before any work (exit 2): it exists, or its folder does not.
    Output(String),
    /// No consistent study follows from the particulars (exit 3): no pitch ratio puts MCR on the
    /// propeller curve, or the derived study fails the study checks.
    Derive(String),
    /// The file could not be written (exit 1).
    Write(String),
}

impl fmt::Display for NewError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NewError::Input(e) => write!(f, "{e}"),
            NewError::Output(m) | NewError::Derive(m) | NewError::Write(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for NewError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            NewError::Input(e) => Some(e),
            NewError::Output(_) | NewError::Derive(_) | NewError::Write(_) => None,
        }
    }
}

/// The study written by [`new_study`] and what it says about the design point.
#[derive(Debug, Clone)]
pub struct NewStudy {
    /// The study file's text.
    pub text: String,
    /// Derived key figures and checks, as printed by `airlube new`.
    pub summary: derive::Summary,
    /// The written study's warnings ([`crate::study::Study::warnings`]: particulars outside the
    /// Holtrop–Mennen data, MODEL.md §7.1), printed by `airlube new` on standard error.
    pub warnings: Vec<String>,
}

/// The study text derived from the particulars file `particulars`, loaded by the study loader
/// as if it were at `out` (which names it in messages and anchors its profile path).
pub fn derive_study(particulars: &Path, out: &Path) -> Result<NewStudy, NewError> {
    let p = load(particulars).map_err(NewError::Input)?;
    from_particulars(&p, out)
}

/// [`derive_study`] from checked particulars.
pub fn from_particulars(p: &Particulars, out: &Path) -> Result<NewStudy, NewError> {
    let reference = crate::study::parse(REFERENCE_STUDY, Path::new(REFERENCE_PATH))
        .map_err(|e| NewError::Derive(format!("the built-in reference study: {e}")))?;
    let derived = derive::derive(p, &reference).map_err(NewError::Derive)?;
    let text = text::study_text(p, &reference, &derived);
    let study = crate::study::parse(&text, out).map_err(|e| {
        NewError::Derive(format!(
            "the study derived from the particulars fails the study checks (nothing written): {e}"
        ))
    })?;
    let summary = derive::summary(&study, p).map_err(NewError::Derive)?;
    Ok(NewStudy {
        text,
        summary,
        warnings: study.warnings(),
    })
}

/// `airlube new`: derives the study from `particulars` and writes it to `out`, a new file in an
/// existing folder (never replacing one: refused before any work if `out` exists, and at the
/// write by [`crate::outdir::write_new`] if it appeared meanwhile).
pub fn new_study(particulars: &Path, out: &Path) -> Result<NewStudy, NewError> {
    check_out(out)?;
    let made = derive_study(particulars, out)?;
    crate::outdir::write_new(out, made.text.as_bytes()).map_err(|e| {
        if e.kind() == std::io::ErrorKind::AlreadyExists {
            NewError::Output(format!(
                "{}: exists; airlube new never replaces a file (choose another --out)",
                out.display()
            ))
        } else {
            NewError::Write(format!("cannot write {}: {e}", out.display()))
        }
    })?;
    Ok(made)
}

/// Refuses an `out` that exists (whatever it is) or whose folder does not exist, or that does not
/// end in `.toml`.
fn check_out(out: &Path) -> Result<(), NewError> {
    if std::fs::symlink_metadata(out).is_ok() {
        return Err(NewError::Output(format!(
            "{}: exists; airlube new never replaces a file (choose another --out)",
            out.display()
        )));
    }
    if out.extension().and_then(|e| e.to_str()) != Some("toml") {
        return Err(NewError::Output(format!(
            "{}: allowed: a study file name ending in .toml",
            out.display()
        )));
    }
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !parent.is_dir() {
        return Err(NewError::Output(format!(
            "{}: the folder {} does not exist (airlube new creates no folders)",
            out.display(),
            parent.display()
        )));
    }
    Ok(())
}
