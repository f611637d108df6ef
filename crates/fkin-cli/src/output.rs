//! Output files: checked before any work starts, written atomically.
//!
//! Every command that writes files goes through here, so that
//! - an output never replaces one of the command's inputs,
//! - two outputs of one run never share a path,
//! - `-` means standard output,
//! - an output whose folder is missing or not writable is an error before
//!   the work starts, and
//! - a failed run leaves no partial file: data goes to a temporary file in
//!   the destination's folder, renamed over the destination on success
//!   (and removed when a signal stops the run, see [`crate::interrupt`]);
//! - an existing destination that is not a regular file (`/dev/null`, a
//!   named pipe, `/dev/stdout`) is written in place, never replaced.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::CliError;

/// Where one output goes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Target {
    /// Standard output (`-`).
    Stdout,
    /// A file path.
    File(PathBuf),
}

/// Where a checked output goes.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Dest {
    Stdout,
    /// A regular file (or none yet): replaced by the temporary file.
    File(PathBuf),
    /// An existing file that is not a regular one (a device, a named pipe):
    /// opened for writing when the output is written, not replaced.
    Device(PathBuf),
}

impl Target {
    /// `-` is standard output; anything else a path.
    pub fn parse(text: &Path) -> Target {
        if text == Path::new("-") {
            Target::Stdout
        } else {
            Target::File(text.to_path_buf())
        }
    }
}

/// The absolute, symlink-free form of `path` where it exists, or of its
/// folder joined with its name where only the folder exists.
fn identity(path: &Path) -> Option<PathBuf> {
    identity_within(path, 8)
}

/// [`identity`], following at most `links` dangling symbolic links: a link
/// to a file not made yet is written through, as `cp` does, not replaced.
fn identity_within(path: &Path, links: usize) -> Option<PathBuf> {
    if let Ok(p) = path.canonicalize() {
        return Some(p);
    }
    if let (Ok(target), Some(more)) = (std::fs::read_link(path), links.checked_sub(1)) {
        let folder = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        return identity_within(&folder.join(target), more);
    }
    let name = path.file_name()?;
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    parent.canonicalize().ok().map(|p| p.join(name))
}

/// Checks a run's outputs against its inputs and each other, before the
/// work starts: `outputs` are `(option, path)` pairs such as
/// `("--png", "w.png")`. Opens each file output's temporary file, so that a
/// folder that is missing or not writable is reported now.
///
/// # Errors
/// An output that is one of `inputs`, two outputs with one path, more than
/// one output to standard output, or a destination that cannot be written.
pub fn prepare(inputs: &[&Path], outputs: &[(&str, &Path)]) -> Result<Vec<Pending>, CliError> {
    let input_ids: Vec<(PathBuf, &Path)> = inputs
        .iter()
        .filter_map(|p| identity(p).map(|id| (id, *p)))
        .collect();
    let mut seen: Vec<(PathBuf, &str)> = Vec::new();
    let mut stdout_by: Option<&str> = None;
    let mut pending = Vec::with_capacity(outputs.len());
    for &(option, path) in outputs {
        match Target::parse(path) {
            Target::Stdout => {
                if let Some(first) = stdout_by {
                    return Err(CliError(format!(
                        "{first} and {option} both write to standard output ('-'); give one of them a file"
                    )));
                }
                stdout_by = Some(option);
                pending.push(Pending {
                    target: Dest::Stdout,
                    temp: None,
                });
            }
            Target::File(file) => {
                if std::fs::metadata(&file).is_ok_and(|m| !m.is_file() && !m.is_dir()) {
                    // Not replaceable: renaming over `/dev/null` would turn
                    // the device into a file, and a reader of a pipe would
                    // get nothing.
                    if let Some(id) = identity(&file) {
                        if let Some((_, other)) = seen.iter().find(|(i, _)| *i == id) {
                            return Err(CliError(format!(
                                "{other} and {option} both write to {}; give each output its own path",
                                file.display()
                            )));
                        }
                        seen.push((id, option));
                    }
                    pending.push(Pending {
                        target: Dest::Device(file),
                        temp: None,
                    });
                    continue;
                }
                if file.is_dir() {
                    return Err(CliError(format!(
                        "{option} {}: is a folder; give a file name",
                        file.display()
                    )));
                }
                let Some(id) = identity(&file) else {
                    return Err(CliError(format!(
                        "{option} {}: its folder does not exist",
                        file.display()
                    )));
                };
                if let Some((_, input)) = input_ids.iter().find(|(i, _)| *i == id) {
                    return Err(CliError(format!(
                        "{option} {} would overwrite the input {}; choose another output path",
                        file.display(),
                        input.display()
                    )));
                }
                if let Some((_, other)) = seen.iter().find(|(i, _)| *i == id) {
                    return Err(CliError(format!(
                        "{other} and {option} both write to {}; give each output its own path",
                        file.display()
                    )));
                }
                seen.push((id.clone(), option));
                let temp = temp_path(&id);
                File::create(&temp).map_err(|e| {
                    CliError(format!("{option} {}: cannot write: {e}", file.display()))
                })?;
                crate::interrupt::register(&temp);
                pending.push(Pending {
                    target: Dest::File(id),
                    temp: Some(temp),
                });
            }
        }
    }
    Ok(pending)
}

fn temp_path(dest: &Path) -> PathBuf {
    let name = dest
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    dest.with_file_name(format!(".{name}.fkin-{}.tmp", std::process::id()))
}

/// An output checked by [`prepare`], not yet written. Dropped without
/// [`Pending::write`] or [`Pending::commit`], it removes its temporary file.
#[derive(Debug)]
pub struct Pending {
    target: Dest,
    temp: Option<PathBuf>,
}

impl Pending {
    /// An error when this output is one of `read`, the files a run read
    /// besides those named on the command line (a xacro file's includes):
    /// writing it would replace what the run was made from.
    pub fn check_not_read(&self, option: &str, read: &[PathBuf]) -> Result<(), CliError> {
        let Dest::File(target) = &self.target else {
            return Ok(());
        };
        match read.iter().find(|p| identity(p).as_ref() == Some(target)) {
            Some(p) => Err(CliError(format!(
                "{option} {} would overwrite {}, which the expansion read; choose another output path",
                target.display(),
                p.display()
            ))),
            None => Ok(()),
        }
    }

    /// Writes `bytes` and puts the file in place (or writes to `stdout`).
    ///
    /// # Errors
    /// I/O errors, with the destination's path.
    pub fn write(self, bytes: &[u8], stdout: &mut dyn Write) -> Result<(), CliError> {
        let mut w = self.writer()?;
        w.write_all(bytes).map_err(|e| w.error(e))?;
        w.commit(stdout)
    }

    /// Writes `bytes` to the temporary file, not yet in place (see
    /// [`Writer::ready`]).
    ///
    /// # Errors
    /// I/O errors, with the destination's path.
    pub fn ready(self, bytes: &[u8]) -> Result<Ready, CliError> {
        let mut w = self.writer()?;
        w.write_all(bytes).map_err(|e| w.error(e))?;
        w.ready()
    }

    /// A buffered writer into the temporary file (for streamed outputs);
    /// finish it with [`Writer::commit`].
    ///
    /// # Errors
    /// When the temporary file cannot be opened.
    pub fn writer(mut self) -> Result<Writer, CliError> {
        let sink = match (&self.temp, &self.target) {
            (Some(temp), _) => {
                let f = File::create(temp).map_err(|e| self.error_for(e))?;
                Sink::File(BufWriter::with_capacity(1 << 16, f))
            }
            (None, Dest::Device(path)) => {
                let f = File::options()
                    .write(true)
                    .open(path)
                    .map_err(|e| self.error_for(e))?;
                Sink::Device(BufWriter::with_capacity(1 << 16, f))
            }
            (None, _) => Sink::Buffer(Vec::new()),
        };
        let temp = self.temp.take();
        Ok(Writer {
            target: self.target.clone(),
            temp,
            sink,
        })
    }

    fn error_for(&self, e: std::io::Error) -> CliError {
        self.target.error(e)
    }
}

impl Drop for Pending {
    fn drop(&mut self) {
        if let Some(temp) = self.temp.take() {
            let _ = std::fs::remove_file(&temp);
            crate::interrupt::unregister(&temp);
        }
    }
}

impl Dest {
    fn error(&self, e: std::io::Error) -> CliError {
        match self {
            // A reader that closed the pipe (`| head`) took what it wanted.
            Dest::Stdout if e.kind() == std::io::ErrorKind::BrokenPipe => {
                CliError(crate::BROKEN_PIPE.to_string())
            }
            Dest::Stdout => CliError(format!("writing standard output: {e}")),
            Dest::File(p) | Dest::Device(p) => {
                CliError(format!("cannot write {}: {e}", p.display()))
            }
        }
    }
}

enum Sink {
    File(BufWriter<File>),
    /// Straight into a device or pipe.
    Device(BufWriter<File>),
    Buffer(Vec<u8>),
}

/// A streamed output: bytes go to a temporary file (or a buffer for standard
/// output) until [`Writer::commit`]; dropped uncommitted, nothing is left.
pub struct Writer {
    target: Dest,
    temp: Option<PathBuf>,
    sink: Sink,
}

impl Writer {
    /// The error for an I/O failure on this output.
    pub fn error(&self, e: std::io::Error) -> CliError {
        self.target.error(e)
    }

    /// Flushes and renames the temporary file over the destination, or
    /// copies the buffer to `stdout`.
    ///
    /// # Errors
    /// I/O errors, with the destination's path.
    pub fn commit(mut self, stdout: &mut dyn Write) -> Result<(), CliError> {
        let sink = std::mem::replace(&mut self.sink, Sink::Buffer(Vec::new()));
        match sink {
            Sink::Buffer(bytes) => stdout.write_all(&bytes).map_err(|e| self.error(e)),
            Sink::Device(w) => w
                .into_inner()
                .map(drop)
                .map_err(|e| self.error(e.into_error())),
            Sink::File(w) => {
                let f = w.into_inner().map_err(|e| self.error(e.into_error()))?;
                f.sync_all().map_err(|e| self.error(e))?;
                drop(f);
                let temp = self
                    .temp
                    .take()
                    .ok_or_else(|| CliError("internal: output committed twice".to_string()))?;
                let Dest::File(dest) = &self.target else {
                    return Err(CliError("internal: file output without a path".into()));
                };
                let renamed = std::fs::rename(&temp, dest).map_err(|e| {
                    let _ = std::fs::remove_file(&temp);
                    self.error(e)
                });
                crate::interrupt::unregister(&temp);
                renamed
            }
        }
    }
}

impl Writer {
    /// Flushes everything written (and syncs a temporary file) without
    /// putting the file in place: a run with several outputs readies them
    /// all, then commits them, so that a failure on one leaves none.
    ///
    /// # Errors
    /// I/O errors, with the destination's path.
    pub fn ready(mut self) -> Result<Ready, CliError> {
        match &mut self.sink {
            Sink::File(w) => {
                w.flush().map_err(|e| self.target.error(e))?;
                w.get_ref().sync_all().map_err(|e| self.target.error(e))?;
            }
            Sink::Device(w) => w.flush().map_err(|e| self.target.error(e))?,
            Sink::Buffer(_) => {}
        }
        Ok(Ready(self))
    }
}

/// An output written in full ([`Writer::ready`], [`Pending::ready`]), put
/// in place by [`Ready::commit`]; dropped, nothing is left.
pub struct Ready(Writer);

impl Ready {
    /// Renames the temporary file over the destination (or writes the
    /// buffer to `stdout`).
    ///
    /// # Errors
    /// I/O errors, with the destination's path.
    pub fn commit(self, stdout: &mut dyn Write) -> Result<(), CliError> {
        self.0.commit(stdout)
    }
}

impl Write for Writer {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match &mut self.sink {
            Sink::File(w) | Sink::Device(w) => w.write(buf),
            Sink::Buffer(v) => v.write(buf),
        }
    }
    fn flush(&mut self) -> std::io::Result<()> {
        match &mut self.sink {
            Sink::File(w) | Sink::Device(w) => w.flush(),
            Sink::Buffer(_) => Ok(()),
        }
    }
}

impl Drop for Writer {
    fn drop(&mut self) {
        if let Some(temp) = self.temp.take() {
            let _ = std::fs::remove_file(&temp);
            crate::interrupt::unregister(&temp);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("fkin-output-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("scratch folder");
        dir
    }

    #[test]
    fn output_equal_to_input_is_refused() {
        let dir = scratch("input");
        let input = dir.join("r.urdf");
        std::fs::write(&input, "<robot/>").expect("write input");
        let err = prepare(&[&input], &[("-o", &input)]).expect_err("must refuse");
        assert!(err.0.contains("would overwrite the input"), "{}", err.0);
        // The same file through another spelling.
        let other = dir.join(".").join("r.urdf");
        assert!(prepare(&[&input], &[("-o", &other)]).is_err());
        assert_eq!(
            std::fs::read_to_string(&input).expect("read input"),
            "<robot/>"
        );
    }

    #[test]
    fn two_outputs_on_one_path_are_refused() {
        let dir = scratch("twice");
        let out = dir.join("a.png");
        let err = prepare(&[], &[("--png", &out), ("--ply", &out)]).expect_err("must refuse");
        assert!(err.0.contains("both write to"), "{}", err.0);
        let dash = Path::new("-");
        assert!(prepare(&[], &[("--csv", dash), ("--ply", dash)]).is_err());
    }

    #[cfg(unix)]
    #[test]
    fn a_symbolic_link_is_written_through_even_before_its_file_exists() {
        let dir = scratch("link");
        for existing in [true, false] {
            let target = dir.join(format!("target-{existing}.toml"));
            let link = dir.join(format!("link-{existing}.toml"));
            if existing {
                std::fs::write(&target, "old").expect("write");
            }
            std::os::unix::fs::symlink(target.file_name().expect("name"), &link).expect("link");
            let mut p = prepare(&[], &[("-o", &link)]).expect("prepare");
            p.remove(0).write(b"new", &mut Vec::new()).expect("write");
            assert!(std::fs::symlink_metadata(&link)
                .expect("link")
                .file_type()
                .is_symlink());
            assert_eq!(std::fs::read_to_string(&target).expect("target"), "new");
        }
    }

    #[test]
    fn missing_folder_is_reported_before_work() {
        let dir = scratch("missing");
        let out = dir.join("no/such/folder/x.svg");
        let err = prepare(&[], &[("-o", &out)]).expect_err("must refuse");
        assert!(err.0.contains("does not exist"), "{}", err.0);
    }

    #[test]
    fn dropped_output_leaves_nothing_and_committed_replaces() {
        let dir = scratch("atomic");
        let out = dir.join("x.txt");
        std::fs::write(&out, "old").expect("write");
        {
            let mut p = prepare(&[], &[("-o", &out)]).expect("prepare");
            let mut w = p.remove(0).writer().expect("writer");
            w.write_all(b"partial").expect("write");
            // dropped: a failed run
        }
        assert_eq!(std::fs::read_to_string(&out).expect("read"), "old");
        let leftovers = std::fs::read_dir(&dir).expect("list").count();
        assert_eq!(leftovers, 1, "temporary file left behind");
        let mut p = prepare(&[], &[("-o", &out)]).expect("prepare");
        let mut sink = Vec::new();
        p.remove(0).write(b"new", &mut sink).expect("commit");
        assert_eq!(std::fs::read_to_string(&out).expect("read"), "new");
        assert_eq!(std::fs::read_dir(&dir).expect("list").count(), 1);
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn devices_and_pipes_are_written_in_place_not_replaced() {
        let null = Path::new("/dev/null");
        assert!(!std::fs::metadata(null).expect("stat").is_file());
        let mut p = prepare(&[], &[("-o", null)]).expect("prepare");
        p.remove(0).write(b"text", &mut Vec::new()).expect("write");
        assert!(
            !std::fs::metadata(null).expect("stat").is_file(),
            "/dev/null replaced"
        );
        // A full device is an error with its path, and stays a device.
        let full = Path::new("/dev/full");
        let mut p = prepare(&[], &[("-o", full)]).expect("prepare");
        let err = p
            .remove(0)
            .write(b"text", &mut Vec::new())
            .expect_err("full");
        assert!(err.0.contains("/dev/full"), "{}", err.0);
        assert!(!std::fs::metadata(full).expect("stat").is_file());
        // Twice the same device is still refused.
        assert!(prepare(&[], &[("-o", null), ("--png", null)]).is_err());
    }

    #[test]
    fn dash_goes_to_stdout() {
        let mut p = prepare(&[], &[("-o", Path::new("-"))]).expect("prepare");
        let mut sink = Vec::new();
        p.remove(0).write(b"text", &mut sink).expect("write");
        assert_eq!(sink, b"text");
    }
}
