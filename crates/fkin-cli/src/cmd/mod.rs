//! One module per subcommand.

pub mod bench;
pub mod convert;
pub mod convert_dh;
pub mod dh;
pub mod jacobian;
pub mod pose;
pub mod workspace;

use std::io::Write;

use crate::CliResult;

/// `fkin robots`: the built-in robots.
pub fn robots(out: &mut impl Write) -> CliResult {
    for (name, about) in fkin::robots::ALL {
        let model = fkin::robots::by_name(name).ok_or("built-in robot failed to compile")?;
        writeln!(out, "{name:<12} {:>2} joints  {about}", model.nq())?;
    }
    Ok(())
}

/// Parses a comma- or space-separated list of numbers.
pub fn parse_values(text: &str, what: &str) -> Result<Vec<f64>, crate::CliError> {
    text.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|s| !s.is_empty())
        .enumerate()
        .map(|(i, s)| {
            let v: f64 = s.parse().map_err(|_| {
                crate::CliError(format!("{what}: value {} ('{s}') is not a number", i + 1))
            })?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(crate::CliError(format!(
                    "{what}: value {} ('{s}') is not finite",
                    i + 1
                )))
            }
        })
        .collect()
}
