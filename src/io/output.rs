//! Outputs written atomically (a temporary file in the target directory, renamed into place),
//! so a reader never sees half a file. What is written is rendered by [`crate::report`].

pub(crate) use crate::io::sink::OutputError;
use std::path::Path;

/// Writes `bytes` to `path` by the rules of [`crate::io::sink`] (atomic replace of a regular file,
/// in place for a device or FIFO, through symbolic links, directories refused).
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    crate::io::sink::write_file(path, bytes)
}

/// Writes `bytes` to `path`, a file of the output directory `dir`, by the rules of
/// [`crate::io::sink`], a symbolic link followed only where it leads within `dir`.
pub(crate) fn write_in_dir(dir: &Path, path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    crate::io::sink::write_in_dir(dir, path, bytes)
}
