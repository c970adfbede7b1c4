//! The IMO operational carbon intensity indicator (CII) by its resolutions: ship types with their
//! reference lines (MEPC.353(78), G2, Table 1), the reduction factors Z (MEPC.338(76), G3,
//! Table 1, as amended by MEPC.400(83)), the rating boundaries (MEPC.354(78), G4, Table 1) and
//! the attained CII (MEPC.352(78), G1). Pure data and formulas: the profile-level emissions are in
//! [`crate::emissions`].

use serde::Serialize;

/// Grams per tonne.
const G_PER_T: f64 = 1e6;

/// Ship types of the CII with their reference-line and rating-boundary constants.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ShipType {
    /// Bulk carrier.
    BulkCarrier,
    /// Tanker.
    Tanker,
    /// Container ship.
    ContainerShip,
    /// General cargo ship.
    GeneralCargo,
}

/// The reference line of one ship type and size range: CII_ref = a · min(DWT, cap)^−c
/// (MEPC.353(78), Table 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceLine {
    /// Coefficient a [g CO₂/(t·nm) · t^c].
    pub a: f64,
    /// Exponent c [-].
    pub c: f64,
}

impl ShipType {
    /// Every ship type, in study-file order.
    pub const ALL: [ShipType; 4] = [
        ShipType::BulkCarrier,
        ShipType::Tanker,
        ShipType::ContainerShip,
        ShipType::GeneralCargo,
    ];

    /// The name in study files (`[regulation] ship_type`).
    pub fn name(self) -> &'static str {
        match self {
            ShipType::BulkCarrier => "bulk_carrier",
            ShipType::Tanker => "tanker",
            ShipType::ContainerShip => "container_ship",
            ShipType::GeneralCargo => "general_cargo",
        }
    }

    /// The capacity of the reference line \[t\] for a ship of `deadweight_t` (MEPC.353(78),
    /// Table 1): the DWT, but 279,000 t for bulk carriers of 279,000 DWT and above.
    pub fn capacity_t(self, deadweight_t: f64) -> f64 {
        match self {
            ShipType::BulkCarrier => deadweight_t.min(279_000.0),
            ShipType::Tanker | ShipType::ContainerShip | ShipType::GeneralCargo => deadweight_t,
        }
    }

    /// The reference-line constants for a ship of `deadweight_t` (MEPC.353(78), Table 1): bulk
    /// carrier 4745, 0.622; tanker 5247, 0.610; container ship 1984, 0.489; general cargo ship
    /// 31948, 0.792 from 20,000 DWT, 588, 0.3885 below.
    pub fn reference_line(self, deadweight_t: f64) -> ReferenceLine {
        let (a, c) = match self {
            ShipType::BulkCarrier => (4745.0, 0.622),
            ShipType::Tanker => (5247.0, 0.610),
            ShipType::ContainerShip => (1984.0, 0.489),
            ShipType::GeneralCargo if deadweight_t >= 20_000.0 => (31948.0, 0.792),
            ShipType::GeneralCargo => (588.0, 0.3885),
        };
        ReferenceLine { a, c }
    }

    /// The rating-boundary factors exp(d1)…exp(d4) on the required CII (MEPC.354(78),
    /// Table 1): bulk carrier 0.86, 0.94, 1.06, 1.18; tanker 0.82, 0.93, 1.08, 1.28; container
    /// ship 0.83, 0.94, 1.07, 1.19; general cargo ship 0.83, 0.94, 1.06, 1.19.
    pub fn boundary_factors(self) -> [f64; 4] {
        match self {
            ShipType::BulkCarrier => [0.86, 0.94, 1.06, 1.18],
            ShipType::Tanker => [0.82, 0.93, 1.08, 1.28],
            ShipType::ContainerShip => [0.83, 0.94, 1.07, 1.19],
            ShipType::GeneralCargo => [0.83, 0.94, 1.06, 1.19],
        }
    }

    /// The reference CII_ref = a · Capacity^−c [g CO₂/(t·nm)] (MEPC.353(78), §3 and Table 1).
    pub fn reference_cii(self, deadweight_t: f64) -> f64 {
        let line = self.reference_line(deadweight_t);
        line.a * self.capacity_t(deadweight_t).powf(-line.c)
    }
}

/// First and last year with a reduction factor Z ([`reduction_factor_percent`]).
pub const CII_YEARS: (u16, u16) = (2023, 2030);

/// The reduction factor Z [%] of `year` relative to the 2019 reference line (MEPC.338(76), G3,
/// Table 1, as amended by MEPC.400(83)): 5, 7, 9, 11 for 2023–2026 (MEPC.338(76)); 13.625,
/// 16.25, 18.875, 21.5 for 2027–2030 (MEPC.400(83)); `None` for other years (not in the
/// resolutions).
pub fn reduction_factor_percent(year: u16) -> Option<f64> {
    match year {
        2023 => Some(5.0),
        2024 => Some(7.0),
        2025 => Some(9.0),
        2026 => Some(11.0),
        2027 => Some(13.625),
        2028 => Some(16.25),
        2029 => Some(18.875),
        2030 => Some(21.5),
        _ => None,
    }
}

/// An operational carbon intensity rating (MEPC.354(78), §4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub enum Rating {
    /// Major superior: below the superior boundary.
    A,
    /// Minor superior.
    B,
    /// Moderate.
    C,
    /// Minor inferior.
    D,
    /// Inferior: at or above the inferior boundary.
    E,
}

impl Rating {
    /// The letter.
    pub fn letter(self) -> &'static str {
        match self {
            Rating::A => "A",
            Rating::B => "B",
            Rating::C => "C",
            Rating::D => "D",
            Rating::E => "E",
        }
    }
}

/// The rating boundaries [g CO₂/(t·nm)]: exp(d_i) · CII_req (MEPC.354(78), §3).
pub fn boundaries(ship: ShipType, required: f64) -> [f64; 4] {
    ship.boundary_factors().map(|f| f * required)
}

/// The rating of an attained CII against the boundaries of the required CII (MEPC.354(78), §4):
/// A if attained < superior boundary, B below the lower, C below the upper, D below the
/// inferior boundary, else E.
pub fn rating(ship: ShipType, attained: f64, required: f64) -> Rating {
    let [d1, d2, d3, d4] = boundaries(ship, required);
    if attained < d1 {
        Rating::A
    } else if attained < d2 {
        Rating::B
    } else if attained < d3 {
        Rating::C
    } else if attained < d4 {
        Rating::D
    } else {
        Rating::E
    }
}

/// The attained CII = M_CO₂ / (DWT · D) [g CO₂/(t·nm)] of `co2_t` tonnes of CO₂ over
/// `distance_nm` (MEPC.352(78), §5); 0 when nothing was sailed.
pub fn attained_cii(co2_t: f64, deadweight_t: f64, distance_nm: f64) -> f64 {
    let work = deadweight_t * distance_nm;
    if work > 0.0 {
        co2_t * G_PER_T / work
    } else {
        0.0
    }
}
