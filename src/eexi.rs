//! The IMO technical efficiency indices EEDI (new ships) and EEXI (existing ships) by their
//! resolutions: the attained index (2022 EEDI calculation guidelines MEPC.364(79) and 2022 EEXI
//! calculation guidelines MEPC.350(78), §2.1, the same formula), the auxiliary power P_AE of
//! their §2.2.5.6, the capacity of their §2.2.3, and the required EEXI of MARPOL Annex VI
//! regulation 25 (EEDI reference line of regulation 24, Table 2; reduction factors of
//! regulation 25, Table 3, as amended by MEPC.328(76)). Pure data and formulas: the credit of
//! an air lubrication system computed from the plant is in `crate::regulation`.
//!
//! With one main engine, no shaft generator or motor (P_PTO = P_PTI = 0) and every correction
//! factor 1 (f_j, f_w, f_i, f_c, f_l, f_m: the guidelines' values for a bulk carrier, tanker,
//! container or general cargo ship without ice class, cubic or structural correction), the
//! attained index of MEPC.364(79)/MEPC.350(78) §2.1 reduces to
//!
//! EEXI = [P_ME C_F,ME SFC_ME + P_AE C_F,AE SFC_AE − f_eff P_eff C_F,ME SFC_ME] / (Capacity V_ref)
//!
//! in g CO₂/(t·nm) with powers in kW, SFC in g/kWh and V_ref in knots; P_eff is the innovative
//! main-engine technology's power reduction (MEPC.1/Circ.896, category B-1 for air lubrication,
//! f_eff = 1).

use crate::cii::ShipType;

/// Metres per nautical mile.
const M_PER_NM: f64 = 1852.0;
/// Grams per kilogram.
const G_PER_KG: f64 = 1e3;

/// The auxiliary engine power P_AE \[W\] of a ship whose main engines have a total MCR of
/// `mcr_w` \[W\] (MEPC.364(79) and MEPC.350(78), §2.2.5.6): 0.025 MCR + 250 kW from 10,000 kW
/// of MCR, 0.05 MCR below.
pub fn auxiliary_power(mcr_w: f64) -> f64 {
    if mcr_w >= 10_000e3 {
        0.025 * mcr_w + 250e3
    } else {
        0.05 * mcr_w
    }
}

/// The capacity \[t\] of the attained index for a ship of `deadweight_t` (MEPC.364(79) §2.2.3):
/// the deadweight, but 70 % of it for container ships.
pub fn capacity_t(ship: ShipType, deadweight_t: f64) -> f64 {
    match ship {
        ShipType::ContainerShip => 0.7 * deadweight_t,
        ShipType::BulkCarrier | ShipType::Tanker | ShipType::GeneralCargo => deadweight_t,
    }
}

/// The EEDI reference line value a · b^−c [g CO₂/(t·nm)] (MARPOL Annex VI regulation 24,
/// Table 2, as amended by MEPC.328(76)): bulk carrier 961.79, 0.477 (b = DWT, at most 279,000
/// t); tanker 1218.80, 0.488; container ship 174.22, 0.201; general cargo ship 107.48, 0.216
/// (b = DWT).
pub fn reference_line(ship: ShipType, deadweight_t: f64) -> f64 {
    let (a, c, b) = match ship {
        ShipType::BulkCarrier => (961.79, 0.477, deadweight_t.min(279_000.0)),
        ShipType::Tanker => (1218.80, 0.488, deadweight_t),
        ShipType::ContainerShip => (174.22, 0.201, deadweight_t),
        ShipType::GeneralCargo => (107.48, 0.216, deadweight_t),
    };
    a * b.powf(-c)
}

/// Linear interpolation of a reduction factor from 0 % at `lo` t to `top` % at `hi` t (the
/// table's "interpolated" rows: the lower value for the smaller ship).
fn ramp(dwt: f64, lo: f64, hi: f64, top: f64) -> f64 {
    top * (dwt - lo) / (hi - lo)
}

/// The EEXI reduction factor Y [%] of a ship of `deadweight_t` (MARPOL Annex VI regulation 25,
/// Table 3): bulk carrier 15 from 200,000 DWT, 20 from 20,000, 0–20 interpolated from 10,000;
/// tanker 15 from 200,000, 20 from 20,000, 0–20 from 4,000; container ship 50 from 200,000, 45
/// from 120,000, 35 from 80,000, 30 from 40,000, 20 from 15,000, 0–20 from 10,000; general
/// cargo ship 30 from 15,000, 0–30 from 3,000. `None` below the smallest size: no required EEXI.
pub fn reduction_factor_percent(ship: ShipType, deadweight_t: f64) -> Option<f64> {
    let d = deadweight_t;
    match ship {
        ShipType::BulkCarrier | ShipType::Tanker => {
            let smallest = if ship == ShipType::BulkCarrier {
                10_000.0
            } else {
                4_000.0
            };
            if d >= 200_000.0 {
                Some(15.0)
            } else if d >= 20_000.0 {
                Some(20.0)
            } else if d >= smallest {
                Some(ramp(d, smallest, 20_000.0, 20.0))
            } else {
                None
            }
        }
        ShipType::ContainerShip => match d {
            d if d >= 200_000.0 => Some(50.0),
            d if d >= 120_000.0 => Some(45.0),
            d if d >= 80_000.0 => Some(35.0),
            d if d >= 40_000.0 => Some(30.0),
            d if d >= 15_000.0 => Some(20.0),
            d if d >= 10_000.0 => Some(ramp(d, 10_000.0, 15_000.0, 20.0)),
            _ => None,
        },
        ShipType::GeneralCargo => match d {
            d if d >= 15_000.0 => Some(30.0),
            d if d >= 3_000.0 => Some(ramp(d, 3_000.0, 15_000.0, 30.0)),
            _ => None,
        },
    }
}

/// The required EEXI (1 − Y/100) · reference line [g CO₂/(t·nm)] (regulation 25.1), `None`
/// where no reduction factor applies ([`reduction_factor_percent`]).
pub fn required(ship: ShipType, deadweight_t: f64) -> Option<f64> {
    reduction_factor_percent(ship, deadweight_t)
        .map(|y| (1.0 - y / 100.0) * reference_line(ship, deadweight_t))
}

/// The inputs of the attained index, SI: powers \[W\], specific fuel consumptions [kg/J], carbon
/// factors C_F [kg CO₂/kg fuel], capacity \[t\], reference speed [m/s].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IndexTerms {
    /// Main-engine power P_ME = 75 % MCR \[W\].
    pub p_me: f64,
    /// Main-engine specific fuel consumption SFC_ME at P_ME [kg/J].
    pub sfc_me: f64,
    /// Auxiliary power P_AE \[W\] ([`auxiliary_power`]).
    pub p_ae: f64,
    /// Auxiliary-engine specific fuel consumption SFC_AE [kg/J].
    pub sfc_ae: f64,
    /// Carbon factor of the main-engine and auxiliary fuel C_F [kg/kg].
    pub c_f: f64,
    /// Innovative-technology main-engine power reduction P_eff \[W\], with f_eff = 1.
    pub p_eff: f64,
    /// Capacity \[t\] ([`capacity_t`]).
    pub capacity_t: f64,
    /// Reference speed V_ref [m/s].
    pub v_ref: f64,
}

/// The attained EEDI/EEXI [g CO₂/(t·nm)] of `t` (module doc: MEPC.364(79), MEPC.350(78)
/// §2.1 with one main engine, no PTO/PTI and correction factors 1): the CO₂ rate
/// C_F (SFC_ME (P_ME − P_eff) + SFC_AE P_AE) [kg/s] per capacity and speed, kg/(t·m) →
/// g/(t·nm) by × 1000 × 1852.
pub fn attained(t: &IndexTerms) -> f64 {
    let co2_kg_per_s = t.c_f * (t.sfc_me * (t.p_me - t.p_eff) + t.sfc_ae * t.p_ae);
    co2_kg_per_s * G_PER_KG * M_PER_NM / (t.capacity_t * t.v_ref)
}
