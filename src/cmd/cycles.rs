//! `cabin cycles`: the drive cycles with their statistics.

use super::{Fail, cycles_dir, out};
use crate::output::stdio::warn;
use clap::Args;
use std::process::ExitCode;

#[derive(Args)]
pub struct CyclesArgs {
    /// Print a JSON array instead of a table.
    #[arg(long)]
    json: bool,
}

pub fn run(a: CyclesArgs) -> Result<ExitCode, Fail> {
    let list = crate::cycle::list(&cycles_dir());
    if a.json {
        let ok: Vec<_> = list.iter().filter_map(|r| r.as_ref().ok()).collect();
        out(&format!(
            "{}\n",
            serde_json::to_string_pretty(&ok).map_err(|e| e.to_string())?
        ))?;
    } else {
        let mut t = format!(
            "{:<22} {:>9} {:>10} {:>10} {:>10} {:>6}  source\n",
            "cycle", "duration", "distance", "max", "mean", "idle"
        );
        for s in list.iter().filter_map(|r| r.as_ref().ok()) {
            // A route's climb after its source (the other cycles have none to show).
            let climb = match (s.elevation_gain_m, s.elevation_loss_m) {
                (Some(u), Some(d)) => format!(" (elevation +{u:.0} m, -{d:.0} m)"),
                _ => String::new(),
            };
            t.push_str(&format!(
                "{:<22} {:>7.0} s {:>7.2} km {:>5.1} km/h {:>5.1} km/h {:>5.1}%  {}{climb}\n",
                s.name,
                s.duration_s,
                s.distance_m / 1e3,
                s.max_speed_mps * 3.6,
                s.mean_speed_mps * 3.6,
                s.idle_share * 100.0,
                s.source
            ));
        }
        out(&t)?;
    }
    for e in list.iter().filter_map(|r| r.as_ref().err()) {
        warn(&format!("warning: {e}"));
    }
    Ok(ExitCode::SUCCESS)
}
