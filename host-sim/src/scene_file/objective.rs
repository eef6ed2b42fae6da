//! The `[objective]` table (SPEC §7): the default objective and the arm objective's weights.

use super::locate::{line_of, located};
use crate::armplan::ArmWeights;
use crate::error::CliError;
use serde::Deserialize;
use std::path::Path;
use toml::Spanned;

/// The optional `[objective]` table (SPEC §7): the objective a command uses by default.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct FileObjective {
    #[serde(default)]
    pub(super) kind: Option<Spanned<String>>,
    /// Scene length units per degree of predicted base rotation (docs/armplan.md).
    #[serde(default)]
    pub(super) attitude_weight: Option<Spanned<f64>>,
    /// Scene length units per point a whole clearance band too close.
    #[serde(default)]
    pub(super) clearance_weight: Option<Spanned<f64>>,
    /// Width of the clearance band (m).
    #[serde(default)]
    pub(super) clearance_band: Option<Spanned<f64>>,
    /// Candidate paths the look-ahead checks.
    #[serde(default)]
    pub(super) candidates: Option<Spanned<u32>>,
}

/// The arm objective's weights of an `[objective]` table (each checked: finite, in range).
pub(super) fn arm_weights(
    path: &Path,
    text: &str,
    o: Option<&FileObjective>,
) -> Result<ArmWeights, CliError> {
    let mut w = ArmWeights::DEFAULT;
    let Some(o) = o else { return Ok(w) };
    let check = |v: &Spanned<f64>, name: &str, lo: f64, hi: f64| {
        let x = *v.get_ref();
        if x.is_finite() && (lo..=hi).contains(&x) {
            Ok(x)
        } else {
            Err(located(
                path,
                Some(line_of(text, v.span().start)),
                &format!("objective.{name}: expected a number in [{lo}, {hi}], found {x}"),
            ))
        }
    };
    if let Some(v) = &o.attitude_weight {
        w.attitude_per_deg = check(v, "attitude_weight", 0.0, 1e3)?;
    }
    if let Some(v) = &o.clearance_weight {
        w.clearance_weight = check(v, "clearance_weight", 0.0, 1e3)?;
    }
    if let Some(v) = &o.clearance_band {
        w.band_m = check(v, "clearance_band", 1e-4, 1.0)?;
    }
    if let Some(v) = &o.candidates {
        let n = *v.get_ref();
        if !(1..=64).contains(&n) {
            return Err(located(
                path,
                Some(line_of(text, v.span().start)),
                &format!("objective.candidates: expected 1 to 64, found {n}"),
            ));
        }
        w.candidates = n as usize;
    }
    Ok(w)
}
