//! The key tables a run of `kinspline interpolate` reads: one (a file, or `-` for standard
//! input), written where `-o` says as always; or, with `--output-dir`, a batch: the files
//! named, each folder named replaced by its pose tables.

use std::path::{Path, PathBuf};

use kinspline_io::Input;

use crate::errors::CliError;

/// The extensions (ignoring case) of the files a folder contributes: `.csv` and `.tsv`, the
/// names comma-, semicolon- and tab-separated tables are saved under (the reader detects the
/// delimiter). Not `.txt`, which a folder of recordings often holds as notes; a file named on
/// the command line is read whatever its extension.
pub const TABLE_EXTENSIONS: [&str; 2] = ["csv", "tsv"];

/// What to interpolate.
pub enum KeyTables {
    /// One table.
    One(Input),
    /// Several, in the order given, each folder's tables in its place sorted by name; each
    /// is written into `dir`.
    Batch { files: Vec<PathBuf>, dir: PathBuf },
}

/// The key tables of `keys` (the command line's inputs) and `--output-dir`.
pub fn find_key_tables(keys: &[String], output_dir: Option<&Path>) -> Result<KeyTables, CliError> {
    if keys.len() > 1 && keys.iter().any(|k| k == "-") {
        return Err(CliError::Usage(format!(
            "- (standard input) can only be the only input, not one of {}: name the files instead",
            keys.len()
        )));
    }
    let Some(dir) = output_dir else {
        let [key] = keys else {
            return Err(CliError::Usage(format!(
                "{} inputs need --output-dir DIR (one output each, named after its input); -o writes one output",
                keys.len()
            )));
        };
        if Path::new(key).is_dir() {
            return Err(CliError::Io(format!("{key}: is a directory (its pose tables need --output-dir DIR)")));
        }
        return Ok(KeyTables::One(Input::parse(key)));
    };
    if keys == ["-"] {
        return Err(CliError::Usage(
            "- (standard input) has no file name to name an output in --output-dir by: use -o".into(),
        ));
    }
    let mut files = Vec::new();
    for key in keys {
        let path = PathBuf::from(key);
        if path.is_dir() {
            files.extend(folder_tables(key, &path)?);
        } else {
            files.push(path);
        }
    }
    Ok(KeyTables::Batch { files, dir: dir.to_path_buf() })
}

/// The pose tables in the folder `path` (named `name` on the command line): its files with
/// one of [`TABLE_EXTENSIONS`], hidden ones (`.name`) left out, sorted by name; subfolders
/// are not read. None is an error naming the folder.
fn folder_tables(name: &str, path: &Path) -> Result<Vec<PathBuf>, CliError> {
    let unreadable = |e: std::io::Error| CliError::Io(format!("{name}: cannot read the folder: {e}"));
    let mut tables = Vec::new();
    for entry in std::fs::read_dir(path).map_err(unreadable)? {
        let entry = entry.map_err(unreadable)?;
        let file_name = entry.file_name();
        let hidden = file_name.to_string_lossy().starts_with('.');
        let p = entry.path();
        if !hidden && is_table_name(&p) && p.is_file() {
            tables.push(p);
        }
    }
    if tables.is_empty() {
        let ext = TABLE_EXTENSIONS.map(|e| format!(".{e}")).join(" or ");
        return Err(CliError::Usage(format!(
            "{name}: no pose tables in the folder (files ending in {ext}; subfolders are not read)"
        )));
    }
    tables.sort_by(|a, b| a.file_name().cmp(&b.file_name()));
    Ok(tables)
}

/// Whether the file name ends in one of [`TABLE_EXTENSIONS`].
fn is_table_name(path: &Path) -> bool {
    let ext = path.extension().map(|e| e.to_string_lossy().to_lowercase());
    ext.is_some_and(|e| TABLE_EXTENSIONS.contains(&e.as_str()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_folder_gives_its_tables_sorted_and_nothing_else() {
        let d = tempfile::tempdir().unwrap();
        for name in ["b.csv", "a.TSV", "notes.txt", ".hidden.csv", "c.csv.bak"] {
            std::fs::write(d.path().join(name), "x").unwrap();
        }
        std::fs::create_dir(d.path().join("sub.csv")).unwrap();
        let dir = d.path().display().to_string();
        let KeyTables::Batch { files, .. } = find_key_tables(&[dir], Some(Path::new("out"))).unwrap() else {
            panic!("a batch")
        };
        let names: Vec<_> = files.iter().map(|f| f.file_name().unwrap().to_string_lossy().into_owned()).collect();
        assert_eq!(names, ["a.TSV", "b.csv"]);
    }
}
