//! The controller gains a design may retune (MODEL.md §1.9.2, §1.9.3): the optimiser's
//! control co-design variables, a subset of [`Controllers`], each declared once in [`GAINS`].

use serde::Serialize;

use crate::params::Controllers;

/// The controller gains a design may retune (MODEL.md §1.9.2, §1.9.3), SI; serialised under
/// their study keys. `Default` is every gain zero: the template row of an empty table, never a
/// tuning.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Gains {
    /// Ship-speed PI proportional gain K_pV [-] (per unit speed error → per unit n_MCR).
    pub speed_kp: f64,
    /// Ship-speed PI integral gain K_iV [1/s].
    pub speed_ki_per_s: f64,
    /// Bypass-valve PI proportional gain K_pv [-] (per unit of G_nom).
    pub valve_kp: f64,
    /// Bypass-valve PI integral gain K_iv [1/s].
    pub valve_ki_per_s: f64,
}

/// One retunable controller gain: its study key (in `[controllers]` and `[design]`), label,
/// unit, and where it lives in [`Gains`] and in the plant's [`Controllers`]. Every use of the
/// gains (bounds, the tuning search, tables, JSON, the terminal) is derived from [`GAINS`].
#[derive(Debug, Clone, Copy)]
pub struct GainVar {
    /// Study key.
    pub key: &'static str,
    /// Symbol for tables and figures.
    pub label: &'static str,
    /// Unit ("" for per-unit gains).
    pub unit: &'static str,
    /// Column name in the report tables: the key, with `_pu` for a per-unit gain.
    pub column: &'static str,
    /// Value in a [`Gains`].
    pub get: fn(&Gains) -> f64,
    /// Sets the value in a [`Gains`].
    pub set: fn(&mut Gains, f64),
    /// Value in the plant's controllers.
    pub of_controllers: fn(&Controllers) -> f64,
    /// Sets the value in the plant's controllers.
    pub to_controllers: fn(&mut Controllers, f64),
}

/// The retunable gains, in [`Gains`] order.
pub const GAINS: [GainVar; 4] = [
    GainVar {
        key: "speed_kp",
        label: "K_pV",
        unit: "",
        column: "speed_kp_pu",
        get: |g| g.speed_kp,
        set: |g, v| g.speed_kp = v,
        of_controllers: |c| c.k_pvs,
        to_controllers: |c, v| c.k_pvs = v,
    },
    GainVar {
        key: "speed_ki_per_s",
        label: "K_iV",
        unit: "1/s",
        column: "speed_ki_per_s",
        get: |g| g.speed_ki_per_s,
        set: |g, v| g.speed_ki_per_s = v,
        of_controllers: |c| c.k_ivs,
        to_controllers: |c, v| c.k_ivs = v,
    },
    GainVar {
        key: "valve_kp",
        label: "K_pv",
        unit: "",
        column: "valve_kp_pu",
        get: |g| g.valve_kp,
        set: |g, v| g.valve_kp = v,
        of_controllers: |c| c.k_pv,
        to_controllers: |c, v| c.k_pv = v,
    },
    GainVar {
        key: "valve_ki_per_s",
        label: "K_iv",
        unit: "1/s",
        column: "valve_ki_per_s",
        get: |g| g.valve_ki_per_s,
        set: |g, v| g.valve_ki_per_s = v,
        of_controllers: |c| c.k_iv,
        to_controllers: |c, v| c.k_iv = v,
    },
];

impl GainVar {
    /// "label value unit" for tables and the terminal, the value to 3 significant digits.
    pub fn show(&self, g: &Gains) -> String {
        let x = (self.get)(g);
        let digits = if x > 0.0 {
            (2 - x.log10().floor() as i32).clamp(0, 8) as usize
        } else {
            2
        };
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        format!("{} {x:.digits$}{unit}", self.label)
    }
}

impl Gains {
    /// The gains of the plant's controllers.
    pub fn of(controllers: &Controllers) -> Gains {
        let mut g = Gains::default();
        for v in &GAINS {
            (v.set)(&mut g, (v.of_controllers)(controllers));
        }
        g
    }

    /// `controllers` with these gains.
    pub fn apply(&self, controllers: &mut Controllers) {
        for v in &GAINS {
            (v.to_controllers)(controllers, (v.get)(self));
        }
    }
}

/// Gains under their table column names ([`GainVar::column`]), in [`GAINS`] order; serialised
/// as a map, so that a table row can `#[serde(flatten)]` them.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct GainColumns(pub Gains);

impl Serialize for GainColumns {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(GAINS.len()))?;
        for g in &GAINS {
            m.serialize_entry(g.column, &(g.get)(&self.0))?;
        }
        m.end()
    }
}
