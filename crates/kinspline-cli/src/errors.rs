//! The command's errors and their exit codes, mapped in one place.

use std::fmt;

use kinspline_io::{OutputError, ReadError};

/// What went wrong, by exit code.
#[derive(Debug)]
pub enum CliError {
    /// Bad input data (exit code 1).
    Data(String),
    /// A usage error that clap could not catch (exit code 2).
    Usage(String),
    /// A file could not be read or written (exit code 3).
    Io(String),
    /// Standard output was closed by its reader (e.g. `| head`): stop quietly, exit code 0.
    BrokenPipe,
}

impl CliError {
    /// The process exit code.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Data(_) => 1,
            CliError::Usage(_) => 2,
            CliError::Io(_) => 3,
            CliError::BrokenPipe => 0,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Data(m) | CliError::Usage(m) | CliError::Io(m) => f.write_str(m),
            CliError::BrokenPipe => f.write_str("standard output closed"),
        }
    }
}

impl From<ReadError> for CliError {
    fn from(e: ReadError) -> Self {
        CliError::Data(e.to_string())
    }
}

impl From<OutputError> for CliError {
    fn from(e: OutputError) -> Self {
        match e {
            OutputError::Write { ref path, ref source }
                if path == "<stdout>" && source.kind() == std::io::ErrorKind::BrokenPipe =>
            {
                CliError::BrokenPipe
            }
            OutputError::WouldOverwriteInput { .. } => CliError::Usage(e.to_string()),
            _ => CliError::Io(e.to_string()),
        }
    }
}

/// A write error on an open output.
pub fn write_error(name: &str, e: std::io::Error) -> CliError {
    if e.kind() == std::io::ErrorKind::BrokenPipe && name == "<stdout>" {
        return CliError::BrokenPipe;
    }
    CliError::Io(format!("{name}: cannot write: {e}"))
}

/// Explains a library error in terms of the input file: key indices become file rows.
pub fn explain(e: &kinspline::Error, file: &str, body: Option<&str>, rows: &[usize]) -> CliError {
    use kinspline::Error as E;
    let row = |i: usize| rows.get(i).copied().unwrap_or(0);
    let whose = body.map(|b| format!(" (body '{b}')")).unwrap_or_default();
    let msg = match e {
        E::HalfTurn { first, second, angle_deg } => format!(
            "{file}:{}: the rotation from row {} to row {} is {angle_deg:.4}° (a half turn): the way round is undetermined; add a pose in between{whose}",
            row(*second),
            row(*first),
            row(*second)
        ),
        E::NotIncreasing { index, .. } | E::NonFinite { index, .. } | E::TooLarge { index } | E::ZeroQuaternion { index } | E::NotUnitQuaternion { index, .. } | E::DegenerateTangent { index } => {
            format!("{file}:{}: {e}{whose}", row(*index))
        }
        E::ReferenceOutOfRange { .. } | E::Unsupported(_) | E::InvalidPeriod { .. } => return CliError::Usage(format!("{e}")),
        _ => format!("{file}: {e}{whose}"),
    };
    CliError::Data(msg)
}
