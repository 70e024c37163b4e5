//! `cabin validate`: the validation cases of docs/validation.md, model against published
//! values.

use super::{Fail, cycles_dir, out, threads};
use clap::Args;
use std::process::ExitCode;

#[derive(Args)]
pub struct ValidateArgs {
    /// Only the cases whose id contains this (e.g. `ev_`, `thesis`).
    #[arg(long)]
    only: Option<String>,
    /// Worker threads for the many-run cases (default: every core).
    #[arg(long, value_parser = super::count, allow_negative_numbers = true)]
    jobs: Option<usize>,
    /// One line per check, the published figure beside the model's (about 135 columns;
    /// the default fits 80, the published figure under each row).
    #[arg(long)]
    wide: bool,
    /// Also write every check as JSON (case, figure, model, band, unit, basis, pass, note),
    /// for a script or a CI job to read.
    #[arg(long)]
    json: Option<std::path::PathBuf>,
}

pub fn run(a: ValidateArgs) -> Result<ExitCode, Fail> {
    use crate::validate;
    let only = a.only;
    let cases: Vec<_> = validate::cases()
        .into_iter()
        .filter(|c| only.as_deref().is_none_or(|o| c.id.contains(o)))
        .collect();
    if cases.is_empty() {
        let ids: Vec<&str> = validate::cases().iter().map(|c| c.id).collect();
        return Err(format!(
            "--only {}: no validation case's id contains it (cases: {})",
            only.as_deref().unwrap_or(""),
            ids.join(", ")
        )
        .into());
    }
    if let Some(path) = &a.json {
        crate::output::paths::check(&[], &[("--json", path.as_path())])?;
    }
    let rows = validate::run(&cases, &cycles_dir(), threads(a.jobs));
    if let Some(path) = &a.json {
        let text =
            serde_json::to_string_pretty(&validate::rows_json(&rows)).map_err(|e| e.to_string())?;
        crate::output::paths::write_whole("--json", path, |w| {
            std::io::Write::write_all(w, (text + "\n").as_bytes())
        })?;
    }
    let report = if a.wide {
        validate::table_wide(&rows)
    } else {
        validate::table(&rows)
    };
    out(&report)?;
    Ok(if rows.iter().all(|r| r.pass) {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
