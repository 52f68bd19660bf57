//! The one writer of output files, and the standard streams.
//!
//! Every file a command writes goes through [`write_file`], which looks at what the path names
//! at the moment of writing and never damages anything it was not asked to write:
//!
//! - **nothing yet, or a regular file: atomic replace.** A new temporary file
//!   `.NAME.XXXXXX.tmp` (six random letters and digits) is created in the same directory with
//!   `O_EXCL`, so a file or symbolic link planted at any name is never opened or followed; it is
//!   written, `fsync`ed and renamed over `NAME`. A reader sees the old file or the new one, never
//!   a part. An existing file keeps its permission bits (not its owner, nor its other hard
//!   links: the name gets a new file).
//! - **a symbolic link: followed.** The rules apply to the file at the end of the chain of
//!   links: the link stays a link and the file it points to receives the data (a link to a
//!   missing file creates that file). A link that leads to this process's own standard output
//!   or standard error (`/dev/stdout`, `/dev/fd/2`, `/proc/self/fd/1`) writes to that stream, in
//!   order with the rest of it. That is for a path the user named ([`write_file`]: `trace
//!   --out`, `--csv`). A file of an output directory ([`write_in_dir`]: the trajectories,
//!   `summary.csv`, `analysis.csv`, the figures, whose names come from the program and the
//!   task) is written through a link only where the link leads inside that directory; a link
//!   leading out of it, as one planted in a task's folder would, is refused
//!   ([`OutputError::LinkLeavesDir`]) and its target left untouched.
//! - **a character device (`/dev/null`, a terminal) or a FIFO: written in place**, opened for
//!   writing without creating or truncating, never replaced or renamed over. A FIFO blocks until
//!   a reader opens it; `/dev/full` fails with "No space left on device".
//! - **`-`: standard output.**
//! - **a directory: refused** ([`OutputError::IsDirectory`]); **a block device or a socket:
//!   refused** ([`OutputError::Unsupported`]). Nothing is written.
//!
//! Temporary files: a process killed between creating its temporary file and renaming it (a
//! window of one write and one `fsync`; the bytes are complete in memory before the file is
//! created) leaves a `.NAME.XXXXXX.tmp` behind. It is harmless: hidden, named at random, never
//! reused, never read by wristcross, and `NAME` itself is untouched. It is not deleted
//! automatically, since a cleanup by name pattern could delete a user's file; remove it at will.
//! A write beyond the file size limit (`ulimit -f`) is not such a kill: `main` ignores SIGXFSZ,
//! so the write fails with EFBIG and the temporary file is removed.
//!
//! [`remove_stale`] removes an earlier run's output that this run does not write, if it is a
//! regular file (DESIGN 10, stale files).
//!
//! Standard output and error: [`write_stdout`] reports every failure, including a standard
//! output that was closed when the process started (`>&-`, which the Rust runtime silently turns
//! into `/dev/null`), and never panics. [`write_stderr`] ignores failures (there is nowhere left
//! to report them).

use std::ffi::OsString;
use std::fs::{self, File, Metadata, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// Suffix of the temporary files; their names are `.NAME.XXXXXX.tmp`.
pub(crate) const TEMP_SUFFIX: &str = ".tmp";
/// Random letters and digits in a temporary file's name.
pub(crate) const TEMP_RANDOM_CHARS: usize = 6;
/// Most symbolic links followed to a missing file (the same bound as Linux's).
const MAX_LINKS: usize = 40;

/// Why an output could not be written. Every message starts with the path as given.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OutputError {
    /// The operating system refused a step (create, write, `fsync`, rename, open).
    #[error("{path}: cannot write: {source}")]
    Write {
        /// The path as given.
        path: PathBuf,
        /// The operating system's reason.
        source: io::Error,
    },
    /// The path names a directory.
    #[error("{path}: is a directory; give the name of a file to write")]
    IsDirectory {
        /// The path as given.
        path: PathBuf,
    },
    /// The path names a kind of file that is neither replaced nor written in place.
    #[error(
        "{path}: is a {kind}; outputs are written only to regular files, character devices \
         (such as /dev/null), FIFOs and `-` (standard output)"
    )]
    Unsupported {
        /// The path as given.
        path: PathBuf,
        /// What it is, e.g. `block device`.
        kind: &'static str,
    },
    /// The path has no file name (`/`, `..`).
    #[error("{path}: does not name a file")]
    NoFileName {
        /// The path as given.
        path: PathBuf,
    },
    /// A file of an output directory is a symbolic link leading out of that directory
    /// ([`write_in_dir`]); nothing was written.
    #[error(
        "{path}: is a symbolic link to '{target}', outside the output directory '{dir}'; a file \
         of an output directory is written through a link only within that directory (remove \
         the link, or name another directory with --out); nothing was written to '{target}'",
        path = path.display(),
        target = target.display(),
        dir = dir.display()
    )]
    LinkLeavesDir {
        /// The link, as written to.
        path: PathBuf,
        /// Where it leads (resolved).
        target: PathBuf,
        /// The output directory.
        dir: PathBuf,
    },
    /// What the path names changed between looking at it and writing it; nothing was written.
    #[error("{path}: changed while being opened (it is no longer a {was}); nothing was written")]
    Changed {
        /// The path as given.
        path: PathBuf,
        /// What it was.
        was: &'static str,
    },
    /// A file an earlier run left, which this run does not write, could not be removed
    /// ([`remove_stale`]).
    #[error("{path}: cannot remove the file an earlier run left: {source}")]
    Remove {
        /// The path.
        path: PathBuf,
        /// The operating system's reason.
        source: io::Error,
    },
    /// Writing standard output failed (the output was printed there, or its path leads
    /// there).
    #[error("{}cannot write to standard output: {source}", path_prefix(path))]
    Stdout {
        /// The path as given (`-`, `/dev/stdout`, ...), if the output had one.
        path: Option<PathBuf>,
        /// The reason.
        source: io::Error,
    },
}

/// `PATH: `, or nothing.
fn path_prefix(path: &Option<PathBuf>) -> String {
    path.as_ref()
        .map_or(String::new(), |p| format!("{}: ", p.display()))
}

impl OutputError {
    /// Whether the output went to standard output and its reader had gone (EPIPE): the reader
    /// asked for no more, which the command line does not count as a failure.
    pub fn is_broken_pipe(&self) -> bool {
        matches!(self, OutputError::Stdout { source, .. } if source.kind() == io::ErrorKind::BrokenPipe)
    }
}

/// Writes `bytes` to `path`, a path the user named, following the rules of the [module
/// documentation](self): atomic replace of a regular (or new) file, in place for a character
/// device or FIFO, standard output for `-`, through symbolic links wherever they lead;
/// directories and other kinds of file are refused.
pub(crate) fn write_file(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    write_to(path, None, bytes)
}

/// Writes `bytes` to `path`, a file of the output directory `dir` (`dir` joined with a name the
/// program or the task chose), as [`write_file`] does, except that a symbolic link at `path` is
/// followed only where the file it leads to lies within `dir` (both resolved); otherwise
/// [`OutputError::LinkLeavesDir`] and nothing is written (DESIGN 10, "Task files from someone
/// else").
pub(crate) fn write_in_dir(dir: &Path, path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    write_to(path, Some(dir), bytes)
}

/// [`write_file`], or [`write_in_dir`] of the directory `within`.
fn write_to(path: &Path, within: Option<&Path>, bytes: &[u8]) -> Result<(), OutputError> {
    let write_err = |source| OutputError::Write {
        path: path.to_path_buf(),
        source,
    };
    match target(path, within)? {
        Target::Stdout => write_stdout(bytes).map_err(|source| OutputError::Stdout {
            path: Some(path.to_path_buf()),
            source,
        }),
        Target::Stderr => {
            let mut err = io::stderr().lock();
            err.write_all(bytes)
                .and_then(|_| err.flush())
                .map_err(write_err)
        }
        Target::InPlace(was) => in_place(path, was, bytes),
        Target::Replace { file, existing } => {
            if file.file_name().is_none() {
                return Err(OutputError::NoFileName {
                    path: path.to_path_buf(),
                });
            }
            replace(&file, existing.as_ref(), bytes).map_err(write_err)
        }
    }
}

/// Removes `path` if it is a regular file: an output of an earlier run that this run does not
/// write (DESIGN 10, stale files). Anything else at `path` is left as it is: nothing, a
/// symbolic link (never followed; its target is not touched either), a device, a FIFO, a
/// directory. Returns whether a file was removed.
pub(crate) fn remove_stale(path: &Path) -> Result<bool, OutputError> {
    let remove_err = |source| OutputError::Remove {
        path: path.to_path_buf(),
        source,
    };
    match fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_file() => match fs::remove_file(path) {
            Ok(()) => Ok(true),
            Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(false),
            Err(e) => Err(remove_err(e)),
        },
        Ok(_) => Ok(false),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(false),
        Err(e) => Err(remove_err(e)),
    }
}

/// Writes `bytes` to standard output and flushes it. Fails (and never panics) on a closed
/// pipe (`BrokenPipe`), a full device, or a standard output closed at start (see
/// [`stdout_closed`]).
pub(crate) fn write_stdout(bytes: &[u8]) -> io::Result<()> {
    stdout_open()?;
    let mut out = io::stdout().lock();
    out.write_all(bytes)?;
    out.flush()
}

/// Writes `text` to standard error, ignoring failures (a full or closed standard error leaves
/// nowhere to report them); never panics.
pub(crate) fn write_stderr(text: &str) {
    let mut err = io::stderr().lock();
    let _ = err.write_all(text.as_bytes()).and_then(|_| err.flush());
}

/// An error if standard output was closed when the process started ([`stdout_closed`]), for
/// writers of standard output other than [`write_stdout`].
pub(crate) fn stdout_open() -> io::Result<()> {
    if stdout_closed() {
        Err(io::Error::other(
            "standard output is closed (it was closed when wristcross started)",
        ))
    } else {
        Ok(())
    }
}

/// Whether standard output was closed when the process started. The Rust runtime opens
/// `/dev/null` read-write in place of a closed standard descriptor, where a shell redirection
/// (`>/dev/null`) opens it write-only; so on Linux a standard output that is `/dev/null` open
/// read-write is taken as closed (`1<>/dev/null` looks the same and is taken as closed too).
/// Elsewhere, or without `/proc`, `false`.
pub(crate) fn stdout_closed() -> bool {
    #[cfg(target_os = "linux")]
    {
        if fs::read_link("/proc/self/fd/1").ok().as_deref() != Some(Path::new("/dev/null")) {
            return false;
        }
        let Ok(info) = fs::read_to_string("/proc/self/fdinfo/1") else {
            return false;
        };
        const ACCESS_MODE: u32 = 0o3;
        const READ_WRITE: u32 = 0o2;
        info.lines()
            .find_map(|l| l.strip_prefix("flags:"))
            .and_then(|f| u32::from_str_radix(f.trim(), 8).ok())
            .is_some_and(|flags| flags & ACCESS_MODE == READ_WRITE)
    }
    #[cfg(not(target_os = "linux"))]
    {
        false
    }
}

/// What a path leads to, and so how it is written.
enum Target {
    /// This process's standard output.
    Stdout,
    /// This process's standard error.
    Stderr,
    /// A character device or FIFO, opened and written where it is; what it was.
    InPlace(&'static str),
    /// A regular or missing file at `file` (symbolic links resolved), replaced atomically.
    Replace {
        /// The file to replace.
        file: PathBuf,
        /// Its metadata, if it exists.
        existing: Option<Metadata>,
    },
}

/// The kinds of file that [`write_file`] tells apart.
enum Kind {
    Regular,
    Directory,
    /// Written in place (character device or FIFO); its name.
    InPlace(&'static str),
    /// Refused; its name.
    Other(&'static str),
}

fn kind(meta: &Metadata) -> Kind {
    let t = meta.file_type();
    if t.is_file() {
        return Kind::Regular;
    }
    if t.is_dir() {
        return Kind::Directory;
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_char_device() {
            return Kind::InPlace("character device");
        }
        if t.is_fifo() {
            return Kind::InPlace("FIFO");
        }
        if t.is_block_device() {
            return Kind::Other("block device");
        }
        if t.is_socket() {
            return Kind::Other("socket");
        }
    }
    Kind::Other("special file")
}

/// Decides how `path` is written (the table of the module documentation); a link at `path`
/// must lead within the directory `within`, where one is given.
fn target(path: &Path, within: Option<&Path>) -> Result<Target, OutputError> {
    if path == Path::new("-") {
        return Ok(Target::Stdout);
    }
    let write_err = |source| OutputError::Write {
        path: path.to_path_buf(),
        source,
    };
    let is_link = match fs::symlink_metadata(path) {
        Ok(m) => m.file_type().is_symlink(),
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            return Ok(Target::Replace {
                file: path.to_path_buf(),
                existing: None,
            })
        }
        Err(e) => return Err(write_err(e)),
    };
    if let (true, Some(dir)) = (is_link, within) {
        link_within(path, dir)?;
    }
    let meta = match fs::metadata(path) {
        Ok(m) => m,
        Err(e) if is_link && e.kind() == io::ErrorKind::NotFound => {
            return Ok(Target::Replace {
                file: dangling_link_target(path).map_err(write_err)?,
                existing: None,
            })
        }
        Err(e) => return Err(write_err(e)),
    };
    if is_link {
        if let Some(stream) = standard_stream(&meta) {
            return Ok(stream);
        }
    }
    match kind(&meta) {
        Kind::Directory => Err(OutputError::IsDirectory {
            path: path.to_path_buf(),
        }),
        Kind::InPlace(was) => Ok(Target::InPlace(was)),
        Kind::Other(kind) => Err(OutputError::Unsupported {
            path: path.to_path_buf(),
            kind,
        }),
        Kind::Regular if !is_link => Ok(Target::Replace {
            file: path.to_path_buf(),
            existing: Some(meta),
        }),
        Kind::Regular => {
            let file = fs::canonicalize(path).map_err(write_err)?;
            let now = fs::metadata(&file).map_err(write_err)?;
            if !same_file(&meta, &now) {
                return Err(OutputError::Changed {
                    path: path.to_path_buf(),
                    was: "symbolic link to a regular file",
                });
            }
            Ok(Target::Replace {
                file,
                existing: Some(meta),
            })
        }
    }
}

/// Refuses the symbolic link `path`, a file of the output directory `dir`, unless the file it
/// leads to (resolved, existing or not) lies within `dir` resolved.
fn link_within(path: &Path, dir: &Path) -> Result<(), OutputError> {
    let write_err = |source| OutputError::Write {
        path: path.to_path_buf(),
        source,
    };
    let home = fs::canonicalize(dir).map_err(write_err)?;
    let target = match fs::canonicalize(path) {
        Ok(t) => t,
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            // a link to a missing file: where that file would be created
            let missing = dangling_link_target(path).map_err(write_err)?;
            match (missing.parent().map(fs::canonicalize), missing.file_name()) {
                (Some(Ok(parent)), Some(name)) => parent.join(name),
                _ => missing,
            }
        }
        Err(e) => return Err(write_err(e)),
    };
    if target.starts_with(&home) {
        Ok(())
    } else {
        Err(OutputError::LinkLeavesDir {
            path: path.to_path_buf(),
            target,
            dir: dir.to_path_buf(),
        })
    }
}

/// The missing file at the end of the chain of symbolic links starting at `path`.
fn dangling_link_target(path: &Path) -> io::Result<PathBuf> {
    let mut at = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match fs::symlink_metadata(&at) {
            Ok(m) if m.file_type().is_symlink() => {
                let to = fs::read_link(&at)?;
                at = match at.parent() {
                    Some(dir) if to.is_relative() => dir.join(to),
                    _ => to,
                };
            }
            Ok(_) => {
                return Err(io::Error::other(
                    "the file the symbolic link points to appeared while being resolved",
                ))
            }
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(at),
            Err(e) => return Err(e),
        }
    }
    Err(io::Error::other(format!(
        "more than {MAX_LINKS} levels of symbolic links"
    )))
}

/// Whether two metadata describe the same file (device and inode); `false` where unknown.
fn same_file(a: &Metadata, b: &Metadata) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        a.dev() == b.dev() && a.ino() == b.ino()
    }
    #[cfg(not(unix))]
    {
        let _ = (a, b);
        false
    }
}

/// [`Target::Stdout`] or [`Target::Stderr`] if `meta` is the file behind that stream.
fn standard_stream(meta: &Metadata) -> Option<Target> {
    #[cfg(unix)]
    {
        use std::os::fd::{AsFd, BorrowedFd};
        let behind = |fd: BorrowedFd| -> Option<Metadata> {
            File::from(fd.try_clone_to_owned().ok()?).metadata().ok()
        };
        if behind(io::stdout().as_fd()).is_some_and(|m| same_file(&m, meta)) {
            return Some(Target::Stdout);
        }
        if behind(io::stderr().as_fd()).is_some_and(|m| same_file(&m, meta)) {
            return Some(Target::Stderr);
        }
        None
    }
    #[cfg(not(unix))]
    {
        let _ = meta;
        None
    }
}

/// Writes a character device or FIFO where it is: opened for writing, never created, truncated
/// or renamed over; checked after opening to still be what it was.
fn in_place(path: &Path, was: &'static str, bytes: &[u8]) -> Result<(), OutputError> {
    let write_err = |source| OutputError::Write {
        path: path.to_path_buf(),
        source,
    };
    let mut f = OpenOptions::new()
        .write(true)
        .open(path)
        .map_err(write_err)?;
    let meta = f.metadata().map_err(write_err)?;
    if !matches!(kind(&meta), Kind::InPlace(_)) {
        return Err(OutputError::Changed {
            path: path.to_path_buf(),
            was,
        });
    }
    f.write_all(bytes)
        .and_then(|_| f.flush())
        .map_err(write_err)
}

/// Replaces (or creates) the regular file `file` atomically through a new temporary file beside
/// it; `existing` is the file's metadata if it exists (its permissions are kept).
fn replace(file: &Path, existing: Option<&Metadata>, bytes: &[u8]) -> io::Result<()> {
    let dir = match file.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut prefix = OsString::from(".");
    prefix.push(file.file_name().unwrap_or_default());
    prefix.push(".");
    let mut builder = tempfile::Builder::new();
    builder
        .prefix(&prefix)
        .suffix(TEMP_SUFFIX)
        .rand_bytes(TEMP_RANDOM_CHARS);
    #[cfg(unix)]
    let new_file_mode = {
        use std::os::unix::fs::PermissionsExt;
        // as `File::create`: read-write for all, less the umask
        fs::Permissions::from_mode(0o666)
    };
    #[cfg(unix)]
    builder.permissions(new_file_mode);
    let mut tmp = builder.tempfile_in(dir)?;
    if let Some(meta) = existing {
        tmp.as_file().set_permissions(meta.permissions())?;
    }
    tmp.write_all(bytes)?;
    tmp.as_file().sync_all()?;
    // On failure the returned temporary file is dropped, which deletes it.
    tmp.persist(file).map_err(|e| e.error)?;
    // Make the rename itself durable; a failure here does not undo the write.
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn new_and_existing_files_are_replaced_and_no_temporary_file_remains() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.csv");
        write_file(&p, b"one\n").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"one\n");
        write_file(&p, b"two\n").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"two\n");
        assert_eq!(names(dir.path()), ["out.csv"]);
    }

    #[cfg(unix)]
    #[test]
    fn permissions_of_an_existing_file_are_kept() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.csv");
        fs::write(&p, "old").unwrap();
        fs::set_permissions(&p, fs::Permissions::from_mode(0o640)).unwrap();
        write_file(&p, b"new").unwrap();
        assert_eq!(
            fs::metadata(&p).unwrap().permissions().mode() & 0o777,
            0o640
        );
    }

    #[cfg(unix)]
    #[test]
    fn links_are_followed_to_existing_and_missing_files() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        fs::write(d.join("target.csv"), "old").unwrap();
        std::os::unix::fs::symlink("target.csv", d.join("link.csv")).unwrap();
        write_file(&d.join("link.csv"), b"new").unwrap();
        assert!(fs::symlink_metadata(d.join("link.csv"))
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(fs::read(d.join("target.csv")).unwrap(), b"new");

        fs::create_dir(d.join("sub")).unwrap();
        std::os::unix::fs::symlink("sub/missing.csv", d.join("dangling")).unwrap();
        std::os::unix::fs::symlink("dangling", d.join("chain")).unwrap();
        write_file(&d.join("chain"), b"made").unwrap();
        assert_eq!(fs::read(d.join("sub/missing.csv")).unwrap(), b"made");
        assert!(fs::symlink_metadata(d.join("chain"))
            .unwrap()
            .file_type()
            .is_symlink());
    }

    #[cfg(unix)]
    #[test]
    fn in_an_output_directory_a_link_is_followed_only_within_it() {
        use std::os::unix::fs::symlink;
        let tmp = tempfile::tempdir().unwrap();
        let (out, victim) = (tmp.path().join("out"), tmp.path().join("victim.txt"));
        fs::create_dir_all(out.join("sub")).unwrap();
        fs::write(&victim, "victim").unwrap();
        // leading out: refused, the victim untouched, the link kept
        symlink(&victim, out.join("a.csv")).unwrap();
        symlink("../missing.csv", out.join("b.csv")).unwrap();
        symlink("/proc/self/fd/1", out.join("c.csv")).unwrap();
        for name in ["a.csv", "b.csv", "c.csv"] {
            let e = write_in_dir(&out, &out.join(name), b"new").unwrap_err();
            assert!(
                matches!(e, OutputError::LinkLeavesDir { .. }),
                "{name}: {e}"
            );
            assert!(
                e.to_string().contains("outside the output directory"),
                "{e}"
            );
        }
        assert_eq!(fs::read(&victim).unwrap(), b"victim");
        assert!(!tmp.path().join("missing.csv").exists());
        let e = write_in_dir(&out, &out.join("a.csv"), b"new").unwrap_err();
        let m = e.to_string();
        let target = fs::canonicalize(&victim).unwrap();
        assert!(
            m.starts_with(&format!(
                "{}: is a symbolic link to '{}'",
                out.join("a.csv").display(),
                target.display()
            )),
            "{m}"
        );
        // the same link named by the user: followed
        write_file(&out.join("a.csv"), b"named").unwrap();
        assert_eq!(fs::read(&victim).unwrap(), b"named");
        // leading within: followed, to an existing and to a missing file
        fs::write(out.join("sub/t.csv"), "old").unwrap();
        symlink("sub/t.csv", out.join("d.csv")).unwrap();
        symlink("sub/new.csv", out.join("e.csv")).unwrap();
        write_in_dir(&out, &out.join("d.csv"), b"d").unwrap();
        write_in_dir(&out, &out.join("e.csv"), b"e").unwrap();
        assert_eq!(fs::read(out.join("sub/t.csv")).unwrap(), b"d");
        assert_eq!(fs::read(out.join("sub/new.csv")).unwrap(), b"e");
        // no link: as write_file
        write_in_dir(&out, &out.join("f.csv"), b"f").unwrap();
        assert_eq!(fs::read(out.join("f.csv")).unwrap(), b"f");
    }

    #[test]
    fn a_directory_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let e = write_file(dir.path(), b"x").unwrap_err();
        assert!(matches!(e, OutputError::IsDirectory { .. }), "{e}");
        assert!(e.to_string().contains("is a directory"), "{e}");
    }

    #[cfg(unix)]
    #[test]
    fn a_link_loop_is_an_error_not_a_hang() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        std::os::unix::fs::symlink("b", d.join("a")).unwrap();
        std::os::unix::fs::symlink("a", d.join("b")).unwrap();
        let e = write_file(&d.join("a"), b"x").unwrap_err();
        assert!(matches!(e, OutputError::Write { .. }), "{e}");
    }

    #[cfg(unix)]
    #[test]
    fn only_a_regular_file_is_removed_as_stale() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        fs::write(d.join("old.csv"), "old").unwrap();
        fs::write(d.join("target.csv"), "kept").unwrap();
        std::os::unix::fs::symlink("target.csv", d.join("link.csv")).unwrap();
        fs::create_dir(d.join("dir.csv")).unwrap();
        assert!(remove_stale(&d.join("old.csv")).unwrap());
        assert!(!remove_stale(&d.join("missing.csv")).unwrap());
        assert!(!remove_stale(&d.join("link.csv")).unwrap());
        assert!(!remove_stale(&d.join("dir.csv")).unwrap());
        assert_eq!(names(d), ["dir.csv", "link.csv", "target.csv"]);
        assert_eq!(fs::read(d.join("target.csv")).unwrap(), b"kept");
    }

    #[cfg(unix)]
    #[test]
    fn dev_null_is_written_in_place() {
        write_file(Path::new("/dev/null"), b"nothing").unwrap();
        let m = fs::symlink_metadata("/dev/null").unwrap();
        use std::os::unix::fs::FileTypeExt;
        assert!(m.file_type().is_char_device());
    }
}
