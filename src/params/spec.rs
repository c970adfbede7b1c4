//! Declared ranges of parameter values and their checks (MODEL.md §3): the [`KeySpec`] of each
//! study key with a fixed closed range — its range in the file's unit, the unit, what it means
//! and its conversion to SI —, the [`Rule`] of each key whose range depends on other values, is
//! open or admits only whole numbers, and [`Ranged`], by which each parameter struct lists its
//! fields against their specs and validates itself.
//!
//! The same declarations drive the study file's checks (`crate::study`, which adds file, line and
//! the value as written), the study-key reference `docs/STUDY_KEYS.md`, the table-driven refusal
//! tests, the ranges of values a workflow changes after validation (`crate::study::ranges`), and
//! the re-validation of a plant whose values a design or a sensitivity step changed
//! ([`crate::params::Plant::validate`]).

use std::fmt;

/// One end of an [`Interval`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    /// No limit on this side.
    Unbounded,
    /// The limit itself is excluded.
    Open(f64),
    /// The limit itself is allowed.
    Closed(f64),
}

/// A range of allowed values, e.g. `(0, 1]`; printed as `> 0`, `>= 1`, `in (0, 1]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Lower end.
    pub lo: Bound,
    /// Upper end.
    pub hi: Bound,
}

impl Interval {
    /// `[lo, hi]`.
    pub const fn closed(lo: f64, hi: f64) -> Interval {
        Interval {
            lo: Bound::Closed(lo),
            hi: Bound::Closed(hi),
        }
    }

    /// Whether the finite number `x` lies in the interval, a closed end included as it is
    /// printed ([`Interval::admit`]).
    pub fn contains(&self, x: f64) -> bool {
        self.admit(x).is_some()
    }

    /// The value the interval accepts for the finite number `x`: `x` itself when it lies in the
    /// interval; the end itself when `x` is outside but prints as a closed end in the 12
    /// significant digits of every message ([`format_number`]), so that a value copied from a
    /// refusal (`genset_sfoc_g_per_kwh` `>= 140.515222482`, `carbon_factor_t_co2_per_t`
    /// `<= 3.66666666667`) is accepted, as the end it stands for; else `None`. An open end is
    /// never admitted, however it prints.
    pub fn admit(&self, x: f64) -> Option<f64> {
        if !x.is_finite() {
            return None;
        }
        let prints_as = |end: f64| format_number(x) == format_number(end);
        let lo = match self.lo {
            Bound::Unbounded => Some(x),
            Bound::Open(a) => (x > a).then_some(x),
            Bound::Closed(a) if x >= a => Some(x),
            Bound::Closed(a) => prints_as(a).then_some(a),
        }?;
        match self.hi {
            Bound::Unbounded => Some(lo),
            Bound::Open(b) => (lo < b).then_some(lo),
            Bound::Closed(b) if lo <= b => Some(lo),
            Bound::Closed(b) => prints_as(b).then_some(b),
        }
    }
}

impl fmt::Display for Interval {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use Bound::{Closed, Open, Unbounded};
        match (self.lo, self.hi) {
            (Unbounded, Unbounded) => f.write_str("finite"),
            (Open(a), Unbounded) => write!(f, "> {}", format_number(a)),
            (Closed(a), Unbounded) => write!(f, ">= {}", format_number(a)),
            (Unbounded, Open(b)) => write!(f, "< {}", format_number(b)),
            (Unbounded, Closed(b)) => write!(f, "<= {}", format_number(b)),
            (lo, hi) => write!(f, "in {}, {}", lower_end(lo), upper_end(hi)),
        }
    }
}

/// `(a` or `[a` for the lower end of a printed interval.
fn lower_end(bound: Bound) -> String {
    match bound {
        Bound::Open(a) => format!("({}", format_number(a)),
        Bound::Closed(a) => format!("[{}", format_number(a)),
        Bound::Unbounded => "(-inf".to_string(),
    }
}

/// `b)` or `b]` for the upper end of a printed interval.
fn upper_end(bound: Bound) -> String {
    match bound {
        Bound::Open(b) => format!("{})", format_number(b)),
        Bound::Closed(b) => format!("{}]", format_number(b)),
        Bound::Unbounded => "inf)".to_string(),
    }
}

/// How a file value becomes SI (MODEL.md §0.1): as it is, times a factor (kW → W: × 1e3), or
/// divided by one (rpm → rev/s: ÷ 60).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scale {
    /// Already SI.
    Same,
    /// Multiplied by the factor.
    Times(f64),
    /// Divided by the factor.
    Per(f64),
}

/// One numeric key of an input table, declared once: its name, the closed range allowed in the
/// file's unit, that unit, what it means, and its conversion to SI. The study's checker
/// (`crate::study::input::Checker::spec`) and [`Field::check`] check a value against it; tests
/// walk the same declarations to refuse every end of every range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeySpec {
    /// Key in the file (units in the name).
    pub key: &'static str,
    /// Lowest accepted value, in the file's unit.
    pub lo: f64,
    /// Highest accepted value, in the file's unit.
    pub hi: f64,
    /// The file's unit ("" for dimensionless values).
    pub unit: &'static str,
    /// What the value is, for messages.
    pub what: &'static str,
    /// Conversion of the file's value to SI.
    pub scale: Scale,
}

impl KeySpec {
    /// A key allowed in [lo, hi] of `unit`.
    pub const fn new(
        key: &'static str,
        lo: f64,
        hi: f64,
        unit: &'static str,
        what: &'static str,
        scale: Scale,
    ) -> KeySpec {
        KeySpec {
            key,
            lo,
            hi,
            unit,
            what,
            scale,
        }
    }

    /// `x` (in the file's unit) in SI.
    pub fn to_si(&self, x: f64) -> f64 {
        match self.scale {
            Scale::Same => x,
            Scale::Times(f) => x * f,
            Scale::Per(f) => x / f,
        }
    }

    /// `si` in the file's unit (the inverse of [`KeySpec::to_si`]), for messages.
    pub fn from_si(&self, si: f64) -> f64 {
        match self.scale {
            Scale::Same => si,
            Scale::Times(f) => si / f,
            Scale::Per(f) => si * f,
        }
    }

    /// The accepted range in SI, [to_si(lo), to_si(hi)]. The conversion is a product or quotient
    /// by a positive constant, which rounding keeps monotonic, so every file value in [lo, hi]
    /// lands in this range.
    pub fn si_range(&self) -> (f64, f64) {
        (self.to_si(self.lo), self.to_si(self.hi))
    }

    /// Whether the SI value `si` is finite and in [`KeySpec::si_range`].
    pub fn accepts(&self, si: f64) -> bool {
        let (lo, hi) = self.si_range();
        Interval::closed(lo, hi).contains(si)
    }

    /// `Ok` if the SI value `si` is in [`KeySpec::si_range`], else the [`ParamError`] for `key`,
    /// the value printed in the key's unit.
    pub fn check_si(&self, key: impl fmt::Display, si: f64) -> Result<(), ParamError> {
        if self.accepts(si) {
            Ok(())
        } else {
            Err(ParamError {
                key: key.to_string(),
                value: format_number(self.from_si(si)),
                allowed: self.allowed(),
            })
        }
    }

    /// The range as printed in messages: `in [lo, hi] unit (what)`.
    pub fn allowed(&self) -> String {
        allowed(Interval::closed(self.lo, self.hi), self.unit, self.what)
    }
}

/// `x` for messages, `%g`-style: rounded to 12 significant digits, then printed in its shortest
/// form, so that `0.1 * 192.0` reads `19.2`; in exponent form (`1e308`, `5e-324`, `1.1883e-6`)
/// when |x| ≥ 1e9 or 0 < |x| < 1e-4, so that no number takes more than about 20 characters.
pub fn format_number(x: f64) -> String {
    let rounded: f64 = format!("{x:.11e}").parse().unwrap_or(x);
    let a = rounded.abs();
    if a.is_finite() && a != 0.0 && !(1e-4..1e9).contains(&a) {
        format!("{rounded:e}")
    } else {
        format!("{rounded}")
    }
}

/// `range unit (what)` as an error message prints what is allowed: `in [0.2, 1.1] m (cylinder
/// bore)`; `unit` is omitted when empty.
pub fn allowed(range: Interval, unit: &str, what: &str) -> String {
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    format!("{range}{unit} ({what})")
}

/// A parameter value outside its declared range, found by [`Ranged::validate`]: the dotted study
/// key it comes from, the value in the key's unit, and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{key} = {value}: allowed: {allowed}")]
pub struct ParamError {
    /// Dotted study key, e.g. `engine.bore_m` or `condition.laden.wake_fraction`.
    pub key: String,
    /// The value in the key's (file) unit, as [`format_number`] prints it.
    pub value: String,
    /// What would have been accepted, as the study file's refusal prints it.
    pub allowed: String,
}

/// The range of one study key whose bounds depend on other values (a speed reference on
/// n_MCR, a draft on L_pp), are open, or admit only whole numbers (a count), declared once: the
/// study's checker (`crate::study::input::Checker::rule`) and the plant's validation
/// ([`Rule::check`]) test and print the same range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rule {
    /// Key in the file (units in the name).
    pub key: &'static str,
    /// The accepted range, in the file's unit.
    pub range: Interval,
    /// The file's unit ("" for dimensionless values and counts).
    pub unit: &'static str,
    /// What the value is, for messages.
    pub what: &'static str,
    /// Whether only whole numbers are accepted (counts).
    pub whole: bool,
}

impl Rule {
    /// A value of `key` in [lo, hi] of `unit`.
    pub const fn closed(
        key: &'static str,
        lo: f64,
        hi: f64,
        unit: &'static str,
        what: &'static str,
    ) -> Rule {
        Rule {
            key,
            range: Interval::closed(lo, hi),
            unit,
            what,
            whole: false,
        }
    }

    /// A count `key`: a whole number in [lo, hi].
    pub const fn count(key: &'static str, lo: f64, hi: f64, what: &'static str) -> Rule {
        Rule {
            key,
            range: Interval::closed(lo, hi),
            unit: "",
            what,
            whole: true,
        }
    }

    /// What the rule accepts, as both checks print it: `an integer in [3, 14] (…)` for a count,
    /// else as [`allowed`].
    pub fn allowed(&self) -> String {
        if self.whole {
            format!("an integer {} ({})", self.range, self.what)
        } else {
            allowed(self.range, self.unit, self.what)
        }
    }

    /// Whether `value` (in the file's unit) is accepted.
    pub fn accepts(&self, value: f64) -> bool {
        self.range.contains(value) && (!self.whole || value.fract() == 0.0)
    }

    /// `Ok` if `value` (in the file's unit) is accepted, else the [`ParamError`] for
    /// `table.key`.
    pub fn check(&self, table: &str, value: f64) -> Result<(), ParamError> {
        if self.accepts(value) {
            Ok(())
        } else {
            Err(ParamError {
                key: format!("{table}.{}", self.key),
                value: format_number(value),
                allowed: self.allowed(),
            })
        }
    }
}

/// One range-checked field of a parameter struct `T`: its key declaration and where its SI value
/// lives, declared once in the struct's [`Ranged::FIELDS`].
#[derive(Debug, Clone, Copy)]
pub struct Field<T> {
    /// The study key's declaration (range, unit, meaning, conversion to SI).
    pub spec: &'static KeySpec,
    /// The field's value \[SI\].
    pub get: fn(&T) -> f64,
    /// Sets the field's value \[SI\] (tests push each field outside its range).
    pub set: fn(&mut T, f64),
}

impl<T> Field<T> {
    /// `Ok` if the field of `item` is in its declared range, else the [`ParamError`] for
    /// `table.key`, the value printed in the key's unit.
    pub fn check(&self, table: &str, item: &T) -> Result<(), ParamError> {
        self.spec
            .check_si(format_args!("{table}.{}", self.spec.key), (self.get)(item))
    }
}

/// A parameter struct that owns its validation: its fields with fixed ranges, declared once in
/// [`Ranged::FIELDS`], and the ranges that depend on its other fields ([`Ranged::dependent`]).
pub trait Ranged: Sized + 'static {
    /// Every field with a fixed range, in study-file order.
    const FIELDS: &'static [Field<Self>];

    /// The study table the struct's keys are read from (`engine`, `condition.laden`).
    fn table(&self) -> String;

    /// The checks of ranges that depend on other fields of the struct (none by default).
    fn dependent(&self) -> Result<(), ParamError> {
        Ok(())
    }

    /// Every field against its declared range, then [`Ranged::dependent`]; the first value out
    /// of range is the error.
    fn validate(&self) -> Result<(), ParamError> {
        let table = self.table();
        for field in Self::FIELDS {
            field.check(&table, self)?;
        }
        self.dependent()
    }
}
