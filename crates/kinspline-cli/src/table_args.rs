//! How an input pose table is split into fields: the options shared by every subcommand that
//! reads one.

use clap::Args;
use kinspline_io::TableOptions;

use crate::errors::CliError;

/// Field delimiter and decimal mark of an input table.
#[derive(Args, Clone, Debug)]
#[command(next_help_heading = "Table options")]
pub struct TableArgs {
    /// Field delimiter of the input table: `,`, `;` or `tab` (default: detected from the header).
    #[arg(long, value_parser = parse_delimiter)]
    pub delimiter: Option<u8>,
    /// Numbers written with a decimal comma (`0,5`); the default with a `;` delimiter.
    #[arg(long)]
    pub decimal_comma: bool,
}

/// `,`, `;` or `tab` (or a literal tab).
fn parse_delimiter(s: &str) -> Result<u8, String> {
    match s {
        "," | "comma" => Ok(b','),
        ";" | "semicolon" => Ok(b';'),
        "tab" | "\t" | "\\t" => Ok(b'\t'),
        _ => Err(format!("'{s}' is not one of ',', ';', tab")),
    }
}

impl TableArgs {
    /// The reading options with this parameter column.
    pub fn options(&self, parameter: &str) -> Result<TableOptions, CliError> {
        if self.decimal_comma && self.delimiter == Some(b',') {
            return Err(CliError::Usage(
                "--decimal-comma needs a delimiter other than ',' (e.g. --delimiter ';')".into(),
            ));
        }
        Ok(TableOptions {
            parameter: parameter.to_string(),
            delimiter: self.delimiter,
            decimal_comma: self.decimal_comma.then_some(true),
            ..TableOptions::default()
        })
    }
}
