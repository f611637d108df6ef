//! Where a robot comes from: a built-in name or a DH table file.

use std::path::PathBuf;

use clap::Args as ClapArgs;
use fkin::dh::DhTable;
use fkin::{robots, Model};

use crate::CliError;

/// The robot options shared by every command.
#[derive(ClapArgs, Debug, Clone)]
pub struct RobotArgs {
    /// A built-in robot (see `fkin robots`); the default is puma560.
    #[arg(long, value_name = "NAME", conflicts_with_all = ["dh"])]
    pub robot: Option<String>,
    /// A DH table file (TOML; see the README for the format).
    #[arg(long, value_name = "FILE")]
    pub dh: Option<PathBuf>,
}

/// A resolved robot.
pub struct Robot {
    /// Name shown in outputs.
    pub name: String,
    /// The compiled model.
    pub model: Model,
    /// The DH table, when the robot came from one.
    pub dh: Option<DhTable>,
}

impl RobotArgs {
    /// Loads the robot these options name.
    pub fn load(&self) -> Result<Robot, CliError> {
        if let Some(path) = &self.dh {
            let table = read_dh(path)?;
            let model = table
                .to_model()
                .map_err(|e| format!("{}: {e}", path.display()))?;
            return Ok(Robot {
                name: table.name.clone(),
                model,
                dh: Some(table),
            });
        }
        let name = self.robot.as_deref().unwrap_or(robots::DEFAULT);
        let Some(table) = robots::dh(name) else {
            let names: Vec<&str> = robots::ALL.iter().map(|r| r.0).collect();
            return Err(CliError(format!(
                "unknown robot '{name}'; built-in robots are: {} (or give --dh FILE)",
                names.join(", ")
            )));
        };
        let model = table.to_model()?;
        Ok(Robot {
            name: name.to_string(),
            model,
            dh: Some(table),
        })
    }
}

/// Reads and parses a DH table file, with the offending line in the message.
pub fn read_dh(path: &std::path::Path) -> Result<DhTable, CliError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read DH table '{}': {e}", path.display()))?;
    DhTable::from_toml(&text, &path.display().to_string()).map_err(|e| {
        CliError(format!(
            "{e}\n  | {}\n  | {}^",
            e.source_line,
            " ".repeat(e.column.saturating_sub(1))
        ))
    })
}
