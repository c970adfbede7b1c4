//! `[regulation]` (optional): the ship's data for the IMO CII rating and the EU ETS cost
//! ([`crate::emissions`]), each value with a two-ended range.

use super::input::{Checker, InputError, Interval};
use super::raw::RawRegulation;
use super::Regulation;
use crate::cii::{ShipType, CII_YEARS};

/// Deadweight range [t]: from small coasters to the largest ore carriers and VLCCs.
const DEADWEIGHT_T: (f64, f64) = (1000.0, 500_000.0);
/// Carbon price range [USD/t CO₂]: the EU allowance has traded below 100 EUR/t; 1000 leaves room
/// for scenarios.
const CARBON_PRICE: (f64, f64) = (0.0, 1000.0);

/// Validates `[regulation]`.
pub(super) fn regulation(r: &RawRegulation, c: &Checker<'_>) -> Result<Regulation, InputError> {
    let types = ShipType::ALL.map(|t| (t.name(), t));
    let ship_type = c.choice("ship_type", &r.ship_type, &types, "CII ship type")?;
    let year = c.integer(
        "cii_year",
        &r.cii_year,
        Interval::closed(f64::from(CII_YEARS.0), f64::from(CII_YEARS.1)),
        "year of the CII rating, with a reduction factor in MEPC.338(76) / MEPC.400(83)",
    )?;
    Ok(Regulation {
        ship_type,
        deadweight_t: c.in_range(
            "deadweight_t",
            &r.deadweight_t,
            DEADWEIGHT_T.0,
            DEADWEIGHT_T.1,
            "t",
            "deadweight, the CII capacity",
        )?,
        // A whole number in [2023, 2030], so the conversion is exact.
        cii_year: year as u16,
        carbon_price_per_t_co2: c.in_range(
            "carbon_price_usd_per_t_co2",
            &r.carbon_price_usd_per_t_co2,
            CARBON_PRICE.0,
            CARBON_PRICE.1,
            "USD/t CO2",
            "EU ETS allowance price",
        )?,
        ets_share: c.in_range(
            "ets_share",
            &r.ets_share,
            0.0,
            1.0,
            "",
            "share of the CO2 under the EU ETS: voyage coverage x phase-in",
        )?,
    })
}
