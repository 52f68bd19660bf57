//! Where a task may write (DESIGN 10, "Task files from someone else"). A task file may come
//! from someone else (an archive, a repository, a colleague's folder): the directory it names in
//! `output` must stay inside the task file's own directory, so that running it writes nowhere
//! else. The user names any directory with `--out`, and then the task's `output` is not used
//! and not checked.

use super::{OutputEscape, Task, TaskError};
use std::io;
use std::path::{Component, Path, PathBuf};

impl Task {
    /// Refuses the task's output directory where it leaves the task file's directory: an
    /// absolute `output`, a `..` that climbs above that directory, or a symbolic link on the way
    /// (one planted in the directory, the default `out` too) that resolves outside it. `analyze`
    /// and `plan` call it when no `--out` names the directory instead. It checks the file system
    /// as it is when called; the files of the directory are checked again when written
    /// ([`crate::io::sink`]).
    pub fn confine_output(&self) -> Result<(), TaskError> {
        let field = &self.output_field;
        let refuse = |escape| TaskError::OutputOutside {
            path: self.file.clone(),
            at: field.at,
            written: field.written.clone(),
            escape,
        };
        let dir = self.file.parent().unwrap_or(Path::new(""));
        lexical(&field.written).map_err(refuse)?;
        physical(dir, &field.written).map_err(refuse)
    }
}

/// The path as written, read as text: refused if absolute (a root or a drive) or if a `..`
/// climbs above its start (`a/../b` stays inside, `a/../../b` does not).
fn lexical(written: &Path) -> Result<(), OutputEscape> {
    let mut depth = 0usize;
    for c in written.components() {
        match c {
            Component::Prefix(_) | Component::RootDir => return Err(OutputEscape::Absolute),
            Component::CurDir => {}
            Component::ParentDir => {
                depth = depth.checked_sub(1).ok_or(OutputEscape::ParentDir)?;
            }
            Component::Normal(_) => depth += 1,
        }
    }
    Ok(())
}

/// Where `written` leads from `dir` on the file system as it is: each component that exists
/// resolved (symbolic links followed, `..` taken from the resolved directory, as the kernel
/// takes it), the missing rest appended as the directories `create_dir_all` will make. Refused
/// unless the result lies within `dir` resolved; a link on the way that points to nothing is
/// refused too (nothing could be created through it).
fn physical(dir: &Path, written: &Path) -> Result<(), OutputEscape> {
    let unresolved = |e: io::Error| OutputEscape::Unresolved {
        reason: e.to_string(),
    };
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    let base = std::fs::canonicalize(dir).map_err(unresolved)?;
    let mut at = base.clone();
    for c in written.components() {
        match c {
            Component::Normal(name) => {
                at.push(name);
                at = resolved(at)?;
            }
            Component::ParentDir => {
                at.pop();
            }
            Component::CurDir | Component::Prefix(_) | Component::RootDir => {}
        }
    }
    if at.starts_with(&base) {
        Ok(())
    } else {
        Err(OutputEscape::Link { resolved: at })
    }
}

/// `at` (whose parent is resolved or missing) with its links resolved if it exists, as it is
/// if it does not; an error for a link to nothing or a path that cannot be looked at.
fn resolved(at: PathBuf) -> Result<PathBuf, OutputEscape> {
    match std::fs::canonicalize(&at) {
        Ok(real) => Ok(real),
        Err(e) if e.kind() == io::ErrorKind::NotFound => match std::fs::symlink_metadata(&at) {
            Ok(_) => Err(OutputEscape::Unresolved {
                reason: format!("'{}' is a symbolic link to nothing", at.display()),
            }),
            Err(_) => Ok(at),
        },
        Err(e) => Err(OutputEscape::Unresolved {
            reason: format!("{}: {e}", at.display()),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::super::parse_task;
    use super::*;
    use std::os::unix::fs::symlink;

    /// A task in `dir` whose `output` is `output` (none: the default), checked.
    fn confine(dir: &Path, output: Option<&str>) -> Result<(), TaskError> {
        std::fs::write(dir.join("r.urdf"), "").unwrap();
        let line = output.map_or(String::new(), |o| format!("output: {o}\n"));
        let text = format!("robot: r.urdf\n{line}cases:\n  - deflection: 1\n");
        parse_task(&text, &dir.join("t.yaml"))
            .unwrap()
            .confine_output()
    }

    fn escape(r: Result<(), TaskError>) -> OutputEscape {
        match r {
            Err(TaskError::OutputOutside { escape, .. }) => escape,
            other => panic!("not refused: {other:?}"),
        }
    }

    #[test]
    fn inside_the_task_directory_is_allowed() {
        let tmp = tempfile::tempdir().unwrap();
        let d = tmp.path();
        for o in [
            None,
            Some("out"),
            Some("out/t2"),
            Some("./a/../b"),
            Some("a/b/../../c"),
        ] {
            confine(d, o).unwrap_or_else(|e| panic!("{o:?}: {e}"));
        }
        std::fs::create_dir(d.join("real")).unwrap();
        symlink("real", d.join("inner")).unwrap();
        confine(d, Some("inner/x")).unwrap();
    }

    #[test]
    fn absolute_and_climbing_outputs_are_refused_at_their_line() {
        let tmp = tempfile::tempdir().unwrap();
        let d = tmp.path();
        assert_eq!(escape(confine(d, Some("/tmp/x"))), OutputEscape::Absolute);
        let m = confine(d, Some("/tmp/x")).unwrap_err().to_string();
        assert!(
            m.starts_with(&format!(
                "{}:2:9: output: '/tmp/x' is an absolute path",
                d.join("t.yaml").display()
            )),
            "{m}"
        );
        assert!(m.contains("--out"), "{m}");
        for o in ["..", "../out", "a/../../out", "./.."] {
            assert_eq!(escape(confine(d, Some(o))), OutputEscape::ParentDir, "{o}");
        }
    }

    #[test]
    fn a_link_on_the_way_out_is_refused_the_default_out_too() {
        let tmp = tempfile::tempdir().unwrap();
        let (d, elsewhere) = (tmp.path().join("task"), tmp.path().join("elsewhere"));
        std::fs::create_dir_all(&d).unwrap();
        std::fs::create_dir_all(&elsewhere).unwrap();
        symlink(&elsewhere, d.join("out")).unwrap();
        let resolved = std::fs::canonicalize(&elsewhere).unwrap();
        assert_eq!(
            escape(confine(&d, None)),
            OutputEscape::Link {
                resolved: resolved.clone()
            }
        );
        let m = confine(&d, None).unwrap_err().to_string();
        assert!(
            m.starts_with(&format!(
                "{}: output: 'out' resolves",
                d.join("t.yaml").display()
            )),
            "{m}"
        );
        assert_eq!(
            escape(confine(&d, Some("out/sub"))),
            OutputEscape::Link {
                resolved: resolved.join("sub")
            }
        );
        // `..` is taken from where the link leads, as the kernel takes it
        assert!(matches!(
            escape(confine(&d, Some("out/../x"))),
            OutputEscape::Link { .. }
        ));
        // a missing directory before `..` does not hide the link after it
        assert!(matches!(
            escape(confine(&d, Some("missing/../out"))),
            OutputEscape::Link { .. }
        ));
        symlink(tmp.path().join("nothing"), d.join("dangling")).unwrap();
        assert!(matches!(
            escape(confine(&d, Some("dangling"))),
            OutputEscape::Unresolved { .. }
        ));
    }
}
