//! The continuous design variables, each declared once (the "X-macro" pattern).
//!
//! [`for_each_design_variable!`] holds one entry per variable with everything every consumer
//! needs, and hands the whole list to a consumer macro, which generates its own struct or table
//! from it:
//!
//! * `study::raw` — the `RawDesign` field under the study key `raw` (a required `RawVar`, or an
//!   `Option<RawVar>` for an optional variable);
//! * `study` — the [`DesignSpace`](super::DesignSpace) field `space` and its documentation;
//! * `study::validate::design` — the key's validation in its domain (the [`KeySpec`] `domain`
//!   of `crate::params` and the `resolution`; an optional variable's `default`, in the file
//!   unit, when the study does not declare it) and the `[design]` list of the study-key
//!   reference;
//! * `design` — the `Design` field `design` and its documentation, and the `Variable` of
//!   `design::VARIABLES` (table `column`, axis `label`, running-text `name`, title `symbol`,
//!   shown `decimals`, `apply` into the plant's parameters, the only assist `law` that uses it,
//!   the air `source` it belongs to: `Any`, `Bleed` or `Blower`, mapped by `design` to its
//!   `Source`), from which the search's unit box, the maps, tables, sweep axes, JSON records and
//!   labels follow.
//!
//! Required variables come first, in `[design]` order: the study's `assist_law` follows them
//! and the optional variables follow it, so the consumers keep the file's key order (the
//! allowed keys an unknown-key refusal lists, and which key's refusal comes first). Tokens of an
//! entry resolve where a consumer expands them; they name only `crate::params` and
//! `crate::model` items, the layers below `study`.
//!
//! [`KeySpec`]: crate::params::spec::KeySpec

/// Calls the macro `$consumer` with every continuous design variable's declaration:
/// `required: [{ … } …] optional: [{ … } …]`, each entry `{ raw, default (optional only),
/// space, space_doc, domain, resolution, design, design_doc, column, label, name, symbol,
/// decimals, apply, law, source }` in that order, every field followed by a comma (see the
/// module documentation for what each consumer makes of them).
macro_rules! for_each_design_variable {
    ($consumer:ident) => {
        $consumer! {
            required: [
                {
                    raw: d_pipe_m,
                    space: d_pipe,
                    space_doc: r"Pipe (and valve bore) diameter d_p \[m\] (MODEL.md §1.8).",
                    domain: crate::params::air::PIPE_DIAMETER_M,
                    resolution: 1e-3,
                    design: d_pipe_m,
                    design_doc: r"ALS pipe (and valve bore) diameter d_p \[m\].",
                    column: "d_pipe_m",
                    label: "pipe diameter d_p [m]",
                    name: "pipe diameter",
                    symbol: "d_p",
                    decimals: 3,
                    apply: |p, v| p.air.diameter = v,
                    law: None,
                    source: Any,
                }
                {
                    raw: bleed_limit,
                    space: bleed_limit,
                    space_doc: r"Bleed limit β_lim [-] (MODEL.md §4.3 item 8, §4.4).",
                    domain: crate::params::control::BLEED_LIMIT,
                    resolution: 1e-3,
                    design: bleed_limit,
                    design_doc: r"Bleed limit β_lim [-]: the bleed fraction of G_nom the ALS runs at (MODEL.md §4.4).",
                    column: "bleed_limit_frac",
                    label: "bleed limit β_lim [-]",
                    name: "bleed limit",
                    symbol: "β_lim",
                    decimals: 4,
                    apply: |p, v| p.limits.beta_lim = v,
                    law: None,
                    source: Bleed,
                }
                {
                    raw: assist_rating_kw,
                    space: assist_rating,
                    space_doc: r"Assist rating W_as,max \[W\] (MODEL.md §1.9.4).",
                    domain: crate::params::air::ASSIST_RATING_KW,
                    resolution: 1.0,
                    design: assist_rating_w,
                    design_doc: r"Turbocharger assist rating W_as,max \[W\].",
                    column: "assist_rating_kw",
                    label: "assist rating W_as,max [kW]",
                    name: "assist rating",
                    symbol: "W_as,max",
                    decimals: 1,
                    apply: |p, v| p.assist.w_as_max = v,
                    law: None,
                    source: Bleed,
                }
                {
                    raw: droop_gain_w_per_pa,
                    space: droop_gain,
                    space_doc: r"Droop gain K_d [W/Pa] (MODEL.md §1.9.4).",
                    domain: crate::params::air::DROOP_GAIN_W_PER_PA,
                    resolution: 0.01,
                    design: droop_gain_w_per_pa,
                    design_doc: r"Droop gain K_d [W/Pa].",
                    column: "droop_gain_w_per_pa",
                    label: "droop gain K_d [W/Pa]",
                    name: "droop gain",
                    symbol: "K_d",
                    decimals: 2,
                    apply: |p, v| p.assist.k_d = v,
                    law: Some(crate::model::assist::AssistLaw::Droop),
                    source: Bleed,
                }
            ]
            optional: [
                {
                    raw: blower_flow_frac,
                    default: crate::params::blower::DEFAULT_FLOW_FRAC,
                    space: blower_flow,
                    space_doc: r"Blower flow set point β_bl, fraction of G_nom [-] (MODEL.md §7.2); fixed at [`crate::params::blower::DEFAULT_FLOW_FRAC`] when the study does not declare it.",
                    domain: crate::params::blower::BLOWER_FLOW_FRAC,
                    resolution: 1e-3,
                    design: blower_flow_frac,
                    design_doc: r"Blower flow set point β_bl, fraction of G_nom [-] (MODEL.md §7.2).",
                    column: "blower_flow_frac",
                    label: "blower flow β_bl [-]",
                    name: "blower flow",
                    symbol: "β_bl",
                    decimals: 4,
                    apply: |p, v| p.blower.flow_frac = v,
                    law: None,
                    source: Blower,
                }
                {
                    raw: blower_rating_kw,
                    default: crate::params::blower::DEFAULT_RATING_KW,
                    space: blower_rating,
                    space_doc: r"Blower shaft rating W_bl,max \[W\] (MODEL.md §7.2); fixed at [`crate::params::blower::DEFAULT_RATING_KW`] when the study does not declare it.",
                    domain: crate::params::blower::BLOWER_RATING_KW,
                    resolution: 1.0,
                    design: blower_rating_w,
                    design_doc: r"Blower shaft rating W_bl,max \[W\] (MODEL.md §7.2).",
                    column: "blower_rating_kw",
                    label: "blower rating W_bl,max [kW]",
                    name: "blower rating",
                    symbol: "W_bl,max",
                    decimals: 1,
                    apply: |p, v| p.blower.rating = v,
                    law: None,
                    source: Blower,
                }
            ]
        }
    };
}

pub(crate) use for_each_design_variable;
