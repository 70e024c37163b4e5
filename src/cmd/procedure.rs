//! `cabin procedure sc03|ac17`: an EPA air-conditioning test, AC on against AC off.

use super::{ConfigArgs, Fail, cycles_dir, out};
use crate::run;
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct ProcedureArgs {
    /// `sc03` or `ac17`.
    name: String,
    #[command(flatten)]
    cfg: ConfigArgs,
    /// Write the report as JSON.
    #[arg(long)]
    json: Option<PathBuf>,
}

pub fn run(a: ProcedureArgs) -> Result<ExitCode, Fail> {
    // The procedure's runs poll no flag: a signal ends it at once, with its status and
    // without a half-written --json (crate::stop).
    let _stop = crate::stop::Stop::headless();
    let cfg = a.cfg;
    if let Some(path) = &a.json {
        // The report never replaces one of the files the procedure reads.
        let c = run::build_config(&cfg.config, &cfg.sets)?;
        let read = run::read_files(&c, "", &cycles_dir());
        let inputs: Vec<(&str, &std::path::Path)> = cfg
            .config
            .iter()
            .map(|p| ("--config", p.as_path()))
            .chain(read.iter().map(|(f, p)| (*f, p.as_path())))
            .collect();
        crate::output::paths::check(&inputs, &[("--json", path.as_path())])?;
    }
    let runs = crate::stop::doing(
        "the procedure's two runs (AC on, AC off): the report and --json are written only \
         when both have ended",
    );
    let r = crate::procedure::run_procedure(&a.name, &cfg.config, &cfg.sets)?;
    drop(runs);
    if let Some(path) = a.json {
        let text = serde_json::to_string_pretty(&r).map_err(|e| e.to_string())?;
        crate::output::paths::write_whole("--json", &path, |w| {
            std::io::Write::write_all(w, (text + "\n").as_bytes())
        })?;
    }
    out(&crate::procedure::table(&r))?;
    Ok(ExitCode::SUCCESS)
}
