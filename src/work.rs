//! Work budgets: what one run may cost, estimated before any work from what it will compute, and
//! refused past the documented budget unless the user asks for a long run (`--allow-long`).
//!
//! A count of evaluations says little about their cost: one design over a 10,000-bin profile costs
//! as much as 500 over a 19-bin one, and a transient of a day with 200 pipe nodes as thousands of
//! 600 s runs with 20. So each workflow estimates its work in the units it is made of (profile
//! bins × designs × samples; integrator steps and output samples × pipe nodes; bytes held and
//! written), priced by per-unit costs measured on the project's 2-core CI machine, and the
//! estimate is checked against [`BUDGET`] here. The estimate does not depend on the thread count
//! (so neither does whether a run is accepted): time is counted in core-seconds and divided by
//! the [`Budget::cores`] of the reference machine, and memory is counted as if every parallel
//! part were in flight at once.

/// The budget of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Wall time on the reference machine \[s\].
    pub wall_s: f64,
    /// Cores of the reference machine over which the core-seconds of an estimate are spread.
    pub cores: f64,
    /// Memory held at once \[bytes\].
    pub memory_bytes: f64,
    /// Bytes written to the output folder.
    pub output_bytes: f64,
}

/// The documented budget: 10 minutes on 2 cores, 2 GB held and 2 GB written.
pub const BUDGET: Budget = Budget {
    wall_s: 600.0,
    cores: 2.0,
    memory_bytes: 2e9,
    output_bytes: 2e9,
};

/// Most worker threads of a run (`--threads`, `RAYON_NUM_THREADS`), and so most parallel parts
/// in flight at once in a memory estimate.
pub const MAX_THREADS: usize = 256;

/// The command-line flag that lifts the budget.
pub const ALLOW_LONG: &str = "--allow-long";

/// The estimated cost of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// Computing time [core-seconds].
    pub cpu_s: f64,
    /// Memory held at once, at most \[bytes\].
    pub memory_bytes: f64,
    /// Bytes written.
    pub output_bytes: f64,
    /// What the work is, in its own units (`12 scenarios × 86400 s × 200 pipe nodes`).
    pub what: String,
}

impl Estimate {
    /// The wall time of the estimate on the reference machine of `budget` \[s\].
    pub fn wall_s(&self, budget: &Budget) -> f64 {
        self.cpu_s / budget.cores
    }

    /// `Ok` if the estimate is within `budget` or `allow_long` is set; else the refusal, naming
    /// the work, the estimate, the budget and [`ALLOW_LONG`].
    pub fn check(&self, budget: &Budget, allow_long: bool) -> Result<(), String> {
        let wall = self.wall_s(budget);
        let over = wall > budget.wall_s
            || self.memory_bytes > budget.memory_bytes
            || self.output_bytes > budget.output_bytes;
        if !over || allow_long {
            return Ok(());
        }
        Err(format!(
            "{}: estimated {} on {} cores, {} held and {} written; the budget of one run is {}, \
             {} held and {} written: give {ALLOW_LONG} to run it anyway, or make it smaller",
            self.what,
            duration_text(wall),
            budget.cores,
            bytes_text(self.memory_bytes),
            bytes_text(self.output_bytes),
            duration_text(budget.wall_s),
            bytes_text(budget.memory_bytes),
            bytes_text(budget.output_bytes),
        ))
    }
}

/// `s` seconds as a person reads them: `45 s`, `12 min`, `35.2 h`, `3.1e5 h`.
pub fn duration_text(s: f64) -> String {
    if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 7200.0 {
        format!("{:.0} min", s / 60.0)
    } else if s < 3.6e8 {
        format!("{:.1} h", s / 3600.0)
    } else {
        format!("{:.1e} h", s / 3600.0)
    }
}

/// `b` bytes in decimal units: `512 B`, `14 MB`, `3.9 GB`, `1.2e3 GB`.
pub fn bytes_text(b: f64) -> String {
    if b < 1e3 {
        format!("{b:.0} B")
    } else if b < 1e6 {
        format!("{:.0} kB", b / 1e3)
    } else if b < 1e9 {
        format!("{:.0} MB", b / 1e6)
    } else if b < 1e12 {
        format!("{:.1} GB", b / 1e9)
    } else {
        format!("{:.1e} GB", b / 1e9)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn estimate(cpu_s: f64, memory_bytes: f64, output_bytes: f64) -> Estimate {
        Estimate {
            cpu_s,
            memory_bytes,
            output_bytes,
            what: "work".into(),
        }
    }

    /// Each part of the budget refuses on its own, the refusal names the estimate, the budget and
    /// the flag, and the flag lifts it.
    #[test]
    fn each_part_of_the_budget_refuses_and_the_flag_lifts_it() {
        assert!(estimate(1200.0, 2e9, 2e9).check(&BUDGET, false).is_ok());
        for e in [
            estimate(1201.0, 0.0, 0.0),
            estimate(0.0, 2.1e9, 0.0),
            estimate(0.0, 0.0, 3.9e9),
        ] {
            let msg = e.check(&BUDGET, false).unwrap_err();
            assert!(msg.starts_with("work: estimated "), "{msg}");
            assert!(
                msg.contains("the budget of one run is 10 min, 2.0 GB held and 2.0 GB written"),
                "{msg}"
            );
            assert!(msg.contains("give --allow-long"), "{msg}");
            assert!(e.check(&BUDGET, true).is_ok());
        }
        let msg = estimate(126_000.0, 1e6, 3.9e9)
            .check(&BUDGET, false)
            .unwrap_err();
        assert!(
            msg.contains("estimated 17.5 h on 2 cores, 1 MB held and 3.9 GB written"),
            "{msg}"
        );
    }

    #[test]
    fn durations_and_sizes_read_short() {
        assert_eq!(duration_text(45.2), "45 s");
        assert_eq!(duration_text(660.0), "11 min");
        assert_eq!(duration_text(126_000.0), "35.0 h");
        assert_eq!(duration_text(1e300), "2.8e296 h");
        assert_eq!(bytes_text(3.9e9), "3.9 GB");
        assert_eq!(bytes_text(1.4e7), "14 MB");
        assert_eq!(bytes_text(1e300), "1.0e291 GB");
    }
}
