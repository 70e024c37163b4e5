//! Cycle sequences and parked phases: `park:SECONDS` (at rest, engine off) and `A+B+…`
//! (phases driven back to back in one run, e.g. `park:1800+sc03+hwfet`; docs/cli.md).

use super::Cycle;

/// A parked phase of `seconds`: standing still with the engine off.
pub fn park(seconds: f64) -> Cycle {
    let mut c = Cycle::new(
        format!("park:{seconds}"),
        vec![0.0, seconds],
        vec![0.0, 0.0],
    );
    c.parked_s = vec![(0.0, seconds)];
    c
}

/// Parse `park:SECONDS`, or `None` when `spec` is not a parked phase.
pub fn parse_park(spec: &str) -> Option<Result<Cycle, String>> {
    let s = spec.strip_prefix("park:")?;
    Some(match s.trim().parse::<f64>() {
        Ok(t) if t.is_finite() && t > 0.0 && t <= 30.0 * 86_400.0 => Ok(park(t)),
        _ => Err(format!(
            "cycle `{spec}`: a parked phase is `park:SECONDS` with 0 < SECONDS ≤ 2592000 (30 days), not `{s}`"
        )),
    })
}

/// The phases driven back to back: times run on, each phase's first sample merges with the
/// last phase's end (both standing: the EPA cycles start and end at rest), grade is kept
/// (flat where a phase has none; at a junction the phase before's, or the next one's first
/// where the phase before is flat), parked spans move with their phase.
pub fn join(spec: &str, parts: Vec<Cycle>) -> Result<Cycle, String> {
    let mut t = vec![0.0];
    let mut v = vec![parts.first().map_or(0.0, |c| c.speed_mps[0])];
    let first_grade = |c: &Cycle| c.grade.first().copied().unwrap_or(0.0);
    let mut g = vec![parts.first().map_or(0.0, first_grade)];
    let mut graded_before = true;
    let mut parked = Vec::new();
    let any_grade = parts.iter().any(|c| !c.grade.is_empty());
    for c in &parts {
        if c.track.is_some() || c.xy_m.is_some() {
            return Err(format!(
                "cycle `{spec}`: `{}` has a track or positions; only speed-time cycles and parked phases join into a sequence",
                c.name
            ));
        }
        let t0 = *t.last().unwrap();
        let v_end = *v.last().unwrap();
        if (c.speed_mps[0] - v_end).abs() > 0.01 {
            return Err(format!(
                "cycle `{spec}`: `{}` starts at {:.2} m/s where the phase before ends at {v_end:.2} m/s",
                c.name, c.speed_mps[0]
            ));
        }
        for &(a, b) in &c.parked_s {
            parked.push((t0 + a, t0 + b));
        }
        // The junction's grade: the phase before's last, unless it has none (review30 #3:
        // every phase's first grade was dropped, 2.5 % of a climb that starts at one).
        if !graded_before {
            *g.last_mut().expect("one sample") = first_grade(c);
        }
        graded_before = !c.grade.is_empty();
        for i in 1..c.time_s.len() {
            t.push(t0 + c.time_s[i]);
            v.push(c.speed_mps[i]);
            g.push(c.grade.get(i).copied().unwrap_or(0.0));
        }
    }
    let mut out = Cycle::new(spec, t, v);
    if any_grade {
        out.grade = g;
    }
    out.parked_s = parked;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A climb joined to itself is the climb twice, its first grade kept; a flat phase
    /// before a graded one takes the graded one's first grade at the junction.
    #[test]
    fn a_joined_climb_keeps_its_grades() {
        let mut climb = Cycle::new("c", vec![0.0, 1.0, 2.0], vec![20.0, 20.0, 20.0]);
        climb.grade = vec![0.1, 0.1, 0.1];
        let c = join("c+c", vec![climb.clone(), climb.clone()]).unwrap();
        assert_eq!(c.grade, vec![0.1; 5]);
        let flat = Cycle::new("f", vec![0.0, 1.0], vec![20.0, 20.0]);
        let c = join("f+c", vec![flat, climb]).unwrap();
        assert_eq!(c.grade, vec![0.0, 0.1, 0.1, 0.1]);
    }

    #[test]
    fn park_then_drive_is_one_cycle() {
        let drive = Cycle::new("d", vec![0.0, 10.0, 20.0], vec![0.0, 10.0, 0.0]);
        let c = join("park:60+d", vec![park(60.0), drive]).unwrap();
        assert_eq!(c.time_s, vec![0.0, 60.0, 70.0, 80.0]);
        assert_eq!(c.speed_mps, vec![0.0, 0.0, 10.0, 0.0]);
        // Distance only from the drive: 2 × ½ · 10 s · 10 m/s.
        assert!((c.total_distance_m() - 100.0).abs() < 1e-12);
        assert!(c.is_parked(0.0) && c.is_parked(59.9));
        assert!(!c.is_parked(60.0) && !c.is_parked(75.0));
        assert!(parse_park("park:-5").unwrap().is_err());
        assert!(parse_park("park:x").unwrap().is_err());
        assert!(parse_park("udds").is_none());
    }
}
