//! The task file as written: the serde types of the YAML document, named for serde's messages
//! ("expected struct Case"), every level refusing unknown keys. Values are checked in
//! [`super::validate`].

use crate::closed_loop::TiltCentre;
use serde::{de, Deserialize};
use std::collections::BTreeMap;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Task {
    pub robot: String,
    pub tip: Option<String>,
    pub tool_length: Option<f64>,
    pub tilt_about: Option<TiltCentre>,
    pub pivot: Option<f64>,
    pub traversal_rate: Option<f64>,
    pub rate_limit: Option<f64>,
    pub acceleration_limit: Option<f64>,
    pub order: Option<usize>,
    pub window: Option<f64>,
    pub output: Option<String>,
    pub sample_period: Option<f64>,
    pub reference: Option<String>,
    #[serde(default, deserialize_with = "present_list")]
    pub cases: Option<Vec<Case>>,
    #[serde(default, deserialize_with = "present")]
    pub sweep: Option<Sweep>,
    // reference posture and root link (DESIGN 13)
    pub root: Option<String>,
    #[serde(default, deserialize_with = "present")]
    pub posture: Option<Posture>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    pub deflection: f64,
    pub name: Option<String>,
    pub rate_limit: Option<f64>,
    pub acceleration_limit: Option<f64>,
    // reference posture (DESIGN 13)
    #[serde(default, deserialize_with = "present")]
    pub posture: Option<Posture>,
}

/// A reference posture (DESIGN 13): joint angles (deg) by URDF joint name, or a TCP position
/// (m) and tool direction with an optional seed posture `near` (deg by name).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Posture {
    pub joints: Option<BTreeMap<String, f64>>,
    pub tcp: Option<[f64; 3]>,
    pub direction: Option<[f64; 3]>,
    pub near: Option<BTreeMap<String, f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sweep {
    pub from: f64,
    pub to: f64,
    pub step: f64,
}

/// `cases:` with no value is an empty list (refused as such), not an absent key.
fn present_list<'de, D: de::Deserializer<'de>>(d: D) -> Result<Option<Vec<Case>>, D::Error> {
    Ok(Some(
        Option::<Vec<Case>>::deserialize(d)?.unwrap_or_default(),
    ))
}

/// A key that is written is present, even with no value.
fn present<'de, D: de::Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Option<T>, D::Error> {
    T::deserialize(d).map(Some)
}
