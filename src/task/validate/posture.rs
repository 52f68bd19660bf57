//! Reference postures as written (DESIGN 13.1): `joints:` angles by URDF joint name, or a TCP
//! position with a tool `direction:` and an optional seed `near:`. They are resolved against
//! the robot once it is loaded ([`crate::task::resolve_postures`]).

use super::super::error::TaskError;
use super::super::locate::{field_name, Seg};
use super::super::schema;
use super::super::*;
use super::Checker;

impl Checker<'_> {
    fn bad_posture(&self, segs: &[Seg], reason: String) -> TaskError {
        TaskError::BadPosture {
            path: self.path.to_path_buf(),
            at: self.at(segs),
            field: field_name(segs),
            reason,
        }
    }

    /// Angles (deg) by joint name under `segs`, finite, in radians, in name order. A name
    /// given twice is refused at its second entry, as `controller:` refuses one.
    fn joint_angles(
        &self,
        segs: &[Seg],
        map: schema::AngleMap,
    ) -> Result<Vec<JointAngle>, TaskError> {
        let mut map = map.0;
        for (i, (name, _)) in map.iter().enumerate() {
            let mut entry = segs.to_vec();
            entry.push(Seg::Entry(i));
            if name.trim().is_empty() {
                return Err(TaskError::BadPosture {
                    path: self.path.to_path_buf(),
                    at: self.at(&entry),
                    field: field_name(segs),
                    reason: format!(
                        "entry {} has an empty joint name; each key is a URDF joint name (or \
                         j1 … j6 by number)",
                        i + 1
                    ),
                });
            }
            if map[..i].iter().any(|(n, _)| n == name) {
                return Err(TaskError::BadPosture {
                    path: self.path.to_path_buf(),
                    at: self.at(&entry),
                    field: format!("{}.{name}", field_name(segs)),
                    reason: format!("joint '{name}' is given twice"),
                });
            }
        }
        // the names are distinct: name order, as the map they were read as before kept them
        map.sort_by(|a, b| a.0.cmp(&b.0));
        let mut out = Vec::with_capacity(map.len());
        for (name, deg) in map {
            let mut at: Vec<Seg> = segs.to_vec();
            at.push(Seg::Key(&name));
            let deg = self.finite(&at, deg)?;
            out.push(JointAngle {
                angle_rad: deg.to_radians(),
                field: field_name(&at),
                at: self.at(&at),
                name: name.clone(),
            });
        }
        Ok(out)
    }

    /// A reference posture at `segs` (DESIGN 13.1): exactly one of `joints` and `tcp` (with
    /// `direction`, and optionally `near`).
    pub(super) fn posture(
        &self,
        segs: &[Seg],
        raw: schema::Posture,
    ) -> Result<PostureSpec, TaskError> {
        let sub = |key| {
            let mut v: Vec<Seg> = segs.to_vec();
            v.push(Seg::Key(key));
            v
        };
        let kind = match (raw.joints, raw.tcp, raw.direction) {
            (Some(_), Some(_), _) => {
                return Err(self.bad_posture(
                    &sub("tcp"),
                    "give either `joints` or `tcp` with `direction`, not both".into(),
                ))
            }
            (Some(joints), None, direction) => {
                if direction.is_some() || raw.near.is_some() {
                    let key = if direction.is_some() {
                        "direction"
                    } else {
                        "near"
                    };
                    return Err(self.bad_posture(
                        &sub(key),
                        format!("`{key}` goes with `tcp`, not with `joints`"),
                    ));
                }
                PostureKind::Joints(self.joint_angles(&sub("joints"), joints)?)
            }
            (None, Some(_), None) => {
                return Err(self.bad_posture(
                    &sub("tcp"),
                    "`tcp` needs `direction`, the tool direction (a vector in the root \
                     link's frame)"
                        .into(),
                ))
            }
            (None, None, _) => {
                return Err(self.bad_posture(
                    segs,
                    "give `joints` (angles in degrees by URDF joint name) or `tcp` (m) with \
                     `direction`"
                        .into(),
                ))
            }
            (None, Some(tcp), Some(direction)) => {
                self.tcp_posture(segs, tcp, direction, raw.near)?
            }
        };
        Ok(PostureSpec {
            field: field_name(segs),
            at: self.at(segs),
            kind,
        })
    }

    /// `tcp` (m) and `direction` (any length > 1e-9, normalised), with the seed `near`.
    fn tcp_posture(
        &self,
        segs: &[Seg],
        tcp: [f64; 3],
        direction: [f64; 3],
        near: Option<schema::AngleMap>,
    ) -> Result<PostureKind, TaskError> {
        let sub = |key| {
            let mut v: Vec<Seg> = segs.to_vec();
            v.push(Seg::Key(key));
            v
        };
        self.point(&sub("tcp"), tcp)?;
        let d = self.vector(&sub("direction"), direction)?;
        let Some(u) = super::unit(&d, 1e-9) else {
            return Err(self.bad_posture(
                &sub("direction"),
                format!("{direction:?} has length {:e}: not a direction", d.norm()),
            ));
        };
        let near = match near {
            Some(m) => self.joint_angles(&sub("near"), m)?,
            None => Vec::new(),
        };
        Ok(PostureKind::Tcp {
            position_m: tcp,
            direction: [u.x, u.y, u.z],
            near,
        })
    }
}
