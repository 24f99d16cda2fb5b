//! `kinspline interpolate` on a batch of key tables: each file interpolated as a single-file
//! run would, into its own output in the `--output-dir` folder, several at once.
//!
//! The recipe ([`run`]): read the query file once (it applies to every table), name and check
//! every output before anything is written, create the folder, then interpolate the files,
//! several at once. Each file's messages are kept and printed as one block, in the order of
//! the inputs, as soon as the files before it are done; a file that fails is reported in its
//! block and the others are still written; a closing line counts them (exit code 1 when any
//! failed, as `--keep-going` does for bodies).
//!
//! The files are handed out in order to as many worker threads as rayon's pool has threads;
//! each file's own parallel work (its bodies, its chunks of rows) runs on that pool. The
//! workers are plain threads, not rayon tasks, so that a pool thread waiting inside one file
//! never picks up another whole file (rayon's work stealing would), which would hold back the
//! first file's output and every message block after it.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use kinspline_io::{Input, Output};

use crate::batch_outputs::{plan_outputs, Job};
use crate::cmd_interpolate::{interpolate_keys, read_keys, read_queries, Args, Queries};
use crate::errors::CliError;
use crate::messages::Messages;

/// The closing line names at most this many failed files, then counts them: each is
/// reported in full above, the closing line only points at them.
const NAMED_FAILURES: usize = 10;

pub fn run(a: &Args, files: Vec<PathBuf>, dir: &Path) -> Result<(), CliError> {
    let queries = read_queries(a)?;
    let others: Vec<&Input> = queries.iter().map(|q| &q.input).collect();
    let jobs = plan_outputs(files, dir, &others)?;
    std::fs::create_dir_all(dir)
        .map_err(|e| CliError::Io(format!("{}: cannot create the folder: {e}", dir.display())))?;
    let next = AtomicUsize::new(0);
    let printer = Mutex::new(InOrder::default());
    let failed = Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..rayon::current_num_threads().min(jobs.len()) {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(job) = jobs.get(i) else { break };
                let (block, ok) = interpolate_file(a, job, queries.as_ref());
                if !ok {
                    failed.lock().expect("no worker panicked").push(i);
                }
                printer.lock().expect("no worker panicked").done(i, block);
            });
        }
    });
    let mut failed = failed.into_inner().expect("no worker panicked");
    failed.sort_unstable();
    closing_line(a, &jobs, &failed, dir)
}

/// One file of the batch, read and written as a single-file run does: its block of messages
/// (its failure last) and whether it was written.
fn interpolate_file(a: &Args, job: &Job, queries: Option<&Queries>) -> (String, bool) {
    let input = Input::File(job.input.clone());
    let file = input.display_name();
    let messages = Messages::kept(&file);
    let result = read_keys(a, &input, &file, &messages).and_then(|table| {
        interpolate_keys(a, &input, &table, queries, |inputs| Output::create_file(&job.output, inputs), &messages)
    });
    if let Err(e) = &result {
        messages.say(e);
    }
    (messages.into_text(), result.is_ok())
}

/// `wrote 4 files to DIR` (unless --quiet), or the error `wrote 3 of 4 files to DIR; failed:
/// b.csv`.
fn closing_line(a: &Args, jobs: &[Job], failed: &[usize], dir: &Path) -> Result<(), CliError> {
    let (n, dir) = (jobs.len(), dir.display());
    if failed.is_empty() {
        if !a.quiet {
            Messages::Stderr.say(format_args!("wrote {n} file{} to {dir}", if n == 1 { "" } else { "s" }));
        }
        return Ok(());
    }
    let mut names: Vec<String> =
        failed.iter().take(NAMED_FAILURES).map(|&i| jobs[i].input.display().to_string()).collect();
    if failed.len() > NAMED_FAILURES {
        names.push(format!("… ({} in all, each reported above)", failed.len()));
    }
    Err(CliError::Data(format!("wrote {} of {n} files to {dir}; failed: {}", n - failed.len(), names.join(", "))))
}

/// Blocks of text printed on standard error in the order of their numbers, each as soon as
/// every earlier one has been.
#[derive(Default)]
struct InOrder {
    next: usize,
    waiting: BTreeMap<usize, String>,
}

impl InOrder {
    /// Block `i` is complete.
    fn done(&mut self, i: usize, block: String) {
        self.waiting.insert(i, block);
        while let Some(block) = self.waiting.remove(&self.next) {
            eprint!("{block}");
            self.next += 1;
        }
    }
}
