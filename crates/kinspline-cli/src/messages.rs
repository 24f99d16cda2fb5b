//! Where a command's messages on standard error go (warnings, the default's choices, the
//! failures it reports and goes on after): straight to standard error, or kept for one file of
//! a batch and printed as that file's block, so that files interpolated in parallel never
//! interleave their lines.

use std::cell::RefCell;
use std::fmt::Display;

/// A destination for messages.
pub enum Messages {
    /// Each message printed at once (a single-file run).
    Stderr,
    /// Messages about `file`, one file of a batch, kept in order to be printed as one block.
    Kept { file: String, text: RefCell<String> },
}

impl Messages {
    /// Messages about `file`, kept.
    pub fn kept(file: &str) -> Self {
        Messages::Kept { file: file.to_string(), text: RefCell::new(String::new()) }
    }

    /// One message, printed as `kinspline: {message}` (its later lines as they are). Kept for
    /// a batch, it must say which file it is about: a message that begins with the file's name
    /// (every reading and building error, warning and choice of a pose table does) is kept as
    /// a single-file run prints it; any other (an output's error, a query file's, a count of
    /// failed bodies) gets `FILE: ` in front.
    pub fn say(&self, message: impl Display) {
        match self {
            Messages::Stderr => eprintln!("kinspline: {message}"),
            Messages::Kept { file, text } => {
                let message = message.to_string();
                let mut text = text.borrow_mut();
                text.push_str("kinspline: ");
                if !names(&message, file) {
                    text.push_str(file);
                    text.push_str(": ");
                }
                text.push_str(&message);
                text.push('\n');
            }
        }
    }

    /// Lines that continue the previous message (such as a table), as they are.
    pub fn continue_with(&self, lines: &str) {
        match self {
            Messages::Stderr => eprint!("{lines}"),
            Messages::Kept { text, .. } => text.borrow_mut().push_str(lines),
        }
    }

    /// Whether messages reach standard error as they are made (so that a progress bar may be
    /// drawn there).
    pub fn live(&self) -> bool {
        matches!(self, Messages::Stderr)
    }

    /// The kept messages, each line ended (nothing for [`Messages::Stderr`]).
    pub fn into_text(self) -> String {
        match self {
            Messages::Stderr => String::new(),
            Messages::Kept { text, .. } => text.into_inner(),
        }
    }
}

/// Whether `message` begins with `file`'s name (after a `warning: `), followed by a `:` or a
/// space (`keys.csv:3:6: …`, `keys.csv body a: …`), not merely by a longer name.
fn names(message: &str, file: &str) -> bool {
    let m = message.strip_prefix("warning: ").unwrap_or(message);
    m.strip_prefix(file).is_some_and(|rest| rest.starts_with([':', ' ']))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kept_messages_name_their_file_once() {
        let m = Messages::kept("dir/a.csv");
        m.say("dir/a.csv:3:6: column 'x': 'abc' is not a number");
        m.say("warning: dir/a.csv: 2 quaternion(s) normalised");
        m.say("dir/a.csv body b: configuration chosen by cross-validation: c2");
        m.continue_with("  table\n");
        m.say("q.csv:3: query 7 is outside the range [0, 2]");
        m.say("dir/a.csv2 is another file");
        assert_eq!(
            m.into_text(),
            "kinspline: dir/a.csv:3:6: column 'x': 'abc' is not a number\n\
             kinspline: warning: dir/a.csv: 2 quaternion(s) normalised\n\
             kinspline: dir/a.csv body b: configuration chosen by cross-validation: c2\n  table\n\
             kinspline: dir/a.csv: q.csv:3: query 7 is outside the range [0, 2]\n\
             kinspline: dir/a.csv: dir/a.csv2 is another file\n"
        );
    }
}
