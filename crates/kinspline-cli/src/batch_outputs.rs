//! Where each key table of a batch is written: `DIR/<its file name without the extension>.csv`,
//! checked before anything is written: no two inputs onto one output, no output onto an input.

use std::collections::HashMap;
use std::ffi::OsString;
use std::path::{Path, PathBuf};

use kinspline_io::Input;

use crate::errors::CliError;

/// The outputs' extension: they are comma-separated whatever their input's delimiter, and
/// named after the input without its own extension so that `a.tsv` gives `a.csv`.
const OUTPUT_EXTENSION: &str = "csv";

/// One file of a batch: the key table and the output it is written to.
pub struct Job {
    pub input: PathBuf,
    pub output: PathBuf,
}

/// Each of `files` with its output in `dir`, refused (usage error, nothing written) when two
/// would share an output or an output is one of the inputs (`files` or `others`, such as the
/// query file).
pub fn plan_outputs(files: Vec<PathBuf>, dir: &Path, others: &[&Input]) -> Result<Vec<Job>, CliError> {
    let jobs = files
        .into_iter()
        .map(|input| {
            let name = output_name(&input)?;
            Ok(Job { output: dir.join(name), input })
        })
        .collect::<Result<Vec<_>, CliError>>()?;
    check_shared_outputs(&jobs)?;
    check_no_input_overwritten(&jobs, others)?;
    Ok(jobs)
}

/// `<stem>.csv` for the input `path`.
fn output_name(path: &Path) -> Result<OsString, CliError> {
    let Some(stem) = path.file_stem() else {
        return Err(CliError::Usage(format!("{}: not a file name to name an output after", path.display())));
    };
    let mut name = stem.to_os_string();
    name.push(".");
    name.push(OUTPUT_EXTENSION);
    Ok(name)
}

/// Refuses two inputs with one output, naming both (every such pair). Names are compared
/// ignoring case, as the file systems of macOS and Windows do, so that a batch that works on
/// one system works on the others.
fn check_shared_outputs(jobs: &[Job]) -> Result<(), CliError> {
    let mut first: HashMap<String, &Job> = HashMap::new();
    let mut shared = Vec::new();
    for job in jobs {
        let key = job.output.to_string_lossy().to_lowercase();
        match first.get(&key) {
            Some(earlier) => shared.push(format!(
                "{} and {} would both be written to {}",
                earlier.input.display(),
                job.input.display(),
                earlier.output.display()
            )),
            None => {
                first.insert(key, job);
            }
        }
    }
    if shared.is_empty() {
        return Ok(());
    }
    Err(CliError::Usage(format!(
        "{} (an output is named after its input without the extension): rename one, or give it another --output-dir",
        shared.join("; ")
    )))
}

/// Refuses an output that already exists as one of the inputs (the same file after symbolic
/// links and `.`/`..` are resolved), as `-o` does.
fn check_no_input_overwritten(jobs: &[Job], others: &[&Input]) -> Result<(), CliError> {
    let other_paths = others.iter().filter_map(|i| match i {
        Input::File(p) => Some(p.as_path()),
        Input::Stdin => None,
    });
    let inputs: HashMap<PathBuf, &Path> = jobs
        .iter()
        .map(|j| j.input.as_path())
        .chain(other_paths)
        .filter_map(|p| Some((std::fs::canonicalize(p).ok()?, p)))
        .collect();
    for job in jobs {
        let Ok(output) = std::fs::canonicalize(&job.output) else { continue };
        if let Some(input) = inputs.get(&output) {
            return Err(CliError::Usage(format!(
                "{}: refusing to overwrite the input {}; choose another --output-dir",
                job.output.display(),
                input.display()
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outputs_are_named_after_the_input_and_never_shared() {
        let out = Path::new("out");
        let jobs = plan_outputs(vec!["d/a.tsv".into(), "b.keys.csv".into(), "c".into()], out, &[]).unwrap();
        let names: Vec<_> = jobs.iter().map(|j| j.output.display().to_string()).collect();
        assert_eq!(names, ["out/a.csv", "out/b.keys.csv", "out/c.csv"]);
        let Err(e) = plan_outputs(vec!["a.csv".into(), "d/A.tsv".into()], out, &[]) else { panic!("shared") };
        assert!(e.to_string().starts_with("a.csv and d/A.tsv would both be written to out/a.csv"), "{e}");
    }
}
