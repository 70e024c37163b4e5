//! `cabin validate`: the validation cases of docs/validation.md, each run through the same
//! engine as `play` and held against its published figures and band.
//!
//! A case is a plain description: the runs (cycle spec and config overrides), the figures
//! computed from them, each with its band, and the source. A run whose configuration or cycle
//! the model does not take yet (a feature still being built) makes its case "not runnable",
//! which counts as a failure: nothing passes without being run.

use crate::config::{ConfigBuilder, flatten};
use crate::cycle;
use crate::engine::Summary;
use crate::physics::psychro;
use crate::procedure;
use crate::run::{self, Plan};
use std::fmt::Write;
use std::path::Path;

/// One run of a case: a cycle spec (as `play --cycle` takes it; `NAME*N` repeats it, as
/// `--repeat N`) and `--set`s, in order;
/// `climate=NAME` applies a `[climates]` preset at that place.
#[derive(Debug, Clone, Copy)]
pub struct Run {
    pub name: &'static str,
    pub cycle: &'static str,
    pub sets: &'static [&'static str],
}

/// A figure computed from a case's runs (indices into its runs).
#[derive(Debug, Clone, Copy)]
pub enum Figure {
    /// Cabin air at the end of a run, °C.
    CabinEnd(usize),
    /// The hottest interior surface at the end, °C: the sunlit skin (a dashboard top or the
    /// parcel shelf in the beam, `Model::sunlit_surface_c`) or the bulk, whichever is hotter.
    InteriorEnd(usize),
    /// The hottest temperature the model keeps (cabin air, interior and its sunlit skin,
    /// every wall's inner node and outer skin) at any step, °C.
    HottestNode(usize),
    /// HVAC's share of the battery energy, % (`ev_range_penalty_pct`).
    EvHvacShare(usize),
    /// How much less HVAC battery energy run `b` takes than run `a`, %.
    HvacEnergyBelow {
        a: usize,
        b: usize,
    },
    /// The AC's fuel penalty of run `on` against run `off`, % ([`procedure::ac_fuel_penalty_pct`]:
    /// the runs' whole fuel, `100 (F_on − F_off) / F_off`).
    AcFuelPenalty {
        on: usize,
        off: usize,
    },
    /// The AC's fuel penalty `cabin procedure NAME` reports, % (its own runs, the same
    /// definition).
    ProcedureAcPenalty(&'static str),
    /// Cabin temperature of run `a` minus run `b` at a time, K.
    CabinDiffAt {
        a: usize,
        b: usize,
        t_s: f64,
    },
    /// Cabin RH of run `a` minus run `b` at a time (0..1 scale).
    RhDiffAt {
        a: usize,
        b: usize,
        t_s: f64,
    },
    /// The highest vent or cabin RH at any step of any run.
    MaxRh,
    /// The lowest and the highest of a per-run figure over every run of the case (a case
    /// that runs the spread of the conditions its source leaves open: each point must hold).
    Lowest(Each),
    Highest(Each),
}

/// A figure each run gives, for [`Figure::Lowest`] and [`Figure::Highest`].
#[derive(Debug, Clone, Copy)]
pub enum Each {
    CabinEnd,
    InteriorEnd,
    EvHvacShare,
}

/// What a band stands on (issue 21, item 9): a published figure, or an engineering reason.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Basis {
    /// A published measurement or figure: what it says and where (source, figure).
    Published(&'static str),
    /// No published figure: the reasoning that sets the band (a hand calculation, a physical
    /// limit, what a controller must do). Never the model's own answer.
    Engineering(&'static str),
}

impl Basis {
    /// The line under a check in the report: `published: …` or `engineering: …`.
    pub fn line(&self) -> String {
        match self {
            Basis::Published(s) => format!("published: {s}"),
            Basis::Engineering(s) => format!("engineering: {s}"),
        }
    }
}

/// A figure with its band (inclusive) and what the band stands on.
#[derive(Debug, Clone, Copy)]
pub struct Check {
    pub label: &'static str,
    pub figure: Figure,
    pub lo: f64,
    pub hi: f64,
    pub unit: &'static str,
    pub basis: Basis,
}

#[derive(Debug, Clone)]
pub struct Case {
    pub id: &'static str,
    pub title: &'static str,
    pub source: &'static str,
    pub runs: Vec<Run>,
    pub checks: &'static [Check],
    /// What a run needs of the model, said when it cannot run.
    pub needs: &'static str,
    /// One line under the table saying what the case's figures mean ("" for none).
    pub note: &'static str,
}

/// What a run gave: its summary, the extremes over every step, and samples at given times.
#[derive(Debug, Clone)]
struct Outcome {
    summary: Summary,
    t_interior_end_c: f64,
    hottest_c: f64,
    max_rh: f64,
    /// (time, cabin °C, cabin RH) at the first step at or after each asked time.
    samples: Vec<(f64, f64, f64)>,
}

/// One line of the report.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub case: &'static str,
    pub label: &'static str,
    /// The model's figure, or why there is none.
    pub model: Result<f64, String>,
    pub lo: f64,
    pub hi: f64,
    pub unit: &'static str,
    pub basis: Basis,
    pub pass: bool,
    /// The case's note (printed once under the table).
    pub note: &'static str,
}

const NO_SUPERSATURATION: Check = Check {
    label: "max rh_vent, rh_cabin",
    figure: Figure::MaxRh,
    lo: 0.0,
    hi: 1.0 + 1e-9,
    unit: "",
    basis: Basis::Published(
        "ASHRAE HOF 2017 ch. 1: moist air holds at most its saturation, RH ≤ 1",
    ),
};

/// The cases of docs/validation.md, in its order.
pub fn cases() -> Vec<Case> {
    let ev = |name, sets| Run {
        name,
        cycle: "udds+hwfet",
        sets,
    };
    let mut v = vec![
        Case {
            id: "parked_phoenix",
            title: "parked 1 h in the Phoenix July sun, AC off",
            source: "Vanos et al. 2018 (ASU); Grundstein et al. 2009; McLaren et al. 2005",
            runs: vec![Run {
                name: "soak",
                cycle: "park:3600",
                sets: &["climate=phoenix_july", "control.mode=off"],
            }],
            checks: &[
                Check {
                    label: "cabin air after 1 h",
                    figure: Figure::CabinEnd(0),
                    lo: 50.0,
                    hi: 70.0,
                    unit: "°C",
                    basis: Basis::Published(
                        "McLaren et al. 2005: +22 K in 1 h, so 64 at 42 °C; Vanos et al. 2018: 47.6 \
                     avg (silver cars); Grundstein et al. 2009: 68 (dark, clear summer days)",
                    ),
                },
                Check {
                    label: "hottest interior surface",
                    figure: Figure::InteriorEnd(0),
                    lo: 65.0,
                    hi: 95.0,
                    unit: "°C",
                    basis: Basis::Published(
                        "Vanos et al. 2018 (ASU): dashboards 69 °C on average after 1 h, up to 71",
                    ),
                },
                Check {
                    label: "hottest node",
                    figure: Figure::HottestNode(0),
                    lo: f64::NEG_INFINITY,
                    hi: 110.0,
                    unit: "°C",
                    basis: Basis::Engineering(
                        "a roof absorbing 0.6 × ≈ 800 W/m² against natural convection and a 22.5 °C \
                     sky balances near 72 °C by hand; 110 catches the runaway once measured \
                     (roof 145–205 °C)",
                    ),
                },
            ],
            needs: "`park:SECONDS` cycles and `control.mode = \"off\"` (control)",
            note: "",
        },
        Case {
            id: "ev_hot",
            title: "EV, UDDS+HWFET, auto 22 °C, 35 °C with sun",
            source: "AAA 2019 EV range testing: −17 % range at 95 °F with AC",
            runs: vec![ev(
                "hot",
                &[
                    "vehicle.powertrain=ev",
                    "control.mode=auto",
                    "climate=phoenix_july",
                    "ambient.t_c=35",
                ],
            )],
            checks: &[Check {
                label: "HVAC share of battery energy",
                figure: Figure::EvHvacShare(0),
                lo: 10.0,
                hi: 25.0,
                unit: "%",
                basis: Basis::Published(
                    "AAA 2019: −17 % range at 95 °F with AC, −4 % without: AC ≈ 13.5 % of the \
                 energy",
                ),
            }],
            needs: "",
            note: "",
        },
        Case {
            id: "ev_cold",
            title: "EV, UDDS+HWFET, auto 22 °C, −7 °C: PTC and heat pump",
            source: "AAA 2019 EV range testing: −41 % range at 20 °F with heater",
            runs: vec![
                ev(
                    "ptc",
                    &[
                        "vehicle.powertrain=ev",
                        "control.mode=auto",
                        "ambient.t_c=-7",
                        "sun.enabled=false",
                        "ev.heater=ptc",
                    ],
                ),
                ev(
                    "heat_pump",
                    &[
                        "vehicle.powertrain=ev",
                        "control.mode=auto",
                        "ambient.t_c=-7",
                        "sun.enabled=false",
                        "ev.heater=heat_pump",
                    ],
                ),
            ],
            checks: &[
                Check {
                    label: "HVAC share, PTC",
                    figure: Figure::EvHvacShare(0),
                    lo: 25.0,
                    hi: 45.0,
                    unit: "%",
                    basis: Basis::Published(
                        "AAA 2019: −41 % range at 20 °F with the heater, −12 % without: heater \
                     ≈ 33 % of the energy",
                    ),
                },
                Check {
                    label: "heat pump HVAC energy below PTC",
                    figure: Figure::HvacEnergyBelow { a: 0, b: 1 },
                    lo: 25.0,
                    hi: 100.0,
                    unit: "%",
                    basis: Basis::Engineering(
                        "the config's COP 1.84 at −7 °C (Qin 2014 1.7 at −20 °C, 1.9 at −1 °C) \
                         saves 46 % of the PTC's electricity; a quarter leaves room for the \
                         blower and the cold start, which it does not save",
                    ),
                },
            ],
            needs: "",
            note: "",
        },
        Case {
            id: "ev_mild",
            title: "EV, UDDS+HWFET, auto 22 °C, 22 °C without sun",
            source: "what a climate controller does in mild weather (issue 12)",
            runs: vec![ev(
                "mild",
                &[
                    "vehicle.powertrain=ev",
                    "control.mode=auto",
                    "ambient.t_c=22",
                    "sun.enabled=false",
                ],
            )],
            checks: &[Check {
                label: "HVAC share of battery energy",
                figure: Figure::EvHvacShare(0),
                lo: 0.0,
                hi: 5.0,
                unit: "%",
                basis: Basis::Engineering(
                    "22 °C, no sun, set-point 22 °C: the blower and little else",
                ),
            }],
            needs: "",
            note: "",
        },
        Case {
            id: "sc03_ice",
            title: "ICE on SC03 in its climate, AC on against off",
            source: "EPA SC03 (40 CFR 86.160); NREL 2004; INL 2006",
            runs: vec![
                Run {
                    name: "ac_on",
                    cycle: "sc03",
                    sets: &["climate=sc03", "hvac.ac=true"],
                },
                Run {
                    name: "ac_off",
                    cycle: "sc03",
                    sets: &["climate=sc03", "hvac.ac=false"],
                },
            ],
            checks: &[
                Check {
                    label: "AC fuel penalty",
                    figure: Figure::AcFuelPenalty { on: 0, off: 1 },
                    lo: 5.0,
                    hi: 30.0,
                    unit: "%",
                    basis: Basis::Published(
                        "NREL 2004: AC is 5.5 % of US fuel a year (trips without AC included); \
                         INL 2006 on road: 2–5 % cars, up to 27 % hybrids",
                    ),
                },
                Check {
                    label: "AC fuel penalty, procedure sc03",
                    figure: Figure::ProcedureAcPenalty("sc03"),
                    lo: 5.0,
                    hi: 30.0,
                    unit: "%",
                    basis: Basis::Published(
                        "NREL 2004: AC is 5.5 % of US fuel a year (trips without AC included); \
                         INL 2006 on road: 2–5 % cars, up to 27 % hybrids",
                    ),
                },
            ],
            needs: "the `sc03` climate (control)",
            note: "one definition: the drive's whole fuel with the AC on over the same run's \
                   with the compressor off, minus one (the blower runs in both); first the \
                   dashboard's defaults from the cell's air, then `cabin procedure sc03` (a \
                   10-minute soak, then auto 22 °C)",
        },
        spread_soak(),
        spread_ev_cold(),
        thesis_ch5(false),
        thesis_ch5(true),
    ];
    v.push(Case {
        id: "no_supersaturation",
        title: "no supersaturation: −40…55 °C × RH 0…1 × manual/auto/ideal × fresh/recirc; cold auto, four aboard",
        source: "ASHRAE HOF 2017 ch. 1 (moist air cannot exceed saturation)",
        runs: grid_runs(),
        checks: std::slice::from_ref(&NO_SUPERSATURATION),
        needs: "",
            note: "",
    });
    v
}

/// The soak of `parked_phoenix` at every hour 11:00–16:00, with and without one occupant,
/// facing each way: the sources' clear summer afternoons, their empty cars, and the heading
/// none of them states (issue 21).
pub const SOAK_HOURS: [u32; 6] = [11, 12, 13, 14, 15, 16];
/// The parked car's headings, degrees counter-clockwise from east (`route.heading_deg`).
pub const SOAK_HEADINGS_DEG: [u32; 4] = [0, 90, 180, 270];
/// The wind at the car, m/s, which no source states: the climate's (ASHRAE's design wind,
/// 4.1 m/s at 10 m) and the lightest and strongest hours, 11–16 h, of Phoenix's TMY3 clear
/// day the climate's sky is fitted to (2.1 and 4.6 m/s at 10 m), each brought to the car's
/// height by the log profile (`physics::outdoor::wind_at_car_mps`).
pub const SOAK_WINDS_10M_MPS: [f64; 3] = [2.1, 4.1, 4.6];

fn spread_soak() -> Case {
    let mut runs = Vec::new();
    for h in SOAK_HOURS {
        for n in [0, 1] {
            for deg in SOAK_HEADINGS_DEG {
                for w10 in SOAK_WINDS_10M_MPS {
                    let w = crate::physics::outdoor::wind_at_car_mps(w10);
                    let sets: Vec<&'static str> = vec![
                        "climate=phoenix_july",
                        "control.mode=off",
                        format!("sun.clock_time_h={h}").leak(),
                        format!("occupants.count={n}").leak(),
                        format!("route.heading_deg={deg}").leak(),
                        format!("convection.wind_mps={w:.2}").leak(),
                    ];
                    runs.push(Run {
                        name: "soak",
                        cycle: "park:3600",
                        sets: sets.leak(),
                    });
                }
            }
        }
    }
    Case {
        id: "parked_spread",
        title: "parked_phoenix at 11:00–16:00, empty and with one aboard, facing each way, \
                in the day's lightest, design and strongest wind",
        source: "as parked_phoenix: the sources' clear afternoons, empty cars",
        runs,
        checks: &[
            Check {
                label: "cabin air after 1 h, lowest",
                figure: Figure::Lowest(Each::CabinEnd),
                lo: 50.0,
                hi: 70.0,
                unit: "°C",
                basis: Basis::Published(
                    "McLaren et al. 2005: +22 K in 1 h, so 64 at 42 °C; Vanos et al. 2018: 47.6 \
                     avg (silver cars); Grundstein et al. 2009: 68 (dark, clear summer days)",
                ),
            },
            Check {
                label: "cabin air after 1 h, highest",
                figure: Figure::Highest(Each::CabinEnd),
                lo: 50.0,
                hi: 70.0,
                unit: "°C",
                basis: Basis::Published(
                    "McLaren et al. 2005: +22 K in 1 h, so 64 at 42 °C; Vanos et al. 2018: 47.6 \
                     avg (silver cars); Grundstein et al. 2009: 68 (dark, clear summer days)",
                ),
            },
            Check {
                label: "hottest interior 1 h, lowest",
                figure: Figure::Lowest(Each::InteriorEnd),
                lo: 65.0,
                hi: 95.0,
                unit: "°C",
                basis: Basis::Published(
                    "Vanos et al. 2018 (ASU): dashboards 69 °C on average after 1 h, up to 71",
                ),
            },
            Check {
                label: "hottest interior 1 h, highest",
                figure: Figure::Highest(Each::InteriorEnd),
                lo: 65.0,
                hi: 95.0,
                unit: "°C",
                basis: Basis::Published(
                    "Vanos et al. 2018 (ASU): dashboards 69 °C on average after 1 h, up to 71",
                ),
            },
        ],
        needs: "",
        note: "an honest fail (issue 21, item 1 open), under the high sun in a light \
               wind only: at 11:00–13:00 in the lightest midday wind of Phoenix's TMY3 clear \
               day (1.41 m/s at the car) the cabin reaches 72.3 °C, +30.3 K against the \
               sources' ≈ +22 K mean and ≈ 26–28 K ceiling, and the sunlit dash 95.8 °C. In \
               the climate's own wind (ASHRAE's design wind, 2.76 m/s at the car) and the \
               day's strongest (3.10) every point passes, narrowly: 69.5 °C at noon, the \
               16:00 parcel shelf 65.04–65.3 °C; the two ends pull the wind opposite ways. \
               Not the cause: where the sun lands inside, the clear sky, the walls, the \
               inside film; corrected on 24 Dec 2026: the floor's shadow, the calm, a driver \
               heating air hotter than his skin, each skin's film as forced and free parts \
               added. Left out and running hotter: the glass's Fresnel absorptance, a sunlit \
               road, tinted side glass (docs/validation.md, sensitivity)",
    }
}

/// `ev_cold`'s PTC run at outdoor RH 0.5, 0.7 and 0.9 (AAA does not state its cell's
/// humidity).
pub const EV_COLD_RH: [f64; 3] = [0.5, 0.7, 0.9];

fn spread_ev_cold() -> Case {
    let runs = EV_COLD_RH
        .iter()
        .map(|rh| {
            let sets: Vec<&'static str> = vec![
                "vehicle.powertrain=ev",
                "control.mode=auto",
                "ambient.t_c=-7",
                format!("ambient.rh={rh}").leak(),
                "sun.enabled=false",
                "ev.heater=ptc",
            ];
            Run {
                name: "ptc",
                cycle: "udds+hwfet",
                sets: sets.leak(),
            }
        })
        .collect();
    Case {
        id: "ev_cold_spread",
        title: "ev_cold's PTC run at outdoor RH 0.5, 0.7 and 0.9",
        source: "as ev_cold (AAA 2019); the cell's humidity is not stated",
        runs,
        checks: &[
            Check {
                label: "HVAC share, PTC, lowest",
                figure: Figure::Lowest(Each::EvHvacShare),
                lo: 25.0,
                hi: 45.0,
                unit: "%",
                basis: Basis::Published(
                    "AAA 2019: −41 % range at 20 °F with the heater, −12 % without: heater \
                     ≈ 33 % of the energy",
                ),
            },
            Check {
                label: "HVAC share, PTC, highest",
                figure: Figure::Highest(Each::EvHvacShare),
                lo: 25.0,
                hi: 45.0,
                unit: "%",
                basis: Basis::Published(
                    "AAA 2019: −41 % range at 20 °F with the heater, −12 % without: heater \
                     ≈ 33 % of the energy",
                ),
            },
        ],
        needs: "",
        note: "the humidity acts through the windshield's fogging margin: the more water the \
               fresh air brings, the less cabin air the flap may recirculate. The \
               defroster's jet holds the windshield near 6.4 °C inside (−1.8 °C without it), \
               so the flap keeps 0.84–0.90 of cabin air over RH 0.3–0.9; the rear and side \
               glass, which no jet warms, then mist at RH ≥ 0.5 (no rear defogger or side \
               demisters in the model; docs/validation.md, sensitivity)",
    }
}

/// The thesis's chapter 5 in the thesis's own setup, the MathWorks Vehicle HVAC example's
/// "default parameters": 30 °C, RH 0.5, 0.06 kg/s of fresh air, AC on, the cabin and body
/// starting at 25 °C; sun off (no radiation in its model), its flat-plate equations against
/// h = 20, on cabin's own walls and cabin (`cabin` = the MathWorks example's inside coefficient
/// and no interior mass instead).
pub fn thesis_ch5(mathworks_cabin: bool) -> Case {
    let (id, title, runs, note) = if mathworks_cabin {
        (
            "thesis_ch5_mathworks",
            "thesis ch. 5 with the MathWorks example's cabin: inside h 40 W/m²K, no interior \
             mass (as thesis_ch5 otherwise)",
            thesis_runs(&[
                THESIS_START,
                "cabin.h_in_w_m2k=40",
                "cabin.interior_mass_kg=0.1",
                "cabin.interior_area_m2=0",
            ]),
            "what remains different from the thesis: the MathWorks cabin ties the air to \
             the body 5 times as strongly and has no interior mass to hold it; cabin's coil \
             cools the vent to 7.5 °C by 100 s where the thesis's was ≈ 25 °C \
             (docs/thesis-convection.md)",
        )
    } else {
        (
            "thesis_ch5",
            "thesis ch. 5 in its own setup: h(V) against h = 20 at 100 s (lap, 30 °C, RH \
             0.5, fresh, AC on, cabin and body from 25 °C, sun off; cabin's walls)",
            thesis_runs(&[THESIS_START]),
            "the thesis ran the MathWorks example, whose cabin and body start at 25 °C in \
             30 °C air: the body is 5 K below the ambient from the start, so a larger h \
             feeds it outside heat at once (docs/validation.md case 4)",
        )
    };
    Case {
        id,
        title,
        source: "the thesis this project grew from, chapter 5 (the MathWorks example)",
        runs,
        checks: &[
            Check {
                label: "cabin warmer with h(V)",
                figure: Figure::CabinDiffAt {
                    a: 0,
                    b: 1,
                    t_s: 100.0,
                },
                lo: 0.1,
                hi: 1.5,
                unit: "K",
                basis: Basis::Published(
                    "the thesis, chapter 5: ≈ 0.5 K warmer with h(V) at 100 s (about 27 against \
                     no more than 26.5 °C)",
                ),
            },
            Check {
                label: "cabin RH with h(V) lower",
                figure: Figure::RhDiffAt {
                    a: 0,
                    b: 1,
                    t_s: 100.0,
                },
                lo: -1.0,
                hi: -1e-12,
                unit: "",
                basis: Basis::Published("the thesis, chapter 5: RH lower with h(V)"),
            },
        ],
        needs: "",
        note,
    }
}

/// The MathWorks example's start: cabin, interior and body at 25 °C in the 30 °C air.
const THESIS_START: &str = "cabin.t_init_c=25";

/// The chapter-5 pair (h(V), then h = 20), each with `extra` sets after the case's own.
fn thesis_runs(extra: &[&'static str]) -> Vec<Run> {
    let with = |base: &[&'static str]| -> &'static [&'static str] {
        let mut v: Vec<&'static str> = base.to_vec();
        v.extend_from_slice(extra);
        v.leak()
    };
    vec![
        Run {
            name: "h(V)",
            cycle: "lap",
            sets: with(&[
                "convection.model=flat_plate_thesis",
                "sun.enabled=false",
                "hvac.recirc=false",
            ]),
        },
        Run {
            name: "h=20",
            cycle: "lap",
            sets: with(&[
                "convection.model=constant",
                "convection.h_const_w_m2k=20",
                "sun.enabled=false",
                "hvac.recirc=false",
            ]),
        },
    ]
}

/// The no-supersaturation grid: two laps at each point; and in the cold, the automatic
/// mode's partial recirculation with four aboard over a whole UDDS (the fogging margin holds
/// the flap back while the occupants' water builds up).
fn grid_runs() -> Vec<Run> {
    let mut runs = Vec::new();
    for t in (-40..=10).step_by(5) {
        for rh in 0..=10 {
            let sets: Vec<String> = vec![
                format!("ambient.t_c={t}"),
                format!("ambient.rh={}", rh as f64 / 10.0),
                "control.mode=auto".to_string(),
                "occupants.count=4".to_string(),
                "sun.enabled=false".to_string(),
            ];
            let sets: Vec<&'static str> = sets.into_iter().map(|s| &*s.leak()).collect();
            runs.push(Run {
                name: "grid_cold",
                cycle: "udds",
                sets: sets.leak(),
            });
        }
    }
    for t in (-40..=55).step_by(5) {
        for rh in 0..=10 {
            for mode in ["manual", "auto", "ideal"] {
                for recirc in [false, true] {
                    let sets: Vec<String> = vec![
                        format!("ambient.t_c={t}"),
                        format!("ambient.rh={}", rh as f64 / 10.0),
                        format!("control.mode={mode}"),
                        format!("hvac.recirc={recirc}"),
                    ];
                    // The grid's sets live as long as the process (a few kB, made once).
                    let sets: Vec<&'static str> = sets.into_iter().map(|s| &*s.leak()).collect();
                    runs.push(Run {
                        name: "grid",
                        cycle: "lap*2",
                        sets: sets.leak(),
                    });
                }
            }
        }
    }
    runs
}

/// The `--set`s of a run, with `climate=NAME` expanded to its preset's keys.
fn expand_sets(sets: &[&str]) -> Result<Vec<String>, String> {
    let climates = crate::config::Config::default().climates;
    let mut out = Vec::new();
    for s in sets {
        match s.strip_prefix("climate=") {
            Some(name) => {
                let preset = climates
                    .get(name)
                    .ok_or_else(|| format!("unknown climate `{name}`"))?;
                let mut leaves = Vec::new();
                flatten("", preset, &mut leaves);
                out.extend(leaves.into_iter().map(|(k, v)| format!("{k}={v}")));
            }
            None => out.push(s.to_string()),
        }
    }
    Ok(out)
}

/// Run one case's run through the engine, watching every step.
fn run_one(run: &Run, times: &[f64], cycles_dir: &Path) -> Result<Outcome, String> {
    let mut b = ConfigBuilder::new();
    for s in expand_sets(run.sets)? {
        b.set(&s)?;
    }
    let cfg = b.build()?;
    let cycle = match run.cycle.rsplit_once('*') {
        Some((name, n)) => {
            let n: usize = n
                .parse()
                .map_err(|_| format!("bad repeat in `{}`", run.cycle))?;
            cycle::load(name, cycles_dir)?.repeated(n)
        }
        None => cycle::load(run.cycle, cycles_dir)?,
    };
    let mut run = run::Run::start(Plan::new(cfg, cycle))?;
    let p_pa = run.engine().model().p_pa();
    let (mut hottest, mut max_rh) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    let mut samples = Vec::new();
    let mut next = 0;
    // Every state is watched: the first, each step's, the last. Every temperature counts:
    // the air, the interior and its sunlit skin, each wall's inner node and outer skin (the
    // runaway this check was made for was a roof's skin).
    loop {
        let e = run.engine();
        let o = e.model().out();
        let t = e.shown_time_s();
        let own = hottest
            .max(o.t_cabin_c)
            .max(o.t_mass_c)
            .max(e.model().sunlit_surface_c(&o));
        hottest = o
            .t_surf_c
            .iter()
            .chain(&o.t_skin_c)
            .fold(own, |a, &b| a.max(b));
        let rh_c = psychro::rh_from_w(o.t_cabin_c, o.w_cabin, p_pa);
        let rh_v = psychro::rh_from_w(o.vent.t_c, o.vent.w, p_pa);
        max_rh = max_rh.max(rh_c).max(rh_v);
        while next < times.len() && t + 1e-9 >= times[next] {
            samples.push((t, o.t_cabin_c, rh_c));
            next += 1;
        }
        if e.finished() {
            break;
        }
        run.step();
    }
    let t_interior_end_c = {
        let m = run.engine().model();
        let o = m.out();
        o.t_mass_c.max(m.sunlit_surface_c(&o))
    };
    Ok(Outcome {
        t_interior_end_c,
        summary: run.finish()?.summary,
        hottest_c: hottest,
        max_rh,
        samples,
    })
}

/// The times a case's checks sample at.
fn sample_times(c: &Case) -> Vec<f64> {
    let mut t: Vec<f64> = c
        .checks
        .iter()
        .filter_map(|k| match k.figure {
            Figure::CabinDiffAt { t_s, .. } | Figure::RhDiffAt { t_s, .. } => Some(t_s),
            _ => None,
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t.dedup();
    t
}

/// A figure from a case's outcomes.
fn figure(f: Figure, out: &[Outcome], times: &[f64], cycles_dir: &Path) -> Result<f64, String> {
    let at = |r: usize, t_s: f64| {
        let i = times.iter().position(|&x| x == t_s).unwrap_or(usize::MAX);
        out[r]
            .samples
            .get(i)
            .copied()
            .ok_or_else(|| format!("the run is shorter than {t_s} s"))
    };
    let battery = |r: usize| {
        out[r]
            .summary
            .ev_hvac_kwh
            .ok_or("not an EV run".to_string())
    };
    match f {
        Figure::CabinEnd(r) => Ok(out[r].summary.t_cabin_final_c),
        Figure::InteriorEnd(r) => Ok(out[r].t_interior_end_c),
        Figure::HottestNode(r) => Ok(out[r].hottest_c),
        Figure::EvHvacShare(r) => out[r]
            .summary
            .ev_range_penalty_pct
            .ok_or("not an EV run".into()),
        Figure::HvacEnergyBelow { a, b } => Ok(100.0 * (1.0 - battery(b)? / battery(a)?)),
        Figure::AcFuelPenalty { on, off } => {
            procedure::ac_fuel_penalty_pct(&out[on].summary, &out[off].summary)
        }
        Figure::ProcedureAcPenalty(name) => {
            procedure::run_procedure_in(name, &[], &[], cycles_dir).map(|r| r.ac_penalty_pct)
        }
        Figure::CabinDiffAt { a, b, t_s } => Ok(at(a, t_s)?.1 - at(b, t_s)?.1),
        Figure::RhDiffAt { a, b, t_s } => Ok(at(a, t_s)?.2 - at(b, t_s)?.2),
        Figure::MaxRh => Ok(out
            .iter()
            .map(|o| o.max_rh)
            .fold(f64::NEG_INFINITY, f64::max)),
        Figure::Lowest(e) | Figure::Highest(e) => {
            let mut v = Vec::with_capacity(out.len());
            for r in 0..out.len() {
                v.push(match e {
                    Each::CabinEnd => figure(Figure::CabinEnd(r), out, times, cycles_dir)?,
                    Each::InteriorEnd => figure(Figure::InteriorEnd(r), out, times, cycles_dir)?,
                    Each::EvHvacShare => figure(Figure::EvHvacShare(r), out, times, cycles_dir)?,
                });
            }
            let (lo, hi) = v
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                    (a.min(x), b.max(x))
                });
            if v.is_empty() {
                return Err("no runs".into());
            }
            Ok(if matches!(f, Figure::Lowest(_)) {
                lo
            } else {
                hi
            })
        }
    }
}

/// Run every case (the grid's runs on `jobs` threads) and judge each check.
pub fn run(cases: &[Case], cycles_dir: &Path, jobs: usize) -> Vec<Row> {
    let mut rows = Vec::new();
    for c in cases {
        let times = sample_times(c);
        let outs = run_all(&c.runs, &times, cycles_dir, jobs.max(1));
        let failed = outs.iter().zip(&c.runs).find_map(|(o, r)| {
            o.as_ref().err().map(|e| match c.needs {
                "" => format!("not runnable: {}: {e}", r.name),
                n => format!("not runnable: {} needs {n}: {e}", r.name),
            })
        });
        let outs: Vec<Outcome> = outs.into_iter().filter_map(Result::ok).collect();
        for k in c.checks {
            let model = match &failed {
                Some(why) => Err(why.clone()),
                None => figure(k.figure, &outs, &times, cycles_dir),
            };
            let pass = matches!(model, Ok(x) if x >= k.lo && x <= k.hi);
            rows.push(Row {
                case: c.id,
                label: k.label,
                model,
                lo: k.lo,
                hi: k.hi,
                unit: k.unit,
                basis: k.basis,
                pass,
                note: c.note,
            });
        }
    }
    rows
}

fn run_all(runs: &[Run], times: &[f64], dir: &Path, jobs: usize) -> Vec<Result<Outcome, String>> {
    if runs.len() < 2 || jobs == 1 {
        return runs.iter().map(|r| run_one(r, times, dir)).collect();
    }
    let chunk = runs.len().div_ceil(jobs);
    std::thread::scope(|s| {
        let handles: Vec<_> = runs
            .chunks(chunk)
            .map(|part| {
                s.spawn(move || {
                    part.iter()
                        .map(|r| run_one(r, times, dir))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| {
                h.join()
                    .unwrap_or_else(|_| vec![Err("a run panicked".into())])
            })
            .collect()
    })
}

fn band(lo: f64, hi: f64) -> String {
    let n = |x: f64| {
        if x.abs() < 1e-6 && x != 0.0 {
            "0".to_string()
        } else if x.fract() == 0.0 {
            format!("{x:.0}")
        } else {
            format!("{x}")
        }
    };
    match (lo.is_finite(), hi.is_finite()) {
        (false, true) => format!("≤ {}", n(hi)),
        (true, false) => format!("≥ {}", n(lo)),
        _ if hi > 1.0 && hi < 1.0 + 1e-6 => "≤ 1 (+1e−9)".to_string(),
        _ if hi < 0.0 && hi > -1e-6 => "< 0".into(),
        _ => format!("{} … {}", n(lo), n(hi)),
    }
}

/// The report: model against published values with the band and pass/fail, one line a check.
/// The report at 80 columns: one line per check — case, figure, the model's value, the band
/// with its unit, pass or FAIL — and under it, indented, what the band stands on (`published:`
/// the figure and source, or `engineering:` the reasoning) and (for a check that could not
/// run) why; the cases' notes wrapped under the table.
pub fn table(rows: &[Row]) -> String {
    let cells: Vec<(String, String)> = rows
        .iter()
        .map(|r| {
            let model = match &r.model {
                Ok(x) => format!("{x:.4}"),
                Err(_) => "—".to_string(),
            };
            (
                model,
                format!("{} {}", band(r.lo, r.hi), r.unit)
                    .trim_end()
                    .to_string(),
            )
        })
        .collect();
    let width = |f: &dyn Fn(usize) -> usize, head: &str| {
        (0..rows.len())
            .map(f)
            .chain([head.chars().count()])
            .max()
            .unwrap_or(0)
    };
    let wc = width(&|i| rows[i].case.chars().count(), "case");
    let wf = width(&|i| rows[i].label.chars().count(), "figure");
    let wm = width(&|i| cells[i].0.chars().count(), "model");
    let wb = width(&|i| cells[i].1.chars().count(), "band");
    let mut o = String::new();
    let _ = writeln!(
        o,
        "{:<wc$} {:<wf$} {:>wm$} {:>wb$} result",
        "case", "figure", "model", "band"
    );
    let indent = " ".repeat(wc + 1);
    for (r, (model, band)) in rows.iter().zip(&cells) {
        let result = if r.pass { "pass" } else { "FAIL" };
        let _ = writeln!(
            o,
            "{:<wc$} {:<wf$} {model:>wm$} {band:>wb$} {result}",
            r.case, r.label
        );
        wrap_into(&mut o, &r.basis.line(), &indent);
        if let Err(why) = &r.model {
            wrap_into(&mut o, &format!("no figure: {why}"), &indent);
        }
    }
    let mut noted: Vec<&str> = Vec::new();
    for r in rows.iter().filter(|r| !r.note.is_empty()) {
        if !noted.contains(&r.case) {
            noted.push(r.case);
            wrap_into(&mut o, &format!("{}: {}", r.case, r.note), "  ");
        }
    }
    let passed = rows.iter().filter(|r| r.pass).count();
    let _ = writeln!(o, "{passed} of {} checks pass", rows.len());
    o
}

/// The width `cabin validate` keeps to.
pub const COLUMNS: usize = 80;

/// `text` as lines of at most [`COLUMNS`] characters, each starting with `indent`, broken
/// at spaces (a word longer than a line stands alone).
fn wrap_into(o: &mut String, text: &str, indent: &str) {
    let room = COLUMNS.saturating_sub(indent.chars().count()).max(20);
    let mut line = String::new();
    for word in text.split_whitespace() {
        let n = line.chars().count();
        if n > 0 && n + 1 + word.chars().count() > room {
            let _ = writeln!(o, "{indent}{line}");
            line.clear();
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        let _ = writeln!(o, "{indent}{line}");
    }
}

/// The checks as JSON (`--json`): one object per check, the band's basis split into its
/// kind (`published` or `engineering`) and text; `model` null with `why` when there is no
/// figure.
pub fn rows_json(rows: &[Row]) -> serde_json::Value {
    let checks: Vec<serde_json::Value> = rows
        .iter()
        .map(|r| {
            let (kind, text) = match r.basis {
                Basis::Published(s) => ("published", s),
                Basis::Engineering(s) => ("engineering", s),
            };
            // JSON has no infinity: an open side of a band is null ("unbounded"); a figure
            // that is not a number has none, and says why.
            let bound = |x: f64| x.is_finite().then_some(x);
            let (model, why) = match &r.model {
                Ok(x) if x.is_finite() => (Some(*x), None),
                Ok(_) => (None, Some("the figure is not a finite number".to_string())),
                Err(e) => (None, Some(e.clone())),
            };
            serde_json::json!({
                "case": r.case,
                "figure": r.label,
                "model": model,
                "why": why,
                "lo": bound(r.lo),
                "hi": bound(r.hi),
                "unit": r.unit,
                "basis": kind,
                "source": text,
                "pass": r.pass,
                "note": r.note,
            })
        })
        .collect();
    serde_json::json!({
        "passed": rows.iter().filter(|r| r.pass).count(),
        "checks": checks,
    })
}

/// The report with everything on one line per check (`--wide`), the columns as wide as
/// their widest cell (a long label once pushed every heading off its column), the basis
/// last since it is free text.
pub fn table_wide(rows: &[Row]) -> String {
    let mut o = String::new();
    let cells: Vec<[String; 6]> = rows
        .iter()
        .map(|r| {
            let (model, result) = match &r.model {
                Ok(x) => (
                    format!("{x:.4} {}", r.unit),
                    if r.pass { "pass" } else { "FAIL" }.to_string(),
                ),
                Err(why) => ("—".to_string(), format!("FAIL ({why})")),
            };
            [
                r.case.to_string(),
                r.label.to_string(),
                model,
                format!("{} {}", band(r.lo, r.hi), r.unit)
                    .trim_end()
                    .to_string(),
                result,
                r.basis.line(),
            ]
        })
        .collect();
    let head = ["case", "figure", "model", "band", "result", "basis"];
    let width = |i: usize| {
        cells
            .iter()
            .map(|c| c[i].chars().count())
            .chain([head[i].len()])
            .max()
            .unwrap_or(0)
    };
    let w: [usize; 5] = std::array::from_fn(width);
    let line = |c: [&str; 6]| {
        format!(
            "{:<w0$}  {:<w1$}  {:>w2$}  {:>w3$}  {:<w4$}  {}",
            c[0],
            c[1],
            c[2],
            c[3],
            c[4],
            c[5],
            w0 = w[0],
            w1 = w[1],
            w2 = w[2],
            w3 = w[3],
            w4 = w[4]
        )
        .trim_end()
        .to_string()
    };
    let _ = writeln!(o, "{}", line(head));
    for c in &cells {
        let _ = writeln!(o, "{}", line(std::array::from_fn(|i| c[i].as_str())));
    }
    let mut noted: Vec<&str> = Vec::new();
    for r in rows.iter().filter(|r| !r.note.is_empty()) {
        if !noted.contains(&r.case) {
            noted.push(r.case);
            let _ = writeln!(o, "  {}: {}", r.case, r.note);
        }
    }
    let passed = rows.iter().filter(|r| r.pass).count();
    let _ = writeln!(o, "{passed} of {} checks pass", rows.len());
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `--wide`: each heading starts where its column starts, whatever the cells' lengths.
    #[test]
    fn the_wide_table_s_headings_sit_over_their_columns() {
        let row = |case, label, x, basis| Row {
            case,
            label,
            model: Ok(x),
            lo: 50.0,
            hi: 70.0,
            unit: "°C",
            basis,
            pass: x <= 70.0,
            note: "",
        };
        let rows = [
            row(
                "parked_phoenix",
                "cabin air after 1 h",
                59.2,
                Basis::Published("McLaren 2005"),
            ),
            row(
                "parked_spread",
                "cabin air after 1 h, highest of many points",
                72.3,
                Basis::Engineering("a long reasoning of many words"),
            ),
        ];
        let t = table_wide(&rows);
        let lines: Vec<Vec<char>> = t.lines().map(|l| l.chars().collect()).collect();
        let head = &lines[0];
        for name in ["figure", "model", "band", "result", "basis"] {
            let h: Vec<char> = name.chars().collect();
            let at = (0..head.len())
                .find(|&i| head[i..].starts_with(&h))
                .unwrap();
            for l in &lines[1..3] {
                // Left-aligned columns start at their heading; right-aligned ones end where
                // their heading ends; either way the cell's first or last character is there.
                let starts = l[at] != ' ' && (at == 0 || l[at - 1] == ' ');
                let end = at + h.len() - 1;
                let ends = l[end] != ' ' && l.get(end + 1).is_none_or(|c| *c == ' ');
                assert!(starts || ends, "{name}:\n{t}");
            }
        }
        assert!(lines[2].iter().collect::<String>().contains("FAIL"), "{t}");
    }

    #[test]
    fn climates_expand_to_their_keys() {
        let s = expand_sets(&["climate=phoenix_july", "ambient.t_c=35"]).unwrap();
        assert!(s.contains(&"ambient.t_c=42.0".to_string()), "{s:?}");
        assert_eq!(s.last().unwrap(), "ambient.t_c=35");
        assert!(expand_sets(&["climate=nowhere"]).is_err());
    }

    /// The chapter-5 cases start as the MathWorks example does (cabin and body at 25 °C in
    /// 30 °C air, RH 0.5, 0.06 kg/s fresh air, AC on, no sun), and the physics' direction holds:
    /// the cooled body below the ambient takes more outside heat with the larger h(V), so
    /// the cabin is warmer with it; and the more strongly the air is tied to the body (the
    /// MathWorks cabin's inside h of 40 against 8, no interior mass), the more of that heat
    /// reaches the air.
    #[test]
    fn thesis_ch5_runs_the_thesis_s_setup() {
        let d = crate::config::Config::default();
        assert_eq!(d.model.ambient.t_c, 30.0);
        assert_eq!(d.model.ambient.rh, 0.5);
        assert_eq!(d.model.hvac.fan_kg_s, 0.06);
        assert!(d.model.hvac.ac && !d.model.hvac.recirc);
        for c in [thesis_ch5(false), thesis_ch5(true)] {
            for r in &c.runs {
                assert!(r.sets.contains(&"cabin.t_init_c=25"), "{:?}", r.sets);
                assert!(r.sets.contains(&"sun.enabled=false"), "{:?}", r.sets);
                assert!(r.sets.contains(&"hvac.recirc=false"), "{:?}", r.sets);
                // cabin's own walls: no wall's capacity is set.
                assert!(
                    !r.sets.iter().any(|s| s.starts_with("surfaces.")),
                    "{:?}",
                    r.sets
                );
            }
        }
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("cycles");
        let rows = run(&[thesis_ch5(false), thesis_ch5(true)], &dir, 1);
        let own = rows[0].model.clone().unwrap();
        let mathworks = rows[2].model.clone().unwrap();
        assert!(own > 0.0, "{rows:?}");
        assert!(mathworks > own, "{rows:?}");
        assert!(rows[1].model.clone().unwrap() < 0.0, "{rows:?}");
    }

    /// The spread cases run every point issue 21 names: the soak at each hour 11:00–16:00,
    /// empty and with one aboard (and facing each compass way, which no source states); the
    /// cold EV at RH 0.5 and 0.9 and between.
    #[test]
    fn the_spreads_cover_the_issue_s_points() {
        let soak = spread_soak();
        assert_eq!(soak.runs.len(), 144);
        for h in 11..=16 {
            for n in 0..=1 {
                for (deg, wind) in [0, 90, 180, 270].into_iter().zip(["1.41", "2.76", "3.10"]) {
                    let want = [
                        format!("sun.clock_time_h={h}"),
                        format!("occupants.count={n}"),
                        format!("route.heading_deg={deg}"),
                        format!("convection.wind_mps={wind}"),
                    ];
                    assert!(
                        soak.runs
                            .iter()
                            .any(|r| want.iter().all(|w| r.sets.contains(&w.as_str()))),
                        "{h} h, {n} aboard, heading {deg}"
                    );
                }
            }
        }
        let ev = spread_ev_cold();
        for rh in ["ambient.rh=0.5", "ambient.rh=0.9"] {
            assert!(ev.runs.iter().any(|r| r.sets.contains(&rh)), "{rh}");
        }
    }

    #[test]
    fn the_grid_covers_the_issue_s_range() {
        let g = grid_runs();
        // The issue's grid, and the cold automatic runs with four aboard.
        assert_eq!(g.len(), 20 * 11 * 3 * 2 + 11 * 11);
        assert_eq!(g.iter().filter(|r| r.cycle == "udds").count(), 11 * 11);
        assert!(g.iter().any(|r| r.sets.contains(&"ambient.t_c=-40")));
        assert!(g.iter().any(|r| r.sets.contains(&"ambient.t_c=55")));
    }
}
