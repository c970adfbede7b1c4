//! An ALS design: the values of the optimiser's design variables, and the plant they make.
//!
//! The controller gains of the ship-speed loop and of the bypass-valve loop (MODEL.md §1.9) are
//! part of a design too (control co-design): they do not enter the steady equations — in a
//! steady state every controller sits at its set point, whatever its gains (§1.12) — so the
//! annual saving and the capital cost do not depend on them; only the transient limits of §4.5
//! do. The optimiser therefore chooses them per candidate design in its transient gate
//! (`optimise::gains`), within the bounds a study gives in `[design]`.

use serde::Serialize;

use crate::model::assist::AssistLaw;
use crate::model::blower::AirSupply;
use crate::params::gains::{Gains, GAINS};
use crate::params::spec::{KeySpec, ParamError};
use crate::params::Plant;
use crate::study::{for_each_design_variable, DesignSpace, DesignVar, Study};
use crate::units::W_PER_KW;

/// Which air source a design variable belongs to (MODEL.md §7.2, §7.3): a design of a supply
/// without that source keeps the variable at its start value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// Every supply (the pipe and injectors).
    Any,
    /// The bleed valve and the turbocharger assist (bleed and hybrid).
    Bleed,
    /// The dedicated blower (blower and hybrid).
    Blower,
}

/// One continuous design variable, declared once: its key, label and file unit, where it lives
/// in a [`Design`], in the study's [`DesignSpace`] and in the [`Plant`], and which assist law
/// uses it. The design space, the search's unit box and cache keys, the maps, tables, sweep
/// axes and labels are all derived from [`VARIABLES`].
#[derive(Debug, Clone, Copy)]
pub struct Variable {
    /// Key in tables, sweep axes and the terminal, with the file unit in its name.
    pub key: &'static str,
    /// Column name in the report tables (units in the name, `_frac` for a fraction).
    pub column: &'static str,
    /// Axis label with the display (file) unit.
    pub label: &'static str,
    /// Name in running text ("pipe diameter").
    pub name: &'static str,
    /// Symbol in figure titles ("d_p").
    pub symbol: &'static str,
    /// The variable's physical domain, its file unit and its conversion to SI, declared once in
    /// `crate::params` (where `Plant::validate` checks the same domain).
    pub domain: &'static KeySpec,
    /// Decimals shown in text, titles and summary tables, in the file unit.
    pub decimals: usize,
    /// Value in a [`Design`] \[SI\].
    pub get: fn(&Design) -> f64,
    /// Sets the value in a [`Design`] \[SI\].
    pub set: fn(&mut Design, f64),
    /// Its bounds and start in the study's design space.
    pub space: fn(&DesignSpace) -> &DesignVar,
    /// Its bounds and start in the study's design space, to change them.
    pub space_mut: fn(&mut DesignSpace) -> &mut DesignVar,
    /// Puts the value into the plant's parameters.
    pub apply: fn(&mut Plant, f64),
    /// The only assist law that uses the variable (`None`: every law); for other laws it stays
    /// at its start value.
    pub law: Option<AssistLaw>,
    /// The air source the variable belongs to; for supplies without it the variable stays at
    /// its start value.
    pub source: Source,
}

impl Variable {
    /// File unit in running text and titles ("" for a fraction): the domain's unit.
    pub fn unit(&self) -> &'static str {
        self.domain.unit
    }

    /// SI units per file unit (1e3 for a rating in kW); values are shown in file units.
    pub fn si_per_file(&self) -> f64 {
        self.domain.to_si(1.0)
    }

    /// `si` in the file unit, for tables, JSON and sweep axes: si / (SI per file unit).
    pub fn to_file(&self, si: f64) -> f64 {
        si / self.si_per_file()
    }

    /// A value in the file unit with the declared decimals ("0.496").
    pub fn shown(&self, file: f64) -> String {
        format!("{:.*}", self.decimals, file)
    }

    /// `head`, a value in the file unit and the unit: "d_p 0.496 m", "bleed limit 0.1323".
    fn with_value(&self, head: &str, file: f64) -> String {
        let value = self.shown(file);
        let unit = self.unit();
        if unit.is_empty() {
            format!("{head} {value}")
        } else {
            format!("{head} {value} {unit}")
        }
    }

    /// A value in the file unit in running text: "pipe diameter 0.496 m".
    pub fn text(&self, file: f64) -> String {
        self.with_value(self.name, file)
    }

    /// A value in the file unit in a figure title: "d_p 0.496 m".
    pub fn brief(&self, file: f64) -> String {
        self.with_value(self.symbol, file)
    }

    /// Whether a design of law `law` uses the variable ([`Variable::law`]).
    pub fn used_by(&self, law: AssistLaw) -> bool {
        self.law.is_none_or(|l| l == law)
    }

    /// Whether a design of air supply `supply` uses the variable ([`Variable::source`]).
    pub fn used_by_supply(&self, supply: AirSupply) -> bool {
        match self.source {
            Source::Any => true,
            Source::Bleed => supply.has_bleed(),
            Source::Blower => supply.has_blower(),
        }
    }

    /// `si` in the file unit for figures and maps, as si · (file units per SI unit).
    pub fn display(&self, si: f64) -> f64 {
        si * self.si_per_file().recip()
    }
}

/// Generates [`N_VARIABLES`], [`VARIABLES`], [`Design`] and [`Design::from_values`] from the
/// declarations of [`for_each_design_variable!`], in declaration order.
macro_rules! design_variables {
    (required: [$($required:tt)*] optional: [$($optional:tt)*]) => {
        design_variables! { $($required)* $($optional)* }
    };
    ($({
        raw: $raw:ident,
        $(default: $default:expr,)?
        space: $space:ident,
        space_doc: $space_doc:literal,
        domain: $domain:path,
        resolution: $resolution:expr,
        design: $design:ident,
        design_doc: $design_doc:literal,
        column: $column:literal,
        label: $label:literal,
        name: $name:literal,
        symbol: $symbol:literal,
        decimals: $decimals:literal,
        apply: $apply:expr,
        law: $law:expr,
        source: $source:ident,
    })*) => {
        /// Number of continuous design variables ([`VARIABLES`]).
        pub const N_VARIABLES: usize = [$(stringify!($raw)),*].len();

        /// The continuous design variables, in [`Design`] order (MODEL.md §1.8, §4.3, §1.9.4,
        /// §7.2).
        pub const VARIABLES: [Variable; N_VARIABLES] = [$(
            Variable {
                key: stringify!($raw),
                column: $column,
                label: $label,
                name: $name,
                symbol: $symbol,
                domain: &$domain,
                decimals: $decimals,
                get: |d| d.$design,
                set: |d, v| d.$design = v,
                space: |s| &s.$space,
                space_mut: |s| &mut s.$space,
                apply: $apply,
                law: $law,
                source: Source::$source,
            },
        )*];

        /// One point of the design space (the study's `[design]` variables), SI. Serialised
        /// with file-boundary units under the table column names, which carry them
        /// ([`Variable::column`], `GainVar::column`): `d_pipe_m`, `bleed_limit_frac`,
        /// `assist_rating_kw`, …, `assist_law`, `air_supply`, `speed_kp_pu`, … — the same names
        /// and values as a designs table row.
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct Design {
            $(
                #[doc = $design_doc]
                pub $design: f64,
            )*
            /// Assist law.
            pub assist_law: AssistLaw,
            /// Where the ALS air comes from (MODEL.md §7.2, §7.3).
            pub air_supply: AirSupply,
            /// Controller gains (the study's `[controllers]` values unless the optimiser
            /// retuned them).
            pub gains: Gains,
        }

        impl Design {
            /// The design of variable values `v` \[SI\], assist law `law`, air supply
            /// `air_supply` and controller gains `gains`.
            pub fn from_values(
                v: [f64; N_VARIABLES],
                assist_law: AssistLaw,
                air_supply: AirSupply,
                gains: Gains,
            ) -> Design {
                let mut d = Design {
                    $($design: 0.0,)*
                    assist_law,
                    air_supply,
                    gains,
                };
                for (var, x) in VARIABLES.iter().zip(v) {
                    (var.set)(&mut d, x);
                }
                d
            }
        }
    };
}

for_each_design_variable!(design_variables);

impl Serialize for Design {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(N_VARIABLES + 2 + GAINS.len()))?;
        for v in &VARIABLES {
            m.serialize_entry(v.column, &v.to_file((v.get)(self)))?;
        }
        m.serialize_entry("assist_law", self.assist_law.name())?;
        m.serialize_entry("air_supply", self.air_supply.name())?;
        for g in &GAINS {
            m.serialize_entry(g.column, &(g.get)(&self.gains))?;
        }
        m.end()
    }
}

/// Variable values in file units (`[f64; N_VARIABLES]`, [`VARIABLES`] order) in running text,
/// `", "`-joined: "pipe diameter 0.496 m, bleed limit 0.1323, assist rating 220.2 kW, droop
/// gain 7.17 W/Pa" ([`Variable::text`]), of the variables a design of `supply` uses.
pub fn variables_text(file: &[f64; N_VARIABLES], supply: AirSupply) -> String {
    VARIABLES
        .iter()
        .zip(file)
        .filter(|(v, _)| v.used_by_supply(supply))
        .map(|(v, &x)| v.text(x))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A design's variable values in file units ([`Variable::to_file`]) under their table column
/// names ([`Variable::column`]), in [`VARIABLES`] order; serialised as a map, so that a table
/// row can `#[serde(flatten)]` them (`report::table::serialize`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct VariableColumns(pub [f64; N_VARIABLES]);

impl VariableColumns {
    /// The file values of `design`.
    pub fn of(design: &Design) -> VariableColumns {
        VariableColumns(VARIABLES.map(|v| v.to_file((v.get)(design))))
    }
}

impl Serialize for VariableColumns {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(N_VARIABLES))?;
        for (v, x) in VARIABLES.iter().zip(&self.0) {
            m.serialize_entry(v.column, x)?;
        }
        m.end()
    }
}

impl Design {
    /// The continuous variables in running text ([`variables_text`]).
    pub fn variables_text(&self) -> String {
        variables_text(&VariableColumns::of(self).0, self.air_supply)
    }

    /// The values of the continuous variables \[SI\], in [`VARIABLES`] order.
    pub fn values(&self) -> [f64; N_VARIABLES] {
        VARIABLES.map(|v| (v.get)(self))
    }

    /// The study's start design (the `start` values of `[design]`, the `[controllers]` gains).
    pub fn start(study: &Study) -> Design {
        let d = &study.design;
        Design::from_values(
            VARIABLES.map(|v| (v.space)(d).start),
            d.assist_law.start,
            d.air_supply.start,
            Gains::of(&study.plant.controllers),
        )
    }

    /// Capital cost \[USD\] (MODEL.md §7.3): the study's fixed cost and pipe once, the assist
    /// rating where the supply has the bleed and assist, the blower rating at the `[blower]` cost
    /// per kW where it has the blower.
    pub fn capital_usd(&self, study: &Study) -> f64 {
        let assist = if self.air_supply.has_bleed() {
            self.assist_rating_w
        } else {
            0.0
        };
        let base = study
            .economics
            .capital_cost(study.plant.air.length, self.d_pipe_m, assist);
        if self.air_supply.has_blower() {
            base + study.plant.blower.cost_usd_per_kw * self.blower_rating_w / W_PER_KW
        } else {
            base
        }
    }

    /// The plant with this design's values in place of the study's start values, validated
    /// again ([`Plant::validate`]): a design value outside its variable's domain or a gain
    /// outside its key's range is refused, not computed with.
    pub fn apply(&self, plant: &Plant) -> Result<Plant, ParamError> {
        let mut p = plant.clone();
        for v in &VARIABLES {
            (v.apply)(&mut p, (v.get)(self));
        }
        self.gains.apply(&mut p.controllers);
        p.validate()?;
        Ok(p)
    }
}
