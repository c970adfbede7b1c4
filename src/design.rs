//! An ALS design: the values of the optimiser's design variables, and the plant they make.

use serde::Serialize;

use crate::model::assist::AssistLaw;
use crate::params::Plant;
use crate::study::Study;

/// One point of the design space (the study's `[design]` variables), SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Design {
    /// ALS pipe (and valve bore) diameter d_p [m].
    pub d_pipe_m: f64,
    /// Bleed limit β_lim [-]: the bleed fraction of G_nom the ALS runs at (MODEL.md §4.4).
    pub bleed_limit: f64,
    /// Turbocharger assist rating W_as,max [W].
    pub assist_rating_w: f64,
    /// Droop gain K_d [W/Pa].
    pub droop_gain_w_per_pa: f64,
    /// Assist law.
    #[serde(serialize_with = "serialize_law")]
    pub assist_law: AssistLaw,
}

fn serialize_law<S: serde::Serializer>(law: &AssistLaw, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(law.name())
}

impl Design {
    /// The study's start design (the `start` values of `[design]`).
    pub fn start(study: &Study) -> Design {
        let d = &study.design;
        Design {
            d_pipe_m: d.d_pipe.start,
            bleed_limit: d.bleed_limit.start,
            assist_rating_w: d.assist_rating.start,
            droop_gain_w_per_pa: d.droop_gain.start,
            assist_law: d.assist_law.start,
        }
    }

    /// The plant with this design's values in place of the study's start values.
    pub fn apply(&self, plant: &Plant) -> Plant {
        let mut p = plant.clone();
        p.air.diameter = self.d_pipe_m;
        p.limits.beta_lim = self.bleed_limit;
        p.assist.w_as_max = self.assist_rating_w;
        p.assist.k_d = self.droop_gain_w_per_pa;
        p
    }
}
