//! The §4.3 limits of a steady point: their names, kinds and the envelope among them.

/// A §4.3 limit of a steady point, serialised (and shown) under its MODEL.md §4.3 name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Limit {
    /// Item 1: AFR ≥ AFR_min.
    AfrMin,
    /// Item 2: T_exh ≤ T_exh,max.
    TExhMax,
    /// Item 3: P_s ≥ P_ref − ΔP_s,max.
    ScavengeDeficit,
    /// Item 4: Q_e within the torque limit.
    TorqueLimit,
    /// Item 5: P_B ≤ P_MCR.
    PowerLimit,
    /// Item 5: n ≤ n_max.
    Overspeed,
    /// Item 6: the valve outlet pressure below P_s.
    ValvePressure,
    /// Item 6: a valve opening u_v ≤ 1 passes the flow.
    ValveOpening,
    /// Item 7: pipe outlet velocity ≤ u_max.
    PipeVelocity,
    /// Item 8: β ≤ β_lim.
    BleedLimit,
    /// Item 9: W_as ≥ 0.
    AssistNegative,
    /// Item 9: W_as ≤ W_as,max.
    AssistRating,
    /// The engine balance converged (a point that did not is reported under this name).
    Converged,
    /// Item 10: 0 ≤ J ≤ J_max, the open-water data's range.
    AdvanceRatio,
    /// Item 11: F_p ≤ F_max.
    FuelRack,
    /// Item 11: n ≥ n_min.
    Underspeed,
    /// MODEL.md §7.2: the blower's pressure ratio P_bl/P_a ≤ π_bl,max (blower points only).
    BlowerPressureRatio,
}

impl Limit {
    /// Every limit, in the order they are checked.
    pub const ALL: [Limit; 17] = [
        Limit::AfrMin,
        Limit::TExhMax,
        Limit::ScavengeDeficit,
        Limit::TorqueLimit,
        Limit::PowerLimit,
        Limit::Overspeed,
        Limit::ValvePressure,
        Limit::ValveOpening,
        Limit::PipeVelocity,
        Limit::BleedLimit,
        Limit::AssistNegative,
        Limit::AssistRating,
        Limit::Converged,
        Limit::AdvanceRatio,
        Limit::FuelRack,
        Limit::Underspeed,
        Limit::BlowerPressureRatio,
    ];

    /// The limits a profile bin's β = 0 baseline must itself satisfy (§4.3 items 4, 5, 10, 11):
    /// a bin whose baseline breaks one of them is outside the engine envelope.
    pub const ENVELOPE: [Limit; 7] = [
        Limit::TorqueLimit,
        Limit::PowerLimit,
        Limit::Overspeed,
        Limit::Converged,
        Limit::AdvanceRatio,
        Limit::FuelRack,
        Limit::Underspeed,
    ];

    /// The MODEL.md §4.3 name, as in every output.
    pub fn name(self) -> &'static str {
        match self {
            Limit::AfrMin => "afr_min",
            Limit::TExhMax => "t_exh_max",
            Limit::ScavengeDeficit => "scavenge_deficit",
            Limit::TorqueLimit => "torque_limit",
            Limit::PowerLimit => "power_limit",
            Limit::Overspeed => "overspeed",
            Limit::ValvePressure => "valve_pressure",
            Limit::ValveOpening => "valve_opening",
            Limit::PipeVelocity => "pipe_velocity",
            Limit::BleedLimit => "bleed_limit",
            Limit::AssistNegative => "assist_negative",
            Limit::AssistRating => "assist_rating",
            Limit::Converged => "converged",
            Limit::AdvanceRatio => "advance_ratio",
            Limit::FuelRack => "fuel_rack",
            Limit::Underspeed => "underspeed",
            Limit::BlowerPressureRatio => "blower_pressure_ratio",
        }
    }

    /// The names of `limits`, in their order.
    pub fn names(limits: &[Limit]) -> Vec<String> {
        limits.iter().map(|l| l.name().to_string()).collect()
    }
}

impl std::fmt::Display for Limit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl PartialEq<str> for Limit {
    fn eq(&self, other: &str) -> bool {
        self.name() == other
    }
}

impl serde::Serialize for Limit {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}
