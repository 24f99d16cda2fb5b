//! Inputs and outputs by path or `-` (standard input / output), with outputs written atomically:
//! a temporary file in the destination's directory, renamed over the destination only when
//! everything has been written and flushed. An interrupted or failed run leaves no partial file
//! under the output's name, and an output that would overwrite one of the inputs is refused.

use std::fs::File;
use std::io::{self, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

/// The OS error without the temporary file's path that `tempfile` adds to its messages (the
/// user named the destination, not the temporary file).
fn plain(e: io::Error) -> io::Error {
    if let Some(code) = e.raw_os_error() {
        return io::Error::from_raw_os_error(code);
    }
    let mut source = e.get_ref().and_then(|inner| std::error::Error::source(inner));
    while let Some(s) = source {
        if let Some(code) = s.downcast_ref::<io::Error>().and_then(io::Error::raw_os_error) {
            return io::Error::from_raw_os_error(code);
        }
        source = s.source();
    }
    // tempfile formats its wrapped errors as "<os error> at path <temporary file>".
    let text = e.to_string();
    match text.find(" at path ") {
        Some(i) => io::Error::new(e.kind(), text[..i].to_string()),
        None => e,
    }
}

/// Where data comes from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Input {
    /// Standard input (`-`).
    Stdin,
    /// A file.
    File(PathBuf),
}

impl Input {
    /// `-` is standard input, anything else a path.
    pub fn parse(s: &str) -> Self {
        if s == "-" {
            Input::Stdin
        } else {
            Input::File(PathBuf::from(s))
        }
    }

    /// The name used in messages.
    pub fn display_name(&self) -> String {
        match self {
            Input::Stdin => "<stdin>".into(),
            Input::File(p) => p.display().to_string(),
        }
    }

    /// Reads everything, opened read-only.
    pub fn read_all(&self) -> Result<Vec<u8>, OutputError> {
        let mut buf = Vec::new();
        match self {
            Input::Stdin => io::stdin()
                .lock()
                .read_to_end(&mut buf)
                .map_err(|e| OutputError::Read { path: "<stdin>".into(), source: e })?,
            Input::File(p) => {
                if p.is_dir() {
                    return Err(OutputError::IsDirectory { path: p.display().to_string() });
                }
                File::open(p)
                    .and_then(|mut f| f.read_to_end(&mut buf))
                    .map_err(|e| OutputError::Read { path: p.display().to_string(), source: e })?
            }
        };
        Ok(buf)
    }
}

/// Errors of opening, reading or writing files.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// An input could not be read.
    #[error("{path}: cannot read: {source}")]
    Read {
        /// The path.
        path: String,
        /// The cause.
        source: io::Error,
    },
    /// A path that must be a file is a directory.
    #[error("{path}: is a directory")]
    IsDirectory {
        /// The path.
        path: String,
    },
    /// The output would overwrite an input.
    #[error("{path}: refusing to overwrite an input file; choose another output")]
    WouldOverwriteInput {
        /// The path.
        path: String,
    },
    /// Writing failed (nothing was left under the output's name).
    #[error("{path}: cannot write: {source}")]
    Write {
        /// The path.
        path: String,
        /// The cause.
        source: io::Error,
    },
}

/// An output being written: standard output, or a temporary file that becomes the destination
/// on [`Output::commit`]. Dropping it without committing removes the temporary file.
pub struct Output {
    target: Target,
    name: String,
}

enum Target {
    Stdout(BufWriter<io::Stdout>),
    /// A device or pipe (e.g. `/dev/null`, a FIFO): written in place, it cannot be renamed over.
    Special(BufWriter<File>),
    File {
        writer: BufWriter<tempfile::NamedTempFile>,
        dest: PathBuf,
        /// Bytes handed to the file so far, and how many of them write-back was started for.
        written: u64,
        flushed_from: u64,
    },
}

/// Write-back of a file output is started every this many bytes (Linux), so that the disk
/// works while the rest is computed and the final `fsync` waits only for the last stretch
/// instead of the whole file.
#[cfg(target_os = "linux")]
const WRITE_BACK_EVERY: u64 = 32 << 20;

/// Starts (does not wait for) the write-back of `len` bytes of `file` from `offset`
/// (`sync_file_range(2)` with `SYNC_FILE_RANGE_WRITE`). Failure is ignored: the `fsync` of
/// [`Output::commit`] still writes and checks everything.
#[cfg(target_os = "linux")]
fn start_write_back(file: &File, offset: u64, len: u64) {
    use std::os::fd::AsRawFd;
    let (Ok(offset), Ok(len)) = (i64::try_from(offset), i64::try_from(len)) else { return };
    // SAFETY: the descriptor is open for the lifetime of `file`; the call only reads its
    // arguments.
    let _ = unsafe { libc::sync_file_range(file.as_raw_fd(), offset, len, libc::SYNC_FILE_RANGE_WRITE) };
}

impl Output {
    /// Opens `spec` (`-` for standard output) for writing, refusing any path that is the same
    /// file as one of `inputs`.
    pub fn create(spec: &str, inputs: &[&Input]) -> Result<Self, OutputError> {
        if spec == "-" {
            return Ok(Output { target: Target::Stdout(BufWriter::new(io::stdout())), name: "<stdout>".into() });
        }
        Output::create_file(Path::new(spec), inputs)
    }

    /// Opens the file `dest` for writing (a path whatever its spelling: `-` is a file named
    /// `-` here), refusing it if it is the same file as one of `inputs`.
    pub fn create_file(dest: &Path, inputs: &[&Input]) -> Result<Self, OutputError> {
        let dest = dest.to_path_buf();
        let name = dest.display().to_string();
        if dest.is_dir() {
            return Err(OutputError::IsDirectory { path: name });
        }
        if let Ok(meta) = std::fs::metadata(&dest) {
            if !meta.file_type().is_file() {
                let f = std::fs::OpenOptions::new()
                    .write(true)
                    .open(&dest)
                    .map_err(|e| OutputError::Write { path: name.clone(), source: e })?;
                return Ok(Output { target: Target::Special(BufWriter::new(f)), name });
            }
        }
        for input in inputs {
            if let Input::File(p) = input {
                if same_file::is_same_file(p, &dest).unwrap_or(false) {
                    return Err(OutputError::WouldOverwriteInput { path: name });
                }
            }
        }
        let dir = match dest.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let tmp = tempfile::Builder::new()
            .prefix(".kinspline-")
            .suffix(".partial")
            .tempfile_in(&dir)
            .map_err(|e| OutputError::Write { path: name.clone(), source: plain(e) })?;
        let target = Target::File { writer: BufWriter::new(tmp), dest, written: 0, flushed_from: 0 };
        Ok(Output { target, name })
    }

    /// The name used in messages.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Flushes and, for a file, renames the temporary file over the destination.
    pub fn commit(self) -> Result<(), OutputError> {
        let name = self.name;
        let err = |e: io::Error| OutputError::Write { path: name.clone(), source: plain(e) };
        match self.target {
            Target::Stdout(mut w) => w.flush().map_err(err),
            Target::Special(mut w) => w.flush().map_err(err),
            Target::File { writer, dest, .. } => {
                let tmp = writer.into_inner().map_err(|e| err(e.into_error()))?;
                // The temporary file is private (0600); give the output the permissions of the
                // file it replaces, or the usual rw-r--r-- for a new one.
                #[cfg(unix)]
                {
                    use std::os::unix::fs::PermissionsExt;
                    let mode = std::fs::metadata(&dest).map(|m| m.permissions().mode()).unwrap_or(0o644);
                    tmp.as_file().set_permissions(std::fs::Permissions::from_mode(mode)).map_err(err)?;
                }
                tmp.as_file().sync_all().map_err(err)?;
                tmp.persist(&dest).map_err(|e| err(e.error))?;
                Ok(())
            }
        }
    }
}

impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match &mut self.target {
            Target::Stdout(w) => w.write(buf),
            Target::Special(w) => w.write(buf),
            Target::File { writer, written, flushed_from, .. } => {
                let n = writer.write(buf).map_err(plain)?;
                #[cfg(target_os = "linux")]
                {
                    // What the buffer has passed on to the file.
                    *written += n as u64;
                    let in_file = *written - writer.buffer().len() as u64;
                    if in_file - *flushed_from >= WRITE_BACK_EVERY {
                        start_write_back(writer.get_ref().as_file(), *flushed_from, in_file - *flushed_from);
                        *flushed_from = in_file;
                    }
                }
                #[cfg(not(target_os = "linux"))]
                let _ = (written, flushed_from);
                Ok(n)
            }
        }
    }
    fn flush(&mut self) -> io::Result<()> {
        match &mut self.target {
            Target::Stdout(w) => w.flush(),
            Target::Special(w) => w.flush(),
            Target::File { writer, .. } => writer.flush(),
        }
    }
}

/// Writes a whole file atomically (for small outputs such as JSON reports).
pub fn write_atomically(path: &Path, inputs: &[&Input], bytes: &[u8]) -> Result<(), OutputError> {
    let mut out = Output::create(&path.display().to_string(), inputs)?;
    out.write_all(bytes).map_err(|e| OutputError::Write { path: path.display().to_string(), source: e })?;
    out.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uncommitted_output_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let dest = dir.path().join("out.csv");
        {
            let mut o = Output::create(dest.to_str().unwrap(), &[]).unwrap();
            o.write_all(b"partial").unwrap();
        }
        assert!(!dest.exists());
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0, "temporary file removed");
        let mut o = Output::create(dest.to_str().unwrap(), &[]).unwrap();
        o.write_all(b"done").unwrap();
        o.commit().unwrap();
        assert_eq!(std::fs::read(&dest).unwrap(), b"done");
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            assert_eq!(std::fs::metadata(&dest).unwrap().permissions().mode() & 0o777, 0o644);
        }
    }

    #[test]
    fn devices_are_written_in_place_not_replaced() {
        let mut o = Output::create("/dev/null", &[]).unwrap();
        o.write_all(b"discarded").unwrap();
        o.commit().unwrap();
        let meta = std::fs::metadata("/dev/null").unwrap();
        assert!(!meta.file_type().is_file(), "/dev/null is still a device");
    }

    #[test]
    fn refuses_to_overwrite_an_input() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("in.csv");
        std::fs::write(&p, "x").unwrap();
        let input = Input::File(p.clone());
        let other = dir.path().join(".").join("in.csv");
        assert!(matches!(
            Output::create(other.to_str().unwrap(), &[&input]),
            Err(OutputError::WouldOverwriteInput { .. })
        ));
        assert_eq!(std::fs::read(&p).unwrap(), b"x");
    }
}
