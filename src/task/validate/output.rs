//! What the task writes and compares with: the output directory, the controller's joint
//! conventions for exported trajectories (DESIGN 14.4; `export:` itself needs no check beyond
//! its type) and the paper's reference table.
use crate::error::Num;

use super::super::error::TaskError;
use super::super::locate::Seg;
use super::super::schema;
use super::super::*;
use super::Checker;

impl Checker<'_> {
    /// `output`, not empty (default [`DEFAULT_OUTPUT`]), resolved against the task directory,
    /// with the value as written and where ([`Task::confine_output`] decides later whether the
    /// task may write there).
    pub(super) fn output_dir(
        &self,
        dir: &Path,
        raw: Option<String>,
    ) -> Result<(PathBuf, OutputField), TaskError> {
        let given = raw.is_some();
        let output = self.non_empty(
            &[Seg::Key("output")],
            raw.unwrap_or_else(|| DEFAULT_OUTPUT.into()),
        )?;
        let field = OutputField {
            at: given.then(|| self.at(&[Seg::Key("output")])).flatten(),
            written: PathBuf::from(&output),
        };
        Ok((dir.join(output), field))
    }

    /// `reference`, where given: an existing file, resolved against the task directory.
    pub(super) fn reference(
        &self,
        dir: &Path,
        raw: Option<String>,
    ) -> Result<Option<PathBuf>, TaskError> {
        raw.map(|r| self.existing_file(dir, "reference", r))
            .transpose()
    }

    /// `controller:` by URDF joint name, in file order: each joint once, a sign of ±1 (default
    /// 1) and a finite offset (deg, default 0; stored in rad).
    pub(super) fn controller(
        &self,
        raw: Option<schema::ControllerMap>,
    ) -> Result<Vec<ControllerJoint>, TaskError> {
        let mut controller: Vec<ControllerJoint> = Vec::new();
        for (i, (name, c)) in raw.map(|m| m.0).unwrap_or_default().into_iter().enumerate() {
            let entry = [Seg::Key("controller"), Seg::Entry(i)];
            let sub = |key| [Seg::Key("controller"), Seg::Entry(i), Seg::Key(key)];
            let bad = |segs: &[Seg], field: String, reason: String| TaskError::BadController {
                path: self.path.to_path_buf(),
                at: self.at(segs),
                field,
                reason,
            };
            if name.trim().is_empty() {
                return Err(bad(
                    &entry,
                    "controller".into(),
                    format!(
                        "entry {} has an empty joint name; each key is a URDF joint name",
                        i + 1
                    ),
                ));
            }
            if controller.iter().any(|c| c.name == name) {
                return Err(bad(
                    &entry,
                    format!("controller.{name}"),
                    format!("joint '{name}' is given twice"),
                ));
            }
            let sign = match c.sign {
                None => 1.0,
                Some(s) if s == 1.0 || s == -1.0 => s,
                Some(s) => {
                    return Err(bad(
                        &sub("sign"),
                        format!("controller.{name}.sign"),
                        format!("{} is not a sign: expected 1 or -1", Num(s)),
                    ))
                }
            };
            let offset_deg = match c.offset {
                None => 0.0,
                Some(o) if o.is_finite() => o,
                Some(o) => {
                    return Err(bad(
                        &sub("offset"),
                        format!("controller.{name}.offset"),
                        format!("{o} is not a finite number (degrees)"),
                    ))
                }
            };
            controller.push(ControllerJoint {
                name,
                sign,
                offset_rad: offset_deg.to_radians(),
                at: self.at(&entry),
            });
        }
        Ok(controller)
    }
}
