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
    #[arg(long)]
    jobs: Option<usize>,
    /// One line per check, the published figure beside the model's (about 135 columns;
    /// the default fits 80, the published figure under each row).
    #[arg(long)]
    wide: bool,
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
    let rows = validate::run(&cases, &cycles_dir(), threads(a.jobs));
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
