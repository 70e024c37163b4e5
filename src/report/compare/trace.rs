//! The history a variant keeps as its rows stream by: the figures' series (thinned) and the
//! table's statistics and probes.

use super::*;

/// The most points a figure's series keeps. A longer run keeps every second row, then every
/// fourth, … (and always its last), so a variant's memory is flat in the run's length; the
/// table's figures are taken from every row as it streams by ([`Stats`], [`Probe`]).
pub const FIGURE_POINTS: usize = 4096;

/// The history a variant's figures draw (every row of a run of up to [`FIGURE_POINTS`] rows,
/// evenly thinned beyond), and the table's figures taken from every row.
#[derive(Debug, Clone)]
pub struct Trace {
    pub t_cabin: Vec<(f64, f64)>,
    pub t_vent: Vec<(f64, f64)>,
    pub t_amb: Vec<(f64, f64)>,
    pub rh_cabin: Vec<(f64, f64)>,
    pub rh_vent: Vec<(f64, f64)>,
    pub co2: Vec<(f64, f64)>,
    pub h_out: Vec<(f64, f64)>,
    pub speed: Vec<(f64, f64)>,
    pub loads: [Vec<(f64, f64)>; 9],
    /// Humidity ratios, kg/kg, for the psychrometric chart.
    pub w_cabin: Vec<(f64, f64)>,
    pub w_vent: Vec<(f64, f64)>,
    /// Every row's loads and h_out, for the means and peaks.
    pub stats: Stats,
    /// What the HVAC ran, over every row.
    pub ran: Ran,
    /// The cabin temperature and RH at the table's times.
    pub probes: Vec<Probe>,
    /// Rows seen, and the spacing (in rows) of the ones kept.
    rows: u64,
    every: u64,
    /// The latest row when it was not kept (added by `finish`, so a figure ends at the end).
    last: Option<Signals>,
}

/// Time means of a few signals over the rows: the trapezoid between each row and the next
/// (a run's last step, shorter than the rest, weighs what it lasted), or the one row's value.
#[derive(Debug, Clone)]
struct TimeMean<const N: usize> {
    last: Option<(f64, [f64; N])>,
    sum: [f64; N],
    span_s: f64,
}

impl<const N: usize> Default for TimeMean<N> {
    fn default() -> Self {
        TimeMean {
            last: None,
            sum: [0.0; N],
            span_s: 0.0,
        }
    }
}

impl<const N: usize> TimeMean<N> {
    fn push(&mut self, t_s: f64, v: [f64; N]) {
        if let Some((t0, v0)) = self.last {
            let dt = t_s - t0;
            for ((sum, a), b) in self.sum.iter_mut().zip(v0).zip(v) {
                *sum += 0.5 * (a + b) * dt;
            }
            self.span_s += dt;
        }
        self.last = Some((t_s, v));
    }

    fn mean(&self, k: usize) -> f64 {
        match self.last {
            None => f64::NAN,
            Some((_, v)) if self.span_s <= 0.0 => v[k],
            Some(_) => self.sum[k] / self.span_s,
        }
    }
}

/// Peaks of the nine loads over every row, and the time mean of h_out (the loads' means are
/// the summary's energies: [`VariantResult::load_mean_w`]).
#[derive(Debug, Clone, Default)]
pub struct Stats {
    peak: [f64; 9],
    h_out: TimeMean<1>,
}

impl Stats {
    fn push(&mut self, t_s: f64, loads: &[f64; 9], h_out: f64) {
        for (peak, &x) in self.peak.iter_mut().zip(loads) {
            // The value of largest magnitude, with its sign.
            if x.abs() > peak.abs() {
                *peak = x;
            }
        }
        self.h_out.push(t_s, [h_out]);
    }

    /// Peak of load `i`: the value of largest magnitude, with its sign, W.
    pub fn load_peak(&self, i: usize) -> f64 {
        self.peak[i]
    }

    /// Mean outside convection coefficient over the run's time, W/m²K.
    pub fn h_out_mean(&self) -> f64 {
        self.h_out.mean(0)
    }
}

/// What the HVAC ran, as time means over the rows: in auto (or ideal, or off) the
/// controller's doing, not the dashboard's settings.
#[derive(Debug, Clone, Default)]
pub struct Ran(TimeMean<4>);

impl Ran {
    fn push(&mut self, s: &Signals) {
        let on = f64::from(u8::from(s.out.ac));
        self.0.push(
            s.time_s,
            [s.out.fan_kg_s, s.out.recirc_frac, on, s.t_vent_c],
        );
    }

    /// Mean blower flow after its lag, kg/s.
    pub fn fan_kg_s(&self) -> f64 {
        self.0.mean(0)
    }

    /// Mean recirculated share of the intake after the flap's lag, 0..1.
    pub fn recirc_frac(&self) -> f64 {
        self.0.mean(1)
    }

    /// Share of the time the compressor ran, 0..1 (its state at the rows, between them
    /// by the trapezoid).
    pub fn compressor_on(&self) -> f64 {
        self.0.mean(2)
    }

    /// Mean air temperature at the vents (the discharge), °C.
    pub fn t_vent_c(&self) -> f64 {
        self.0.mean(3)
    }
}

/// The cabin temperature and RH at a time, by linear interpolation between the rows on
/// either side (the first row's before it; none after the last), found as the rows stream by.
#[derive(Debug, Clone, PartialEq)]
pub struct Probe {
    pub t_s: f64,
    /// The last row before `t_s` and the first at or after it: (time, T °C, RH %).
    before: Option<(f64, f64, f64)>,
    after: Option<(f64, f64, f64)>,
}

impl Probe {
    fn new(t_s: f64) -> Probe {
        Probe {
            t_s,
            before: None,
            after: None,
        }
    }

    fn push(&mut self, p: (f64, f64, f64)) {
        if p.0 < self.t_s {
            self.before = Some(p);
        } else if self.after.is_none() {
            self.after = Some(p);
        }
    }

    /// (T °C, RH %) at the probe's time; NaN without rows.
    pub fn value(&self) -> (f64, f64) {
        match (self.before, self.after) {
            (Some(a), Some(b)) if b.0 > a.0 => {
                let f = (self.t_s - a.0) / (b.0 - a.0);
                (a.1 + (b.1 - a.1) * f, a.2 + (b.2 - a.2) * f)
            }
            (_, Some(b)) => (b.1, b.2),
            // No row at or after the time: the run stopped before it (a signal), and its
            // last state is not the state at this time.
            _ => (f64::NAN, f64::NAN),
        }
    }
}

impl Default for Trace {
    fn default() -> Trace {
        Trace::new(&[])
    }
}

impl Trace {
    /// A trace that also takes the cabin's temperature and RH at `probe_times_s`.
    pub fn new(probe_times_s: &[f64]) -> Trace {
        Trace {
            t_cabin: Vec::new(),
            t_vent: Vec::new(),
            t_amb: Vec::new(),
            rh_cabin: Vec::new(),
            rh_vent: Vec::new(),
            co2: Vec::new(),
            h_out: Vec::new(),
            speed: Vec::new(),
            loads: Default::default(),
            w_cabin: Vec::new(),
            w_vent: Vec::new(),
            stats: Stats::default(),
            ran: Ran::default(),
            probes: probe_times_s.iter().map(|&t| Probe::new(t)).collect(),
            rows: 0,
            every: 1,
            last: None,
        }
    }

    /// One row: into the table's figures always, into the figures' series when it falls
    /// on the current spacing.
    pub fn push(&mut self, s: &Signals) {
        let o = &s.out;
        let loads = Load::NINE.map(|l| o.flows.loads[l]);
        self.stats.push(s.time_s, &loads, o.h_out_w_m2k);
        self.ran.push(s);
        let p = (s.time_s, s.t_cabin_c, 100.0 * s.rh_cabin);
        for probe in &mut self.probes {
            probe.push(p);
        }
        let keep = self.rows.is_multiple_of(self.every);
        self.rows += 1;
        if !keep {
            self.last = Some(*s);
            return;
        }
        self.last = None;
        if self.t_cabin.len() == FIGURE_POINTS {
            // Full: keep every other point (rows 0, 2·every, 4·every, …) and space wider.
            self.thin();
            self.every *= 2;
            if !(self.rows - 1).is_multiple_of(self.every) {
                self.last = Some(*s);
                return;
            }
        }
        self.keep(s);
    }

    /// Add the last row if the spacing skipped it, so the figures end where the run did.
    pub fn finish(&mut self) {
        if let Some(s) = self.last.take() {
            self.keep(&s);
        }
    }

    fn series(&mut self) -> impl Iterator<Item = &mut Vec<(f64, f64)>> {
        [
            &mut self.t_cabin,
            &mut self.t_vent,
            &mut self.t_amb,
            &mut self.rh_cabin,
            &mut self.rh_vent,
            &mut self.co2,
            &mut self.h_out,
            &mut self.speed,
            &mut self.w_cabin,
            &mut self.w_vent,
        ]
        .into_iter()
        .chain(self.loads.iter_mut())
    }

    fn thin(&mut self) {
        for v in self.series() {
            let mut i = 0;
            v.retain(|_| {
                i += 1;
                i % 2 == 1
            });
        }
    }

    fn keep(&mut self, s: &Signals) {
        let t = s.time_s;
        let o = &s.out;
        self.t_cabin.push((t, s.t_cabin_c));
        self.t_vent.push((t, s.t_vent_c));
        self.t_amb.push((t, o.t_amb_c));
        self.rh_cabin.push((t, 100.0 * s.rh_cabin));
        self.rh_vent.push((t, 100.0 * s.rh_vent.min(1.0)));
        self.co2.push((t, s.co2_ppm));
        self.h_out.push((t, o.h_out_w_m2k));
        self.speed.push((t, s.speed_mps * 3.6));
        self.w_cabin.push((t, s.w_cabin_kg_kg));
        self.w_vent.push((t, o.vent.w));
        let l = Load::NINE.map(|l| o.flows.loads[l]);
        for (v, q) in self.loads.iter_mut().zip(l) {
            v.push((t, q));
        }
    }

    /// Linear interpolation of a series at `t`.
    pub(super) fn at(series: &[(f64, f64)], t: f64) -> f64 {
        let i = series.partition_point(|p| p.0 < t);
        match (series.get(i.wrapping_sub(1)), series.get(i)) {
            (Some(a), Some(b)) if b.0 > a.0 => a.1 + (b.1 - a.1) * (t - a.0) / (b.0 - a.0),
            (_, Some(b)) => b.1,
            (Some(a), None) => a.1,
            _ => f64::NAN,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn variant_specs() {
        let v = Variant::parse("A", "convection.model=constant,hvac.fan_kg_s=0.1").unwrap();
        assert_eq!(
            v.sets,
            vec!["convection.model=constant", "hvac.fan_kg_s=0.1"]
        );
        let v = Variant::parse_named("gears:vehicle.gear_ratios=[4,2,1],hvac.ac=false").unwrap();
        assert_eq!(v.name, "gears");
        assert_eq!(v.sets, vec!["vehicle.gear_ratios=[4,2,1]", "hvac.ac=false"]);
        assert!(Variant::parse_named("nocolon").is_err());
    }

    /// A row at `t` s: cabin 20 + t/2 °C, RH t/128 (exact in binary), the HVAC load
    /// (−1)^t·t W.
    fn row(t: u64) -> Signals {
        let mut s = Signals {
            time_s: t as f64,
            t_cabin_c: 20.0 + 0.5 * t as f64,
            rh_cabin: t as f64 / 128.0,
            ..Default::default()
        };
        let sign = if t.is_multiple_of(2) { 1.0 } else { -1.0 };
        s.out.flows.loads[Load::Hvac] = sign * t as f64;
        s.out.h_out_w_m2k = 10.0;
        s
    }

    #[test]
    fn probes_and_stats_by_hand() {
        // Rows at 0, 1, …, 10 s; probes between rows, on one, before the first, past the last.
        let mut tr = Trace::new(&[2.5, 4.0, -1.0, 30.0]);
        for t in 0..=10 {
            tr.push(&row(t));
        }
        tr.finish();
        let v: Vec<(f64, f64)> = tr.probes.iter().map(|p| p.value()).collect();
        let rh = |t: f64| t * 100.0 / 128.0;
        assert_eq!(v[..3], [(21.25, rh(2.5)), (22.0, rh(4.0)), (20.0, 0.0),]);
        // Past the last row the run had stopped (userpass7 #2): no value, not the last one.
        assert!(v[3].0.is_nan() && v[3].1.is_nan());
        let hvac = Load::NINE.iter().position(|l| *l == Load::Hvac).unwrap();
        // The peak is +10 (the −9 is smaller).
        assert_eq!(tr.stats.load_peak(hvac), 10.0);
        assert_eq!(tr.stats.h_out_mean(), 10.0);
        // A short run keeps every row.
        assert_eq!(tr.t_cabin.len(), 11);
        assert_eq!(Trace::at(&tr.t_cabin, 2.5), 21.25);
        let mut empty = Trace::new(&[1.0]);
        empty.finish();
        assert!(empty.probes[0].value().0.is_nan() && empty.stats.h_out_mean().is_nan());
    }

    /// The means weigh each row by the time to the next (the trapezoid), so a run's short
    /// last step (the lap's 0.47 s) weighs what it lasted (userpass7 #3): 0, 2 and 4 at 0, 1
    /// and 1.5 s give (1·1 + 0.5·3)/1.5 = 5/3, where the rows' plain mean is 2. One row is
    /// its own mean.
    #[test]
    fn means_weigh_the_time_between_rows() {
        let mut m = TimeMean::<1>::default();
        m.push(0.0, [0.0]);
        assert_eq!(m.mean(0), 0.0);
        m.push(1.0, [2.0]);
        m.push(1.5, [4.0]);
        assert!((m.mean(0) - 5.0 / 3.0).abs() < 1e-15, "{}", m.mean(0));
    }

    /// A long run's figures keep at most FIGURE_POINTS evenly spaced rows and the last,
    /// while the table still sees every row.
    #[test]
    fn long_runs_are_thinned_evenly() {
        let n = 3 * FIGURE_POINTS as u64 + 7;
        let mut tr = Trace::new(&[(n - 1) as f64 / 3.0]);
        for t in 0..n {
            tr.push(&row(t));
        }
        tr.finish();
        let times: Vec<f64> = tr.t_cabin.iter().map(|p| p.0).collect();
        assert!(times.len() <= FIGURE_POINTS + 1, "{}", times.len());
        // Full at row 4096 (every 2nd kept from then), again at 8192 (every 4th).
        assert_eq!(times[0], 0.0);
        assert_eq!(*times.last().unwrap(), (n - 1) as f64);
        let gaps: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
        let (last, rest) = gaps.split_last().unwrap();
        assert!(rest.iter().all(|g| *g == 4.0), "{rest:?}");
        assert_eq!(*last, ((n - 1) % 4) as f64);
        for s in [&tr.rh_vent, &tr.speed, &tr.loads[3], &tr.w_vent] {
            assert_eq!(s.len(), times.len());
        }
        // The probe between two rows interpolates them, thinned or not.
        let t = (n - 1) as f64 / 3.0;
        assert_eq!(tr.probes[0].value().0, 20.0 + 0.5 * t);
        assert_eq!(tr.stats.h_out_mean(), 10.0);
    }

    #[test]
    fn interpolation() {
        let s = [(0.0, 0.0), (10.0, 10.0)];
        assert_eq!(Trace::at(&s, 2.5), 2.5);
        assert_eq!(Trace::at(&s, 20.0), 10.0);
    }
}
