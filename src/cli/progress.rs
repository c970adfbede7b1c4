//! Progress on standard error for runs longer than a moment (indicatif): a spinner with the
//! elapsed time and the current phase for open-ended work (the optimiser's searches, whose number
//! of evaluations is not known in advance), and a bar with counts, unit, elapsed time and ETA
//! where the amount of work is known (scenarios of `simulate --all`). Drawn only when standard
//! error is a terminal and the output is not JSON; indicatif fits the line to the terminal width.

use std::io::IsTerminal;
use std::time::Duration;

use indicatif::{ProgressBar, ProgressStyle};

/// Redraw interval of a spinner [ms]: smooth without measurable cost.
const TICK_MS: u64 = 120;

/// Whether progress is drawn: standard error is a terminal and `quiet` is off.
pub fn shown(quiet: bool) -> bool {
    !quiet && std::io::stderr().is_terminal()
}

/// A spinner `⠋ [00:00:07] phase…` (hidden unless `show`).
pub fn spinner(show: bool) -> ProgressBar {
    if !show {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new_spinner();
    if let Ok(style) = ProgressStyle::with_template("{spinner} [{elapsed_precise}] {wide_msg}") {
        bar.set_style(style);
    }
    bar.enable_steady_tick(Duration::from_millis(TICK_MS));
    bar
}

/// A bar `[00:00:03] ████░░░░ 3/8 scenarios (ETA 5s) what` over `total` items of `unit`
/// (hidden unless `show`).
pub fn counter(show: bool, total: u64, unit: &str) -> ProgressBar {
    if !show {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(total);
    let template = format!(
        "[{{elapsed_precise}}] {{bar:30}} {{pos}}/{{len}} {unit} (ETA {{eta}}) {{wide_msg}}"
    );
    if let Ok(style) = ProgressStyle::with_template(&template) {
        bar.set_style(style);
    }
    bar.enable_steady_tick(Duration::from_millis(TICK_MS));
    bar
}
