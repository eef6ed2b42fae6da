//! Files: inputs read with a size bound, outputs written whole or not at all (issue 16).
//!
//! **Reading.** Every file a command reads (scene, model, golden) goes through [`read_text`],
//! which stops after a limit ([`crate::limits`]): `plan /dev/zero` or a scene of tens of
//! megabytes is refused after reading at most the limit, before anything is parsed.
//!
//! **Writing.** A command stages its files in an [`Outputs`] set, handed over only when the
//! command's work succeeded. [`Outputs::stage`] writes each file to a temporary file in the
//! target's own directory; [`Staged::publish`] renames them all into place (a rename within a
//! directory replaces the target atomically) once every one is written and the report is on
//! stdout (`output::finish`). When any write fails, stdout's included, nothing is renamed: the
//! temporary files are removed, and so are the directories the staging created. A target
//! that exists and is not a regular file (`/dev/null`, a FIFO) is written in place instead,
//! while staging: renaming over a device would replace the device.
//!
//! **Checks before the work.** [`check_output_dir`] and [`check_output_file`] catch what can be
//! seen in advance (a file where a directory must go, a directory where a file must go, a
//! missing parent directory, an output that is also an input) as bad input, exit code 2.
//! Failures while writing are exit code 1 ([`CliError::write`]).

use crate::error::CliError;
use std::collections::BTreeSet;
use std::fs;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

/// Reads a UTF-8 text file of at most `limit` bytes; `what` names the kind of file in the
/// message of one that is too large. Every failure is bad input (exit code 2).
pub fn read_text(path: &Path, limit: u64, what: &str) -> Result<String, CliError> {
    let cannot = |e: &dyn std::fmt::Display| {
        CliError::input(format!("{}: cannot read: {e}", path.display()))
    };
    let file = fs::File::open(path).map_err(|e| cannot(&e))?;
    if file.metadata().is_ok_and(|m| m.is_dir()) {
        return Err(cannot(&"is a directory"));
    }
    let mut bytes = Vec::new();
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| cannot(&e))?;
    if bytes.len() as u64 > limit {
        return Err(CliError::input(format!(
            "{}: larger than {limit} bytes, the limit for {what}",
            path.display()
        )));
    }
    String::from_utf8(bytes).map_err(|e| {
        CliError::input(format!(
            "{}: not UTF-8 text (invalid byte at offset {})",
            path.display(),
            e.utf8_error().valid_up_to()
        ))
    })
}

/// Checks, before the work, that `dir` is or can become a directory: it is a directory, or
/// its nearest existing ancestor is one. A failure is bad input.
pub fn check_output_dir(dir: &Path) -> Result<(), CliError> {
    let cannot = |why: String| CliError::input(format!("{}: cannot create: {why}", dir.display()));
    let existing = dir
        .ancestors()
        .find(|a| a.as_os_str().is_empty() || fs::metadata(a).is_ok());
    match existing {
        Some(a) if a.as_os_str().is_empty() || a.is_dir() => Ok(()),
        Some(a) if a == dir => Err(cannot("it exists and is not a directory".into())),
        Some(a) => Err(cannot(format!("{} is not a directory", a.display()))),
        None => Ok(()),
    }
}

/// Checks, before the work, that `file` can be written: it is not a directory and its
/// directory exists. A failure is bad input.
pub fn check_output_file(file: &Path) -> Result<(), CliError> {
    let cannot = |why: String| CliError::input(format!("{}: cannot write: {why}", file.display()));
    if file.is_dir() {
        return Err(cannot("it is a directory".into()));
    }
    if file.file_name().is_none() {
        return Err(cannot("not a file name".into()));
    }
    let dir = parent_dir(file);
    if !dir.is_dir() {
        return Err(cannot(format!(
            "directory {} does not exist",
            dir.display()
        )));
    }
    Ok(())
}

/// Refuses, before the work, output files that name one file twice or name an input
/// (`--csv scene.toml` would overwrite the scene). `outputs` and `inputs` are (what, path).
pub fn check_distinct(outputs: &[(&str, &Path)], inputs: &[(&str, &Path)]) -> Result<(), CliError> {
    for (i, (what, path)) in outputs.iter().enumerate() {
        let id = identity(path);
        let clash = outputs
            .iter()
            .take(i)
            .chain(inputs)
            .find(|(_, other)| identity(other) == id);
        if let Some((other, _)) = clash {
            return Err(CliError::input(format!(
                "{}: {what} names the same file as {other}",
                path.display()
            )));
        }
    }
    Ok(())
}

/// The directory a file name is in (`.` for a bare name).
fn parent_dir(file: &Path) -> &Path {
    match file.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// A path's identity for comparisons: the canonical path of the file, else of its directory
/// joined with its name, else the path itself.
fn identity(path: &Path) -> PathBuf {
    if let Ok(p) = fs::canonicalize(path) {
        return p;
    }
    match (fs::canonicalize(parent_dir(path)), path.file_name()) {
        (Ok(dir), Some(name)) => dir.join(name),
        _ => path.to_path_buf(),
    }
}

/// The files one command writes, staged in memory until [`Outputs::commit`].
#[derive(Debug, Default)]
pub struct Outputs {
    staged: Vec<(PathBuf, Vec<u8>)>,
}

/// Where a staged file goes.
enum Target {
    /// A regular file (or none yet): temporary file beside it, then rename.
    Replace(PathBuf),
    /// Something else that exists (`/dev/null`, a FIFO): written in place.
    InPlace,
}

impl Outputs {
    /// No files.
    pub fn new() -> Outputs {
        Outputs::default()
    }

    /// Stages `bytes` for `path`.
    pub fn add(&mut self, path: PathBuf, bytes: Vec<u8>) {
        self.staged.push((path, bytes));
    }

    /// The staged paths, in the order they were added.
    pub fn paths(&self) -> impl Iterator<Item = &Path> {
        self.staged.iter().map(|(p, _)| p.as_path())
    }

    /// Writes every staged file whole or not at all (see the module doc): [`Outputs::stage`],
    /// then [`Staged::publish`].
    pub fn commit(self) -> Result<(), CliError> {
        self.stage()?.publish()
    }

    /// Writes every staged file to its temporary file (and the in-place targets), creating
    /// missing directories. Nothing is in place yet: dropping the result removes the
    /// temporary files and the directories it created. Exit code 1 on a write error, 2 when
    /// two staged files are one file.
    pub fn stage(self) -> Result<Staged, CliError> {
        let mut seen = BTreeSet::new();
        for p in self.paths() {
            if !seen.insert(identity(p)) {
                return Err(CliError::input(format!(
                    "{}: two outputs of this command name this one file",
                    p.display()
                )));
            }
        }
        let mut staged = Staged::default();
        let mut in_place = Vec::new();
        for (path, bytes) in &self.staged {
            match target(path)? {
                Target::InPlace => in_place.push((path, bytes)),
                Target::Replace(real) => {
                    let dir = parent_dir(&real).to_path_buf();
                    create_dirs(&dir, &mut staged.created)?;
                    let tmp = write_temp(&dir, &real, bytes)?;
                    staged.pending.push((tmp, real));
                }
            }
        }
        for (path, bytes) in in_place {
            let written = fs::OpenOptions::new()
                .write(true)
                .open(path)
                .and_then(|mut f| f.write_all(bytes).and_then(|()| f.flush()));
            written.map_err(|e| cannot_write(path, &e))?;
        }
        Ok(staged)
    }
}

/// Outputs written to temporary files, waiting to be renamed into place by
/// [`Staged::publish`]; dropped unpublished, it removes its temporary files and the
/// directories it created.
#[derive(Debug, Default)]
pub struct Staged {
    pending: Vec<(tempfile::NamedTempFile, PathBuf)>,
    created: Vec<PathBuf>,
}

impl Staged {
    /// Renames every temporary file onto its target. A rename within one directory does not
    /// fail for want of space; should one fail anyway, the targets renamed before it stay.
    pub fn publish(mut self) -> Result<(), CliError> {
        for (tmp, real) in std::mem::take(&mut self.pending) {
            tmp.persist(&real)
                .map_err(|e| cannot_write(&real, &e.error))?;
        }
        // Published: the directories hold outputs now.
        self.created.clear();
        Ok(())
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        // Temporary files first (each removes itself), then the directories made for them
        // (`remove_dir` only removes an empty one).
        self.pending.clear();
        for dir in self.created.iter().rev() {
            let _ = fs::remove_dir(dir);
        }
    }
}

fn cannot_write(path: &Path, e: &dyn std::fmt::Display) -> CliError {
    CliError::write(format!("{}: cannot write: {e}", path.display()))
}

fn target(path: &Path) -> Result<Target, CliError> {
    match fs::metadata(path) {
        Ok(m) if m.is_dir() => Err(cannot_write(path, &"it is a directory")),
        Ok(m) if m.is_file() => {
            // Through a symbolic link: replace the file it points to, keep the link.
            let is_link = fs::symlink_metadata(path).is_ok_and(|l| l.file_type().is_symlink());
            let real = if is_link {
                fs::canonicalize(path).map_err(|e| cannot_write(path, &e))?
            } else {
                path.to_path_buf()
            };
            Ok(Target::Replace(real))
        }
        Ok(_) => Ok(Target::InPlace),
        Err(_) => Ok(Target::Replace(path.to_path_buf())),
    }
}

/// Creates `dir` and its missing ancestors, recording each directory it created.
fn create_dirs(dir: &Path, created: &mut Vec<PathBuf>) -> Result<(), CliError> {
    let missing: Vec<&Path> = dir
        .ancestors()
        .take_while(|a| !a.as_os_str().is_empty() && fs::metadata(a).is_err())
        .collect();
    for d in missing.into_iter().rev() {
        match fs::create_dir(d) {
            Ok(()) => created.push(d.to_path_buf()),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && d.is_dir() => {}
            Err(e) => {
                return Err(CliError::write(format!(
                    "{}: cannot create directory: {e}",
                    d.display()
                )));
            }
        }
    }
    Ok(())
}

/// Writes `bytes` to a new temporary file in `dir` (named after `target`, hidden), flushed
/// to the disk; the file is removed again when the handle is dropped unpersisted.
fn write_temp(
    dir: &Path,
    target: &Path,
    bytes: &[u8],
) -> Result<tempfile::NamedTempFile, CliError> {
    let name = target
        .file_name()
        .map_or_else(|| "output".into(), |n| n.to_string_lossy());
    let prefix = format!(".{name}.");
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".tmp");
    #[cfg(unix)]
    {
        // What `File::create` would give (0o666 less the umask), or the replaced file's mode.
        use std::os::unix::fs::PermissionsExt;
        let mode = fs::metadata(target).map_or(0o666, |m| m.permissions().mode() & 0o7777);
        builder.permissions(fs::Permissions::from_mode(mode));
    }
    let mut tmp = builder
        .tempfile_in(dir)
        .map_err(|e| cannot_write(target, &e))?;
    tmp.write_all(bytes)
        .and_then(|()| tmp.as_file().sync_all())
        .map_err(|e| cannot_write(target, &e))?;
    Ok(tmp)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outputs_are_renamed_only_when_every_one_is_written() {
        let dir = tempfile::tempdir().unwrap();
        let good = dir.path().join("new/a.txt");
        let mut out = Outputs::new();
        out.add(good.clone(), b"a".to_vec());
        // /dev/full takes the open but refuses the bytes.
        out.add(PathBuf::from("/dev/full"), b"b".to_vec());
        let e = out.commit().unwrap_err();
        assert_eq!(e.code, 1);
        assert!(e.message.contains("/dev/full"), "{}", e.message);
        assert!(!good.exists() && !dir.path().join("new").exists());
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0, "nothing left");

        let mut out = Outputs::new();
        out.add(good.clone(), b"a".to_vec());
        out.add(PathBuf::from("/dev/null"), b"b".to_vec());
        out.commit().unwrap();
        assert_eq!(fs::read(&good).unwrap(), b"a");
        let names: Vec<_> = fs::read_dir(good.parent().unwrap()).unwrap().collect();
        assert_eq!(names.len(), 1, "no temporary file left");
    }

    #[test]
    fn a_symlinked_output_replaces_its_target_and_keeps_the_link() {
        let dir = tempfile::tempdir().unwrap();
        let real = dir.path().join("real.txt");
        fs::write(&real, "old").unwrap();
        let link = dir.path().join("link.txt");
        std::os::unix::fs::symlink(&real, &link).unwrap();
        let mut out = Outputs::new();
        out.add(link.clone(), b"new".to_vec());
        out.commit().unwrap();
        assert!(
            fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(fs::read(&real).unwrap(), b"new");
    }

    #[test]
    fn reading_stops_at_the_limit() {
        let e = read_text(Path::new("/dev/zero"), 1024, "a test file").unwrap_err();
        assert_eq!(e.code, 2);
        assert!(
            e.message.contains("larger than 1024 bytes"),
            "{}",
            e.message
        );
        let e = read_text(Path::new("/"), 1024, "a test file").unwrap_err();
        assert!(e.message.contains("is a directory"), "{}", e.message);
    }

    #[test]
    fn output_paths_are_checked_before_the_work() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("f");
        fs::write(&file, "x").unwrap();
        assert!(check_output_dir(&dir.path().join("a/b")).is_ok());
        assert!(check_output_dir(&file).is_err());
        assert!(check_output_dir(&file.join("sub")).is_err());
        assert!(check_output_file(&file).is_ok());
        assert!(check_output_file(dir.path()).is_err());
        assert!(check_output_file(&dir.path().join("no/such.csv")).is_err());
        let same = dir.path().join("./f");
        assert!(check_distinct(&[("--csv", &file), ("--markdown", &same)], &[]).is_err());
        assert!(check_distinct(&[("--csv", &file)], &[("the scene", &same)]).is_err());
        assert!(check_distinct(&[("--csv", &file)], &[("the scene", dir.path())]).is_ok());
    }
}
