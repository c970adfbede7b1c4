//! Report output: tables (CSV and Parquet, via polars) and figures (PNG and SVG, via plotters),
//! every file written atomically into an output directory checked before any work starts.
//!
//! Typical use: [`crate::outdir::OutDir::claim`] before any work, then [`crate::outdir::OutDir::publish`] with a build that
//! calls [`write_table`] / [`render`] / [`render_bars`] / [`render_heatmap`] for each output.

pub mod bins_section;
pub mod digits;
pub mod emissions_section;
pub mod evaluation;
pub mod evaluation_figures;
pub mod exploration;
pub mod figure;
pub mod limit_prices_figure;
pub mod margins_section;
pub mod optimise_figures;
pub mod optimise_json;
pub mod optimise_report;
pub mod optimise_tables;
pub mod provenance;
pub mod regulation_section;
pub mod ship_section;
pub mod supply_section;
pub mod table;
pub mod transient_report;
pub mod transient_table;
pub mod uncertainty_figures;
pub mod uncertainty_section;

pub use figure::{
    render, render_bars, render_heatmap, render_heatmap_with, render_tornado, BarChart, BarGroup,
    Colour, Draw, Figure, Heatmap, MapExtras, MapMark, Marker, Panel, Series, SeriesStyle, Stroke,
    Tornado, TornadoRow,
};
pub use table::{frame, write_table, write_table_with_metadata, Column};
