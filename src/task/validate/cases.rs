//! The `cases:` list: each case's deflection (deg, |δ| < 90; Section 3.1) or seam (an arc or a
//! line in the robot's base frame, DESIGN 15), its limits overriding the task's, its posture,
//! and its name, usable as a file name and unique ignoring case.

use super::super::error::TaskError;
use super::super::locate::{field_name, Seg};
use super::super::schema;
use super::super::*;
use super::{Blame, Checker};
use crate::kinematics::closed_loop::Seam;
use std::collections::HashMap;

/// What a case takes from the task where it gives nothing of its own.
pub(super) struct Defaults<'p> {
    /// The task's limit of |C4/C9|.
    pub rate_limit: f64,
    /// The task's joint-4 acceleration limit at C9 = 1 rad/s (rad/s²).
    pub acceleration_limit: f64,
    /// The task's reference posture.
    pub posture: &'p Option<PostureSpec>,
}

/// The default case name for a deflection (deg): `defl_` and the value to at most 9 decimals,
/// trailing zeros dropped (`defl_-8`, `defl_0.49`).
pub fn default_case_name(deflection_deg: f64) -> String {
    let s = format!("{deflection_deg:.9}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    let s = if s == "-0" { "0" } else { s };
    format!("defl_{s}")
}

impl Checker<'_> {
    /// The cases of a `cases:` list, not empty, and for each the field to blame for a
    /// duplicate name.
    pub(super) fn cases(
        &self,
        list: Vec<schema::Case>,
        defaults: &Defaults,
    ) -> Result<(Vec<Case>, Vec<Blame>), TaskError> {
        if list.is_empty() {
            return Err(TaskError::EmptyCases {
                path: self.path.to_path_buf(),
                at: self.at(&[Seg::Key("cases")]),
            });
        }
        let mut cases = Vec::with_capacity(list.len());
        let mut blame = Vec::with_capacity(list.len());
        for (i, c) in list.into_iter().enumerate() {
            let (case, b) = self.case(i, c, defaults)?;
            cases.push(case);
            blame.push(b);
        }
        Ok((cases, blame))
    }

    /// Case `i` of the list: exactly one of `deflection` and `seam`.
    fn case(
        &self,
        i: usize,
        c: schema::Case,
        defaults: &Defaults,
    ) -> Result<(Case, Blame), TaskError> {
        let f = |key| [Seg::Key("cases"), Seg::Index(i), Seg::Key(key)];
        let (deg, seam) = match (c.deflection, c.seam) {
            (Some(d), None) => (self.deflection_deg(&f("deflection"), d)?, None),
            (None, Some(raw)) => (0.0, Some(self.seam(i, raw)?)),
            (d, _) => {
                let found = if d.is_some() {
                    "both `deflection` and `seam` are given"
                } else {
                    "missing field `deflection` (or `seam`)"
                };
                return Err(self.one_of(
                    &[Seg::Key("cases"), Seg::Index(i)],
                    found,
                    "`deflection` (deg, the paper's construction) and `seam` (an arc or \
                     a line in the robot's base frame)",
                ));
            }
        };
        let case_rate = self.up_to(
            &f("rate_limit"),
            c.rate_limit,
            defaults.rate_limit,
            MAX_RATE_LIMIT,
            "",
        )?;
        let case_accel = self.positive(
            &f("acceleration_limit"),
            c.acceleration_limit,
            defaults.acceleration_limit,
            " rad/s²",
        )?;
        let case_posture = match c.posture {
            Some(p) => Some(self.posture(&f("posture"), p)?),
            None => defaults.posture.clone(),
        };
        let derived = c.name.is_none();
        let name = match c.name {
            Some(n) => self.name(&f("name"), n)?,
            None if seam.is_some() => format!("seam_{}", i + 1),
            None => default_case_name(deg),
        };
        let blame = if derived {
            vec![Seg::Key("cases"), Seg::Index(i)]
        } else {
            f("name").to_vec()
        };
        let case = Case {
            name,
            deflection_rad: deg.to_radians(),
            seam,
            rate_limit: case_rate,
            acceleration_limit_rad_s2: case_accel,
            posture: case_posture,
            reference_rad: None,
        };
        Ok((case, (derived, blame)))
    }

    /// A case name as written: usable as a file name.
    fn name(&self, segs: &[Seg], name: String) -> Result<String, TaskError> {
        let bad = |reason: String| TaskError::BadName {
            path: self.path.to_path_buf(),
            at: self.at(segs),
            field: field_name(segs),
            name: name.clone(),
            reason,
        };
        if name.is_empty() {
            return Err(bad("it is empty".into()));
        }
        if let Some(c) = name
            .chars()
            .find(|c| !(c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '+' | '-')))
        {
            return Err(bad(format!(
                "it contains {c:?}; only letters A-Z a-z, digits and _ . + - are allowed, since \
                 the name is used as a file name"
            )));
        }
        if name.starts_with('.') {
            return Err(bad("it starts with '.' (a hidden file, or . or ..)".into()));
        }
        if name.len() > MAX_NAME_LEN {
            return Err(bad(format!(
                "it is {} characters long; at most {MAX_NAME_LEN} are allowed",
                name.len()
            )));
        }
        Ok(name)
    }

    /// Refuses a case name (written or derived) that an earlier case has, ignoring case (the
    /// later case's field is blamed), or whose files would have the name of one of the tool's
    /// own files, ignoring case (`summary`: its trajectory `summary.csv` would be replaced by
    /// the summary table; [`crate::task::files::collision`]).
    pub(super) fn unique_names(&self, cases: &[Case], blame: &[Blame]) -> Result<(), TaskError> {
        let mut seen: HashMap<String, usize> = HashMap::with_capacity(cases.len());
        for (i, case) in cases.iter().enumerate() {
            if let Some((file, tool)) = crate::task::files::collision(&case.name) {
                let (_, segs) = &blame[i];
                return Err(TaskError::BadName {
                    path: self.path.to_path_buf(),
                    at: self.at(segs),
                    field: field_name(segs),
                    name: case.name.clone(),
                    reason: format!(
                        "its file {file} would be the tool's own {tool} in the output \
                         directory (names are compared ignoring case, as macOS and Windows \
                         do); choose another name"
                    ),
                });
            }
            if let Some(&first) = seen.get(&case.name.to_ascii_lowercase()) {
                let (derived, segs) = &blame[i];
                return Err(TaskError::DuplicateName {
                    path: self.path.to_path_buf(),
                    at: self.at(segs),
                    field: field_name(segs),
                    name: case.name.clone(),
                    derived: *derived,
                    first,
                });
            }
            seen.insert(case.name.to_ascii_lowercase(), i);
        }
        Ok(())
    }

    /// The seam of case `i` (DESIGN 15): exactly one of `arc` and `line`.
    fn seam(&self, i: usize, raw: schema::Seam) -> Result<CaseSeam, TaskError> {
        match (raw.arc, raw.line) {
            (Some(a), None) => self.arc(i, a),
            (None, Some(l)) => self.line(i, l),
            (a, _) => Err(self.one_of(
                &[Seg::Key("cases"), Seg::Index(i), Seg::Key("seam")],
                if a.is_some() {
                    "both `arc` and `line` are given"
                } else {
                    "neither `arc` nor `line` is given"
                },
                "`arc` and `line`",
            )),
        }
    }

    /// `cases[i].seam.<kind>.<key>`.
    fn seam_field(i: usize, kind: &'static str, key: &'static str) -> Vec<Seg<'static>> {
        vec![
            Seg::Key("cases"),
            Seg::Index(i),
            Seg::Key("seam"),
            Seg::Key(kind),
            Seg::Key(key),
        ]
    }

    /// An arc seam: about the line through `pivot_point` along `pivot_direction` (m), with an
    /// optional `radius` (m, > 0) and span `from`..`to` (deg, right-handed about the direction).
    fn arc(&self, i: usize, a: schema::Arc) -> Result<CaseSeam, TaskError> {
        let at = |key| Self::seam_field(i, "arc", key);
        let p = self.point(&at("pivot_point"), a.pivot_point)?;
        let d = self.direction(&at("pivot_direction"), a.pivot_direction)?;
        let radius_m = match a.radius {
            Some(r) => Some(self.up_to(&at("radius"), Some(r), 0.0, MAX_POINT_M, " m")?),
            None => None,
        };
        let span = self.arc_span(i, a.from, a.to)?;
        Ok(CaseSeam {
            seam: Seam::Arc {
                pivot_point: p.into(),
                pivot_direction: d,
                radius_m,
            },
            span,
            at: self.at(&at("pivot_point")),
        })
    }

    /// An arc's `from` and `to` (deg, |value| ≤ [`MAX_SEAM_ANGLE_DEG`], `to` above `from`), or
    /// neither (θ9ref ± `window`).
    fn arc_span(
        &self,
        i: usize,
        from: Option<f64>,
        to: Option<f64>,
    ) -> Result<SeamSpan, TaskError> {
        let at = |key| Self::seam_field(i, "arc", key);
        match (from, to) {
            (None, None) => Ok(SeamSpan::Window),
            (Some(from), Some(to)) => {
                let ok = |v: f64| v.abs() <= MAX_SEAM_ANGLE_DEG;
                let expected = format!("a number with |value| ≤ {MAX_SEAM_ANGLE_DEG}°");
                let from = self.number(&at("from"), Some(from), 0.0, ok, "°", &expected)?;
                let to = self.number(&at("to"), Some(to), 0.0, ok, "°", &expected)?;
                if to <= from {
                    return Err(self.out_of_range(
                        &at("to"),
                        format!("{to}° (from {from}°)"),
                        "an end above `from`: the arc runs in the right-hand sense \
                         about `pivot_direction` (reverse the direction to run it the \
                         other way)",
                    ));
                }
                Ok(SeamSpan::Angles {
                    from_rad: from.to_radians(),
                    to_rad: to.to_radians(),
                })
            }
            (Some(_), None) | (None, Some(_)) => {
                let key = if from.is_some() { "to" } else { "from" };
                Err(self.out_of_range(
                    &[Seg::Key("cases"), Seg::Index(i), Seg::Key("seam")],
                    format!("an arc without `{key}`"),
                    "both `from` and `to` (deg) or neither (θ9ref ± `window`)",
                ))
            }
        }
    }

    /// A line seam from `start` to `end` (m, at least 1e-9 m apart), with an optional
    /// `tool_direction`.
    fn line(&self, i: usize, l: schema::Line) -> Result<CaseSeam, TaskError> {
        let at = |key| Self::seam_field(i, "line", key);
        let start = self.point(&at("start"), l.start)?;
        let end = self.point(&at("end"), l.end)?;
        let Some(direction) = (end - start).try_normalize(1e-9) else {
            return Err(self.out_of_range(
                &at("end"),
                format!("{:?}", l.end),
                "a point at least 1e-9 m from `start`",
            ));
        };
        let tool_direction = l
            .tool_direction
            .map(|t| self.direction(&at("tool_direction"), t))
            .transpose()?;
        Ok(CaseSeam {
            seam: Seam::Line {
                point: start.into(),
                direction,
                tool_direction,
            },
            span: SeamSpan::Points { end: l.end },
            at: self.at(&at("start")),
        })
    }
}
