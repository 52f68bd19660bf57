//! The task file as written: the serde types of the YAML document, named for serde's messages
//! ("expected struct Case"), every level refusing unknown keys. Values are checked in
//! [`super::validate`].

use crate::kinematics::closed_loop::TiltCentre;
use serde::{de, Deserialize};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct Task {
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
    // speed, export and controller conventions (DESIGN 14)
    pub speed: Option<f64>,
    pub export: Option<super::ExportFormat>,
    #[serde(default, deserialize_with = "present")]
    pub controller: Option<ControllerMap>,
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
pub(super) struct Case {
    pub deflection: Option<f64>,
    #[serde(default, deserialize_with = "present")]
    pub seam: Option<Seam>,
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
pub(super) struct Posture {
    pub joints: Option<AngleMap>,
    pub tcp: Option<[f64; 3]>,
    pub direction: Option<[f64; 3]>,
    pub near: Option<AngleMap>,
}

/// `seam:` holds exactly one of `arc` and `line` (checked in validation).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct Seam {
    #[serde(default, deserialize_with = "present")]
    pub arc: Option<Arc>,
    #[serde(default, deserialize_with = "present")]
    pub line: Option<Line>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct Arc {
    pub pivot_point: [f64; 3],
    pub pivot_direction: [f64; 3],
    pub radius: Option<f64>,
    pub from: Option<f64>,
    pub to: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct Line {
    pub start: [f64; 3],
    pub end: [f64; 3],
    pub tool_direction: Option<[f64; 3]>,
}

/// `controller.<URDF joint>`: controller angle = sign · URDF angle + offset (deg).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ControllerJoint {
    pub sign: Option<f64>,
    pub offset: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct Sweep {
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

/// A mapping from URDF joint names (`controller:`, a posture's `joints:` and `near:`), kept in
/// file order (for the positions of its entries in messages) and with repeated names kept
/// (refused in validation, at the repeat).
pub(super) struct ByJoint<T>(pub Vec<(String, T)>);

/// `controller:`: each joint's sign and offset.
pub(super) type ControllerMap = ByJoint<ControllerJoint>;

/// A posture's `joints:` or `near:`: angles (deg) by joint name.
pub(super) type AngleMap = ByJoint<f64>;

/// What serde's messages call a [`ByJoint`] of these values ("expected ...").
pub(super) trait Expecting {
    /// The phrase.
    const EXPECTING: &'static str;
}

impl Expecting for ControllerJoint {
    const EXPECTING: &'static str = "a mapping from URDF joint names to {sign, offset}";
}

impl Expecting for f64 {
    // serde's own phrase for the `BTreeMap<String, f64>` that angle maps were read as
    const EXPECTING: &'static str = "a map";
}

impl<'de, T: Deserialize<'de> + Expecting> Deserialize<'de> for ByJoint<T> {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<T>(std::marker::PhantomData<T>);
        impl<'de, T: Deserialize<'de> + Expecting> de::Visitor<'de> for V<T> {
            type Value = ByJoint<T>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(T::EXPECTING)
            }
            fn visit_map<A: de::MapAccess<'de>>(self, mut m: A) -> Result<ByJoint<T>, A::Error> {
                let mut out = Vec::new();
                while let Some((k, v)) = m.next_entry::<String, T>()? {
                    out.push((k, v));
                }
                Ok(ByJoint(out))
            }
        }
        d.deserialize_map(V(std::marker::PhantomData))
    }
}
