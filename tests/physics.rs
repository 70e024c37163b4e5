//! Whole-model physics: steady states computed by hand, the MathWorks operating point,
//! conservation over long runs, dt convergence, controllers and the EV heaters.

use cabin::config::{Config, ConfigBuilder};
use cabin::cycle::{self, Cycle};
use cabin::engine::Engine;
use cabin::physics::load::Load;
use cabin::physics::psychro;
use cabin::physics::surface::SURFACE_NAMES;
use cabin::settings::Setting;
use std::path::Path;

fn config(sets: &[&str]) -> Config {
    let mut b = ConfigBuilder::new();
    for s in sets {
        b.set(s).unwrap();
    }
    b.build().unwrap()
}

fn parked(seconds: f64) -> Cycle {
    Cycle::new("parked", vec![0.0, seconds], vec![0.0, 0.0])
}

fn run(cfg: Config, c: Cycle) -> Engine {
    let mut e = Engine::new(cfg, c).unwrap();
    while !e.finished() {
        e.advance();
    }
    assert_eq!(e.error(), None, "the run stopped");
    e
}

/// No sources at all (EV, no sun, nobody aboard, HVAC off): a hot cabin relaxes to ambient.
/// With a constant outside film, exponentially (to 0.01 K in 60,000 s); with Walton's, whose
/// free film vanishes with the skin's excess (the flux goes as ΔT^4/3), algebraically: the
/// same run is then within 0.1 K and never below the ambient.
#[test]
fn cabin_relaxes_to_ambient_without_sources() {
    // No source in the car; without long wave to a sky colder than the air (which would
    // hold it below).
    let still = |natural: &str| {
        config(&[
            natural,
            "vehicle.powertrain=ev",
            "sun.enabled=false",
            "occupants.count=0",
            "hvac.fan_kg_s=0",
            "hvac.ac=false",
            "cabin.t_init_c=50",
            "sim.dt_s=0.5",
            "radiation.emissivity_paint=0",
            "radiation.emissivity_glass=0",
        ])
    };
    let s = run(still("convection.natural=walton"), parked(60_000.0)).summary(0.0);
    assert!(
        s.t_cabin_final_c > 30.0 && s.t_cabin_final_c - 30.0 < 0.1,
        "{}",
        s.t_cabin_final_c
    );
    let e = run(still("convection.natural=constant"), parked(60_000.0));
    let s = e.summary(0.0);
    assert!(
        (s.t_cabin_final_c - 30.0).abs() < 0.01,
        "{}",
        s.t_cabin_final_c
    );
    let w_amb = psychro::w_from_rh(30.0, 0.5, psychro::P_STD_PA);
    assert!((e.model().state().w_cabin() - w_amb).abs() < 1e-9);
    assert!((s.co2_final_ppm - 400.0).abs() < 1e-6);
    for t in e.model().state().t_surf_c() {
        assert!((t - 30.0).abs() < 0.01);
    }
}

/// Walls without heat capacity (every surface's mass 0, so each skin and inner surface is
/// quasi-steady: an algebraic row of the solver) at a tight tolerance, driving off after a
/// stop, at night with the skins' emissivities 0 (each skin's balance convection and
/// conduction alone; Walton's free film vanishes as the skin nears the air). An algebraic
/// row's error estimate is first order in the step, so the steps fall to the shortest and
/// are taken whatever their error. Such a step kept the Jacobian formed in the stop (the
/// roof's film without its forced part) and took the next step ×0.2 shorter: the roof's
/// balance then cycled as a Newton iteration with that Jacobian, the steps fell to 1e-164 s
/// and the run stopped at 29 s (its sun parts not finite, the 2 × 2 blocks underflowed).
/// The answer converges: the same to 1 mK at 1e-4 and 1e-5 K.
#[test]
fn quasi_steady_walls_hold_a_tight_tolerance() {
    let time_s: Vec<f64> = (0..=60).map(f64::from).collect();
    let speed_mps: Vec<f64> = time_s.iter().map(|t| (t - 20.0).clamp(0.0, 15.0)).collect();
    let at = |tol: &str| {
        let tol = format!("sim.tol={tol}");
        let mut sets = vec![
            "sun.enabled=false",
            "radiation.emissivity_paint=0",
            "radiation.emissivity_glass=0",
            tol.as_str(),
        ];
        let masses = SURFACE_NAMES.map(|s| format!("surfaces.{s}.mass_kg=0"));
        sets.extend(masses.iter().map(String::as_str));
        let c = Cycle::new("drive off", time_s.clone(), speed_mps.clone());
        run(config(&sets), c).summary(0.0).t_cabin_final_c
    };
    let (loose, tight) = (at("1e-4"), at("1e-5"));
    assert!((loose - tight).abs() < 1e-3, "{loose} {tight}");
}

/// A known heat input (five people, no moisture) against the envelope's steady U·A and the
/// leakage: T = T_amb + Q / (Σ U A + ṁ_inf c_p). At 0 °C outside, so that the cabin settles
/// (≈ 15 °C) where the bodies shed all their heat dry (they sweat from ≈ 28 °C on, and then
/// give the air less: `occupants.rs`).
#[test]
fn known_heat_gives_the_hand_computed_steady_state() {
    let cfg = config(&[
        "ambient.t_c=0",
        "vehicle.powertrain=ev",
        "sun.enabled=false",
        "occupants.count=5",
        "occupants.moisture_g_s=0",
        "hvac.fan_kg_s=0",
        "hvac.ac=false",
        "convection.model=constant",
        "sim.dt_s=0.5",
        // Convection and conduction only (long wave has its own hand check below).
        "radiation.emissivity_paint=0",
        "radiation.emissivity_glass=0",
        "radiation.emissivity_interior=0",
    ]);
    // By hand: U = 1 / (1/h_o + L/k + 1/h_i) per surface.
    let (h_o, h_i) = (20.0, 8.0);
    let s = &cfg.model.surfaces;
    let ua: f64 = [
        &s.roof,
        &s.windshield,
        &s.rear_glass,
        &s.side_glass,
        &s.doors,
        &s.floor,
    ]
    .iter()
    .map(|p| p.area_m2 / (1.0 / h_o + p.thickness_m / p.k_w_mk + 1.0 / h_i))
    .sum();
    let a_du = 0.202 * 70f64.powf(0.425) * 1.75f64.powf(0.725);
    let q = a_du * (85.0 + 4.0 * 55.0);
    let w = psychro::w_from_rh(0.0, 0.5, psychro::P_STD_PA);
    let m_inf = cfg.model.ventilation.infiltration_min_kg_s;
    let want = q / (ua + m_inf * psychro::cp_moist(w));
    let e = run(cfg, parked(80_000.0));
    let got = e.summary(0.0).t_cabin_final_c;
    assert!(
        (got - want).abs() < 0.01,
        "got {got}, want {want} (UA {ua:.2} W/K, Q {q:.1} W)"
    );
    assert!(got > 5.0, "the case must be a real test: ΔT {got}");
}

/// The MathWorks example's values (docs/model.md, "Check values the tests hold the model to"): fresh air at 30 °C / 50 %, AC on, one
/// occupant of 70 W and 0.04 g/s, no sun: the cabin settles near 19 °C with ≈ 2.8 kW at the
/// evaporator and ≈ 0.5 g/s of condensate.
#[test]
fn mathworks_operating_point() {
    // The example's 70 W is sensible heat with the moisture on top; cabin's metabolic load is
    // the total, so add the vapour's enthalpy (at ≈ 19 °C).
    let total_w = 70.0 + 0.04e-3 * psychro::h_vapour_j_kg(19.0);
    let met = total_w / (0.202 * 70f64.powf(0.425) * 1.75f64.powf(0.725));
    let mut b = ConfigBuilder::new();
    b.file_text(
        "mathworks.toml",
        &format!(
            r#"
[sun]
enabled = false
[vehicle]
powertrain = "ev"
[convection]
model = "constant"
h_const_w_m2k = 40.0
[cabin]
h_in_w_m2k = 40.0
[occupants]
met_driver_w_m2 = {met}
[ventilation]
leak_cp = 0.0
infiltration_min_kg_s = 0.0
[surfaces.windshield]
area_m2 = 3.5
[surfaces.rear_glass]
area_m2 = 0.0
[surfaces.side_glass]
area_m2 = 0.0
[surfaces.floor]
area_m2 = 0.0
[sim]
dt_s = 0.5
"#
        ),
    )
    .unwrap();
    let cfg = b.build().unwrap();
    let e = run(cfg, parked(30_000.0));
    let sig = e.signals();
    let t = sig.t_cabin_c;
    assert!((t - 19.0).abs() < 1.0, "cabin {t} °C");
    assert!(
        (sig.out.flows.q_evap_w - 2800.0).abs() < 300.0,
        "evaporator {} W",
        sig.out.flows.q_evap_w
    );
    assert!(
        (sig.out.flows.condensate_kg_s * 1e3 - 0.5).abs() < 0.06,
        "{} g/s",
        sig.out.flows.condensate_kg_s * 1e3
    );
    // At steady state the loads sum to zero.
    assert!(
        sig.out.flows.loads[Load::Tot].abs() < 0.5,
        "{}",
        sig.out.flows.loads[Load::Tot]
    );
}

/// Energy, water and CO₂ close every step on a long run through every mode and powertrain.
#[test]
fn conservation_on_long_runs() {
    for (pt, integrator) in [
        ("ice", "ros2"),
        ("ev", "ros2"),
        ("ice", "rk4"),
        ("ev", "rk4"),
    ] {
        let cfg = config(&[
            &format!("vehicle.powertrain={pt}"),
            &format!("sim.integrator={integrator}"),
            "occupants.count=3",
            "cabin.t_init_c=55",
        ]);
        let c = cycle::load("udds", Path::new(".")).unwrap().repeated(3);
        let mut e = Engine::new(cfg, c).unwrap();
        let changes = [
            (600.0, Setting::Recirc(true)),
            (900.0, Setting::Fan(0.12)),
            (
                1200.0,
                Setting::Mode(cabin::physics::control::ControlMode::Auto),
            ),
            (1800.0, Setting::AmbientT(5.0)),
            (2100.0, Setting::Heat(0.7)),
            (
                2400.0,
                Setting::Mode(cabin::physics::control::ControlMode::Ideal),
            ),
            (3000.0, Setting::Ac(false)),
            (
                3300.0,
                Setting::Mode(cabin::physics::control::ControlMode::Manual),
            ),
        ];
        let mut k = 0;
        let mut stored_max: f64 = 0.0;
        while !e.finished() {
            if k < changes.len() && e.time_s() >= changes[k].0 {
                e.apply(&changes[k].1).unwrap();
                k += 1;
            }
            e.advance();
            stored_max = stored_max.max(e.model().stored_energy_j().abs());
        }
        let s = e.summary(0.0);
        let t = e.totals();
        assert!(
            s.residual_energy_rel < 1e-12,
            "{pt}: {}",
            s.residual_energy_rel
        );
        assert!(
            t.residual_energy_max_j < 1e-12 * stored_max * 10.0,
            "{pt}: {} J",
            t.residual_energy_max_j
        );
        let water_stored = e.model().cabin_dry_air_kg() * e.model().state().w_cabin();
        assert!(
            t.residual_water_kg.abs() < 1e-12 * water_stored * 1e3,
            "{pt}: {}",
            t.residual_water_kg
        );
        assert!(
            t.residual_co2_kg.abs() < 1e-12,
            "{pt}: {}",
            t.residual_co2_kg
        );
        assert!(
            s.condensate_g > 10.0,
            "{pt}: the coil ran wet: {}",
            s.condensate_g
        );
        assert!(
            s.e_heater_kj > 10.0,
            "{pt}: the heater ran: {}",
            s.e_heater_kj
        );
    }
}

/// Parked an hour in the Phoenix sun with the blower and AC off (docs/validation.md case 1,
/// until `park:` and `control.mode = "off"` exist: a zero-speed cycle, fan 0, AC off): the
/// published band (cabin air 50–70 °C, hottest interior surface 65–95 °C, no node above
/// 110 °C), and energy closes at rounding level over the soak.
#[test]
fn parked_phoenix_soak() {
    let cfg = config(&[
        "ambient.t_c=42",
        "ambient.rh=0.15",
        "sun.clock_time_h=15",
        "hvac.fan_kg_s=0",
        "hvac.ac=false",
    ]);
    let e = run(cfg, parked(3600.0));
    let s = e.summary(0.0);
    let st = e.model().state();
    let (t_air, t_mass) = (s.t_cabin_final_c, st.t_mass_c());
    let hottest = st.t_surf_c().into_iter().fold(t_mass, f64::max);
    let top = st.t_skin_c().into_iter().fold(hottest, f64::max);
    assert!((50.0..=70.0).contains(&t_air), "cabin air {t_air} °C");
    assert!(
        (65.0..=95.0).contains(&hottest),
        "hottest interior {hottest} °C"
    );
    assert!(top < 110.0, "hottest node {top} °C");
    assert!(s.residual_energy_rel < 1e-12, "{}", s.residual_energy_rel);
}

/// An hour parked at the Phoenix noon (42 °C, RH 0.15, the default sun), HVAC off, with
/// `extra` settings.
fn noon_soak(extra: &[&str]) -> cabin::engine::Summary {
    let mut sets = vec![
        "ambient.t_c=42",
        "ambient.rh=0.15",
        "control.mode=off",
        "sun.clock_time_h=12",
    ];
    sets.extend_from_slice(extra);
    run(config(&sets), parked(3600.0)).summary(0.0)
}

/// A body cannot give sensible heat to air hotter than its skin (ASHRAE HOF 2017 ch. 9's dry
/// heat loss): parked at the Phoenix noon, where the cabin passes 69 °C, a driver aboard leaves
/// the air within 0.1 K of the empty car's (the configured 57 W of sensible heat had it 1.0 K
/// warmer), gives it water (sweat), and the energy still closes.
#[test]
fn a_driver_gives_a_cabin_hotter_than_skin_no_heat_but_sweat() {
    // In the phoenix_july climate's wind.
    let soak = |n: &str| noon_soak(&["convection.wind_mps=2.76", n]);
    let (empty, driver) = (soak("occupants.count=0"), soak("occupants.count=1"));
    assert!(empty.t_cabin_final_c > 60.0, "{}", empty.t_cabin_final_c);
    let d = driver.t_cabin_final_c - empty.t_cabin_final_c;
    assert!(d.abs() < 0.1, "the driver moves the air {d} K");
    assert!(driver.rh_cabin_final > 2.0 * empty.rh_cabin_final);
    assert!(
        driver.residual_energy_rel < 1e-12,
        "{}",
        driver.residual_energy_rel
    );
}

/// The paint's share of the soak (issue 21, item 1): parked an hour in the sun, a silver
/// Honda Civic (shell solar reflectance 0.57) had cabin air 5–6 °C cooler than an otherwise
/// identical black one (0.05) (Levinson et al. 2011, *Applied Energy*, "Potential benefits of
/// solar reflective car shells"). The same shells on the default car at the Phoenix noon
/// soak: α 0.95 against 0.43 on the roof and doors. With the MathWorks example's foam-like
/// walls (R 0.5 and 0.75 m²K/W) this was 3.4 K.
#[test]
fn paint_moves_the_noon_soak_as_measured() {
    let soak = |alpha: &str| {
        noon_soak(&[
            "occupants.count=0",
            &format!("surfaces.roof.absorptivity={alpha}"),
            &format!("surfaces.doors.absorptivity={alpha}"),
        ])
        .t_cabin_final_c
    };
    let d = soak("0.95") - soak("0.43");
    assert!((4.5..=7.0).contains(&d), "black − silver {d} K");
}

/// Cloud and shade take the sun, not add to it (issue 21, item 2). Overcast, Kasten &
/// Czeplak leave a quarter of the clear global, all diffuse; the warmer overcast sky's long
/// wave (Walton's factor) was worth +1.9 K over a clear sky's when cloud changed only that,
/// against a clear rise of about 21 K: so the overcast rise is under half the clear one. In
/// the shade the beam is gone and the diffuse sky stays: less than in the sun, more than none.
/// And over the cover 0..10, at 15:00 and at noon, the sun that gets into the car falls from
/// 3 tenths on (the glass's share of a sky that Kasten & Czeplak make dimmer at every step;
/// below, within 1 % of the clear sky's), and the soak's rise over the same cloud's night
/// (what the sun adds to it) falls with it: a cloud light spread with the clear sky's
/// brightening towards the sun had the half-covered soak 1.2 K above the clear one in this
/// measure.
#[test]
fn cloud_and_shade_cool_the_soak() {
    let soak = |hour: &str, extra: &[&str]| {
        let mut sets = vec![
            "ambient.t_c=42",
            "ambient.rh=0.15",
            "control.mode=off",
            "occupants.count=0",
            hour,
        ];
        sets.extend_from_slice(extra);
        run(config(&sets), parked(3600.0)).summary(0.0)
    };
    let rise = |extra: &[&str]| soak("sun.clock_time_h=15", extra).t_cabin_final_c - 42.0;
    let clear = rise(&[]);
    let overcast = rise(&["radiation.sky_cover_tenths=10"]);
    let shade = rise(&["sun.shaded=true"]);
    let dark = rise(&["sun.enabled=false"]);
    assert!(clear > 15.0, "clear rise {clear} K");
    assert!(
        overcast < 0.5 * clear,
        "overcast {overcast} K, clear {clear} K"
    );
    assert!(
        shade < clear && shade > dark,
        "shade {shade}, clear {clear}, no sun {dark}"
    );
    assert!(overcast > dark, "overcast {overcast}, no sun {dark}");
    for hour in ["sun.clock_time_h=12", "sun.clock_time_h=15"] {
        let mut clear: Option<(f64, f64)> = None;
        let mut last: Option<(f64, f64)> = None;
        for n in [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10] {
            let cover = format!("radiation.sky_cover_tenths={n}");
            let lit = soak(hour, &[&cover]);
            let night = soak(hour, &[&cover, "sun.enabled=false"]);
            let l = &lit.loads_kj;
            let sun_in_kj = l[Load::Dir] + l[Load::Dif] + l[Load::Ref];
            let sun_rise_k = lit.t_cabin_final_c - night.t_cabin_final_c;
            let (sun_clear, rise_clear) = *clear.get_or_insert((sun_in_kj, sun_rise_k));
            // A few tenths take almost nothing from the global (1 − 0.75 c^3.4) but turn beam
            // that falls on the opaque roof into even sky light that the side glass sees: up
            // to +0.8 % of sun in and +0.22 K (0.9 % of the rise) at 3 tenths with the
            // TMY3-fitted sky and the sedan's wall resistances. Never more than 1 % above the
            // clear sky, in the sun let in or the rise it makes; from 3 tenths on, less at
            // every step.
            assert!(
                sun_in_kj <= sun_clear * 1.01 && sun_rise_k <= rise_clear * 1.01,
                "{hour}, {n} tenths: {sun_in_kj} kJ, +{sun_rise_k} K against clear {sun_clear}, {rise_clear}"
            );
            if let (Some((sun_last, rise_last)), true) = (last, n > 3) {
                assert!(
                    sun_in_kj <= sun_last * (1.0 + 1e-9),
                    "{hour}, {n} tenths: {sun_in_kj} kJ in after {sun_last}"
                );
                assert!(
                    sun_rise_k <= rise_last + 0.02,
                    "{hour}, {n} tenths: the sun adds {sun_rise_k} K after {rise_last}"
                );
            }
            last = Some((sun_in_kj, sun_rise_k));
        }
    }
}

/// At a steady 30 m/s under the default sun, the opaque panels pass a few per cent of the
/// sun they absorb (the sun is taken at the outer skin): their solar load is the solar load
/// less that of the same car with black-out panels (α 0). By hand, a panel passes
/// `U_in / (h_o + h_r + U_in)` of what it absorbs, `U_in = 1/(R + 1/(h_i + h_r,i))`: the
/// roof (R 0.28) 2.8 of ≈ 72 W/m²K, ≈ 4 % of its ≈ 1 kW, the doors (R 0.2) ≈ 5 % of their
/// ≈ 0.5 kW: ≈ 65 W (with the example's R 0.5 and 0.75 it was 40–50 W, the issue's estimate).
#[test]
fn panels_pass_little_sun_at_speed() {
    let v30 = || Cycle::new("v30", vec![0.0, 3600.0], vec![30.0, 30.0]);
    let q_sol = |sets: &[&str]| {
        let e = run(config(sets), v30());
        let l = e.signals().out.flows.loads;
        (l[Load::Dir] + l[Load::Dif] + l[Load::Ref], e)
    };
    let (all, e) = q_sol(&[]);
    let (glass_only, _) = q_sol(&[
        "surfaces.roof.absorptivity=0",
        "surfaces.doors.absorptivity=0",
        "surfaces.floor.absorptivity=0",
    ]);
    let panels = all - glass_only;
    assert!(
        (40.0..=90.0).contains(&panels),
        "panels' solar load {panels} W"
    );
    // The roof skin: ≈ 6 K above the air in a 63 W/m²K stream and before a 17 °C sky.
    let skin = e.model().state().t_skin_c()[0];
    assert!((33.0..=40.0).contains(&skin), "roof skin {skin} °C");
}

/// The nine loads sum to the cabin's (air + interior) energy change.
#[test]
fn loads_sum_to_the_cabin_energy_change() {
    let cfg = config(&["occupants.count=2", "cabin.t_init_c=45"]);
    let e0 = Engine::new(cfg.clone(), cycle::load("us06", Path::new(".")).unwrap()).unwrap();
    let cabin_energy = |e: &Engine| {
        let m = e.model();
        m.cabin_dry_air_kg() * m.state().h_cabin_j_kg()
            + m.params().cabin.interior_mass_kg
                * m.params().cabin.interior_cp_j_kgk
                * m.state().t_mass_c()
    };
    let before = cabin_energy(&e0);
    let e = run(cfg, cycle::load("us06", Path::new(".")).unwrap());
    let s = e.summary(0.0);
    // (That the total is the sum of the nine loads is its definition, not a test: the
    // conservation test is the cabin's energy change against it.)
    let change_kj = (cabin_energy(&e) - before) / 1e3;
    assert!(
        (change_kj - s.loads_kj[Load::Tot]).abs() < 1e-6,
        "{change_kj} vs {}",
        s.loads_kj[Load::Tot]
    );
    assert!(
        s.loads_kj[Load::Dir] > 0.0 && s.loads_kj[Load::Hvac] < 0.0 && s.loads_kj[Load::Amb] > 0.0
    );
}

/// Halving the engine's step moves the cabin temperature by less than 0.01 K: ROS2 at its
/// default 1 s against 0.5 s, and the explicit oracle RK4 at 0.1 s against 0.05 s.
#[test]
fn dt_convergence() {
    let trace = |dt: f64, mode: &str, integrator: &str| {
        let cfg = config(&[
            &format!("sim.dt_s={dt}"),
            &format!("control.mode={mode}"),
            &format!("sim.integrator={integrator}"),
            "cabin.t_init_c=50",
        ]);
        let mut e =
            Engine::new(cfg, cycle::load("lap", Path::new(".")).unwrap().repeated(3)).unwrap();
        let mut out = Vec::new();
        let every = (1.0 / dt).round() as u64;
        while !e.finished() {
            e.advance();
            if e.steps().is_multiple_of(every) {
                out.push(e.model().t_cabin_c());
            }
        }
        out
    };
    for (integrator, dt) in [("ros2", 1.0), ("rk4", 0.1)] {
        for mode in ["manual", "auto"] {
            let a = trace(dt, mode, integrator);
            let b = trace(0.5 * dt, mode, integrator);
            let worst = a
                .iter()
                .zip(&b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            eprintln!("dt convergence {integrator} {mode}: {worst} K");
            assert!(worst < 0.01, "{integrator} {mode}: {worst} K");
        }
    }
}

/// The ideal mode is the thesis's pull-down load: with an interior that follows the air (the
/// thesis's single lump) the cabin follows T_comf + (T_0 − T_comf) e^(−t/t_c),
/// t_c = t_p / ln|T_0 − T_comf| = 168.8 s for 60 → 25 °C in 600 s.
#[test]
fn ideal_pulldown() {
    let cfg = config(&[
        "control.mode=ideal",
        "control.setpoint_c=25",
        "cabin.t_init_c=60",
        "hvac.evap_q_max_w=30000",
        // The supply is bounded to a realisable state (never below the 4 °C coil): the
        // blower at its maximum carries the pull-down's heat at the supply temperatures a
        // coil can reach.
        "hvac.fan_kg_s=0.15",
        // The walls' inner surfaces, at 60 °C, give their heat to the air directly
        // (h_i A): halve h_i so the bounded supply keeps up to the end.
        "cabin.h_in_w_m2k=4",
        "cabin.interior_mass_kg=0.5",
        "cabin.interior_area_m2=50",
        // Transmitted sun would heat the small interior above the air, and long wave tie it
        // to the walls: no single lump.
        "sun.enabled=false",
        "radiation.emissivity_interior=0",
    ]);
    let mut e = Engine::new(cfg, parked(900.0)).unwrap();
    let tc = 600.0 / (60.0f64 - 25.0).ln();
    assert!((tc - 168.8).abs() < 0.05);
    let mut peak: f64 = 0.0;
    for t_check in [0.5 * tc, tc, 2.0 * tc, 3.0 * tc] {
        while e.time_s() < t_check - 1e-9 {
            e.advance();
            peak = peak.max(e.signals().out.flows.q_evap_w);
        }
        let want = 25.0 + 35.0 * (-e.time_s() / tc).exp();
        let got = e.model().t_cabin_c();
        assert!(
            (got - want).abs() < 0.1,
            "t {}: {got} vs {want}",
            e.time_s()
        );
    }
    // The capacity it needed at the start: about C·35 K / t_c plus the other loads.
    let c = e.model().cabin_capacity_j_k();
    assert!(peak > c * 35.0 / tc, "{peak} W");
    let s = e.summary(0.0);
    assert!(s.e_evap_kj > 0.0 && s.e_compressor_kj > 0.0 && s.condensate_g >= 0.0);
}

/// The automatic mode holds its set-point when the hardware can: cooling a hot-soaked cabin
/// on an aggressive cycle, and heating an EV in the cold. Over the second pass the cabin stays
/// within 1 K of the set-point, and its mean within 0.3 K; the end is looser (0.7 K): US06
/// ends in a deceleration to idle that halves the outside convection, a load step the PI
/// rejects over minutes.
#[test]
fn auto_mode_holds_the_setpoint() {
    let us06 = || cycle::load("us06", Path::new(".")).unwrap().repeated(2);
    let hold = |what: &str, cfg: Config| {
        let mut e = Engine::new(cfg, us06()).unwrap();
        let (mut sum, mut n, mut worst) = (0.0, 0.0, 0.0f64);
        while !e.finished() {
            e.advance();
            if e.time_s() > 600.0 {
                let t = e.model().t_cabin_c();
                sum += t;
                n += 1.0;
                worst = worst.max((t - 22.0).abs());
            }
        }
        let s = e.summary(0.0);
        assert!(worst < 1.0, "{what}: {worst} K off");
        assert!((sum / n - 22.0).abs() < 0.3, "{what}: mean {}", sum / n);
        assert!(
            (s.t_cabin_final_c - 22.0).abs() < 0.7,
            "{what}: {}",
            s.t_cabin_final_c
        );
        s
    };
    let s = hold(
        "cooling",
        config(&[
            "control.mode=auto",
            "cabin.t_init_c=45",
            "sun.enabled=false",
        ]),
    );
    assert!(
        s.time_to_air_comfort_s.unwrap() < 600.0,
        "{:?}",
        s.time_to_air_comfort_s
    );
    let s = hold(
        "heating",
        config(&[
            "control.mode=auto",
            "vehicle.powertrain=ev",
            "ambient.t_c=-5",
            "ambient.rh=0.7",
        ]),
    );
    assert!(s.e_heater_kj > 0.0 && s.e_evap_kj == 0.0);
}

/// In freezing weather a PTC-heated EV loses more range than a heat-pump one, by the COP.
#[test]
fn ev_heaters_in_the_cold() {
    let run_ev = |heater: &str| {
        let cfg = config(&[
            "vehicle.powertrain=ev",
            &format!("ev.heater={heater}"),
            "ambient.t_c=-10",
            "ambient.rh=0.6",
            "control.mode=auto",
            "sun.enabled=false",
        ]);
        let e = run(cfg, cycle::load("udds", Path::new(".")).unwrap());
        (e.summary(0.0), e.model().state().t_coolant_c())
    };
    let (ptc, t_ptc) = run_ev("ptc");
    let (hp, t_hp) = run_ev("heat_pump");
    assert!(ptc.e_heater_kj > 1000.0, "{}", ptc.e_heater_kj);
    // The heater loop (10 kJ/K, from −10 °C) holds what the heater gave and the core did not
    // take: E_source − E_core = C ΔT; the PTC's source is its electrical energy, the heat
    // pump's its electrical energy times the COP (1.7 + 0.2·10/19 at −10 °C).
    let loop_kj = |t_end: f64| 10.0 * (t_end + 10.0);
    let d_ptc = ptc.e_heater_elec_kj - ptc.e_heater_kj - loop_kj(t_ptc);
    assert!(d_ptc.abs() < 1e-6 * ptc.e_heater_kj, "{d_ptc}");
    let cop = 1.7 + 0.2 * 10.0 / 19.0;
    let d_hp = hp.e_heater_elec_kj * cop - hp.e_heater_kj - loop_kj(t_hp);
    assert!(d_hp.abs() < 1e-6 * hp.e_heater_kj, "{d_hp}");
    assert!(ptc.ev_range_penalty_pct.unwrap() > hp.ev_range_penalty_pct.unwrap() + 5.0);
    assert!(ptc.fuel_hvac_l.is_none());
}

/// The sun moves across the car as it turns: the windshield takes more beam facing the sun.
#[test]
fn surfaces_follow_the_heading() {
    // 14:00 in Phoenix in July: the sun is to the south-west (bearing ≈ 250°).
    let q_dir = |heading_deg: f64| {
        // Only the windshield lets the sun in.
        let cfg = config(&[
            &format!("route.heading_deg={heading_deg}"),
            "surfaces.rear_glass.transmissivity=0",
            "surfaces.side_glass.transmissivity=0",
        ]);
        Engine::new(cfg, parked(10.0))
            .unwrap()
            .signals()
            .out
            .flows
            .loads[Load::Dir]
    };
    // Heading is CCW from east: −160° points to bearing 250°.
    let toward = q_dir(-160.0);
    let away = q_dir(20.0);
    // Windshield tilt 30°, sun ≈ 60° high: cos θ ≈ 1.0 facing it, ≈ 0.5 facing away.
    assert!(toward > 1.6 * away, "toward {toward} W, away {away} W");
}

/// Issue 20: inputs that made the explicit step diverge (a 0.1 and a 0.01 kg windshield, a
/// roof of k 500, 0.1 mm, 0.01 kg, every wall without heat capacity) run to the end of a hot
/// UDDS with finite, physical answers.
#[test]
fn stiff_and_quasi_steady_walls_run() {
    let zero: Vec<String> = cabin::physics::surface::SURFACE_NAMES
        .iter()
        .map(|n| format!("surfaces.{n}.mass_kg=0"))
        .collect();
    let cases: Vec<Vec<String>> = vec![
        vec!["surfaces.windshield.mass_kg=0.1".into()],
        vec!["surfaces.windshield.mass_kg=0.01".into()],
        vec![
            "surfaces.roof.k_w_mk=500".into(),
            "surfaces.roof.thickness_m=0.0001".into(),
            "surfaces.roof.mass_kg=0.01".into(),
        ],
        zero,
    ];
    for sets in cases {
        let mut all: Vec<&str> = vec!["ambient.t_c=35"];
        all.extend(sets.iter().map(|s| s.as_str()));
        let e = run(config(&all), cycle::load("udds", Path::new(".")).unwrap());
        let s = e.summary(0.0);
        assert!(
            s.t_cabin_final_c > 20.0 && s.t_cabin_final_c < 40.0,
            "{sets:?}: {}",
            s.t_cabin_final_c
        );
        assert!(
            s.e_compressor_kj.is_finite() && s.residual_energy_rel < 1e-10,
            "{sets:?}"
        );
    }
}

/// Issue 20: a run whose state stops being finite (the explicit oracle RK4 at 1 s on a 0.1 kg
/// windshield, far beyond its stability) stops with one line naming the node and the time.
#[test]
fn a_divergent_run_stops_and_names_the_node() {
    let cfg = config(&[
        "ambient.t_c=35",
        "sim.integrator=rk4",
        "surfaces.windshield.mass_kg=0.1",
    ]);
    let mut e = Engine::new(cfg, cycle::load("udds", Path::new(".")).unwrap()).unwrap();
    while !e.finished() {
        e.advance();
    }
    let err = e.error().expect("the run stops");
    assert!(err.starts_with("solver: windshield"), "{err}");
    assert!(err.contains("at t = "), "{err}");
    assert!(e.time_s() < e.end_s());
    // The state left is the last one accepted, not the rejected one: every node finite and
    // inside the bounds the check holds it to (-150..600 °C for a temperature), and the
    // summary's final cabin air that state's (the run began at 35 °C and stopped in
    // seconds).
    use cabin::physics::model::state::{T_COOLANT, T_SURF};
    let x = e.model().state().x.to_vec();
    assert!(x.iter().all(|v| v.is_finite()), "{x:?}");
    for (i, t) in x.iter().enumerate().take(T_COOLANT).skip(T_SURF) {
        assert!(
            (-150.0..=600.0).contains(t),
            "{}: {t}",
            cabin::physics::model::state::name(i)
        );
    }
    let s = e.summary(0.0);
    assert_eq!(s.t_cabin_final_c, e.model().t_cabin_c());
    assert!(
        s.t_cabin_final_c > 20.0 && s.t_cabin_final_c < 60.0,
        "{}",
        s.t_cabin_final_c
    );
    assert!(s.incomplete.is_some());
}

/// Issue 20: ROS2 at its defaults against an independent method, explicit RK4 at 0.05 s, on
/// three laps from a 50 °C soak in auto: the cabin air within 0.05 K at every second, the HVAC
/// energy within 0.5 %.
#[test]
fn ros2_at_its_defaults_matches_rk4_fine() {
    let trace = |sets: &[&str]| {
        let mut all = vec!["cabin.t_init_c=50", "control.mode=auto"];
        all.extend_from_slice(sets);
        let mut e = Engine::new(
            config(&all),
            cycle::load("lap", Path::new(".")).unwrap().repeated(3),
        )
        .unwrap();
        // The cabin at every whole second.
        let mut out = Vec::new();
        while !e.finished() {
            e.advance();
            let t = e.time_s();
            if (t - t.round()).abs() < 1e-9 {
                out.push((t.round() as u64, e.model().t_cabin_c()));
            }
        }
        let s = e.summary(0.0);
        (out, s.e_compressor_kj + s.e_blower_kj + s.e_heater_kj)
    };
    let (a, ea) = trace(&[]);
    let (b, eb) = trace(&["sim.integrator=rk4", "sim.dt_s=0.05"]);
    let b: std::collections::BTreeMap<u64, f64> = b.into_iter().collect();
    let a: Vec<f64> = a.iter().map(|(t, x)| x - b[t]).collect();
    let b = vec![0.0; a.len()];
    assert!(a.len() > 300);
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(worst < 0.05, "{worst} K");
    assert!((ea - eb).abs() < 0.005 * eb, "{ea} vs {eb} kJ");
}

/// Issue 23 item 4: a live setting keeps the solver's Jacobian (ROS2 is second order with any
/// `J`). With a change of the blower, the set-point, the mode or the flap every 3 to 9 s, ROS2
/// at its defaults stays within the solver's stated accuracy of an independent method,
/// explicit RK4 at 0.05 s with the same changes at the same times (whole seconds, on both
/// grids): the cabin air within 0.05 K at every second, the HVAC energy within 0.5 %, on hot
/// UDDS and winter EV auto; and on hot UDDS it forms fewer Jacobians than there are changes.
#[test]
fn ros2_keeps_its_accuracy_through_live_changes() {
    use cabin::physics::control::ControlMode;
    // The k-th change, and the whole second it falls on.
    let change = |k: u64| match k % 8 {
        0 => Setting::Fan(0.12),
        1 => Setting::Setpoint(19.0),
        2 => Setting::Recirc(true),
        3 => Setting::Mode(ControlMode::Manual),
        4 => Setting::Fan(0.03),
        5 => Setting::Mode(ControlMode::Auto),
        6 => Setting::Setpoint(25.0),
        _ => Setting::Recirc(false),
    };
    let at_s = |k: u64| 5 * k + 3 + (k * 7) % 5;
    let trace = |case: &[&str], sets: &[&str]| {
        let mut all = case.to_vec();
        all.extend_from_slice(sets);
        let mut e =
            Engine::new(config(&all), cycle::load("udds", Path::new(".")).unwrap()).unwrap();
        let (mut out, mut k) = (Vec::new(), 0);
        while !e.finished() {
            let t = e.time_s();
            if (t - t.round()).abs() < 1e-9 && t.round() as u64 == at_s(k) {
                e.apply(&change(k)).unwrap();
                k += 1;
            }
            e.advance();
            let t = e.time_s();
            if (t - t.round()).abs() < 1e-9 {
                out.push((t.round() as u64, e.model().t_cabin_c()));
            }
        }
        let s = e.summary(0.0);
        let energy = s.e_compressor_kj + s.e_blower_kj + s.e_heater_kj + s.e_heater_elec_kj;
        (out, energy, k, s.solver_jacobians)
    };
    let hot: &[&str] = &["ambient.t_c=35", "ambient.rh=0.5"];
    let winter: &[&str] = &[
        "ambient.t_c=-7",
        "vehicle.powertrain=ev",
        "control.mode=auto",
        "control.setpoint_c=22",
    ];
    for case in [hot, winter] {
        let (a, ea, changes, jacobians) = trace(case, &[]);
        let (b, eb, _, _) = trace(case, &["sim.integrator=rk4", "sim.dt_s=0.05"]);
        assert!(changes > 250, "{changes}");
        if case == hot {
            // Forming it at every change took at least one a change (the winter case's mode
            // switches are rejected often enough that two in a row form it again anyway).
            assert!(
                jacobians < changes,
                "{jacobians} Jacobians, {changes} changes"
            );
        }
        let b: std::collections::BTreeMap<u64, f64> = b.into_iter().collect();
        assert_eq!(a.len(), b.len());
        let worst = a.iter().map(|(t, x)| (x - b[t]).abs()).fold(0.0, f64::max);
        assert!(worst < 0.05, "{case:?}: {worst} K");
        assert!((ea - eb).abs() < 0.005 * eb, "{case:?}: {ea} vs {eb} kJ");
    }
}

/// userpass5 #4: the drag's air density is the ambient's (it was a fixed 1.2 kg/m³, so an
/// EV's HWFET cost the same at −10 and 35 °C). The run at each ambient equals the same run
/// with `vehicle.air_density_kg_m3` set to the moist-air density by hand,
/// `ρ = (1 + W) p / (R_da T (1 + 1.6078 W))` (ASHRAE HOF 2017 ch. 1, eq. 28), and the cold
/// run costs more.
#[test]
fn the_drag_takes_the_ambient_air_density() {
    use cabin::physics::psychro;
    let drive_kwh = |sets: &[String]| {
        let mut b = cabin::config::ConfigBuilder::new();
        b.set("vehicle.powertrain=ev").unwrap();
        for s in sets {
            b.set(s).unwrap();
        }
        let cycle = cabin::cycle::load("hwfet", std::path::Path::new(".")).unwrap();
        let mut e = cabin::engine::Engine::new(b.build().unwrap(), cycle).unwrap();
        while !e.finished() {
            e.advance();
        }
        e.summary(0.0).ev_drive_kwh.unwrap()
    };
    let mut at = Vec::new();
    for (t_c, rh, p_pa) in [
        (-10.0, 0.7, 101_325.0),
        (35.0, 0.4, 101_325.0),
        (20.0, 0.5, 70_000.0),
    ] {
        let amb = [
            format!("ambient.t_c={t_c}"),
            format!("ambient.rh={rh}"),
            format!("ambient.p_pa={p_pa}"),
        ];
        let w = psychro::w_from_rh(t_c, rh, p_pa);
        let rho = (1.0 + w) * p_pa / (287.042 * (t_c + 273.15) * (1.0 + 1.6078 * w));
        let mut fixed = amb.to_vec();
        fixed.push(format!("vehicle.air_density_kg_m3={rho}"));
        let (own, by_hand) = (drive_kwh(&amb), drive_kwh(&fixed));
        assert!(
            (own / by_hand - 1.0).abs() < 1e-4,
            "{t_c} °C, {p_pa} Pa: {own} against {by_hand} kWh"
        );
        at.push(own);
    }
    // ρ 1.34 against 1.13 kg/m³: HWFET's aerodynamic half of the energy 18 % dearer.
    assert!(at[0] > 1.06 * at[1], "{at:?}");
    // 70 kPa: 0.71 of sea level's density at 20 °C, the drag cheaper than either.
    assert!(at[2] < at[1], "{at:?}");
}

/// A cabin that exchanges no air while its occupants breathe fills with CO₂: past a tenth of
/// the air (beyond the model's trace gas and what people survive) the run stops and says
/// why, where it ran on to 311 million ppm with exit 0 (userpass14 #15). By mass balance, 9
/// occupants at 1 g/s into 0.5 m³ (≈ 0.6 kg of air) pass 100,000 ppm (≈ 0.15 kg/kg) in
/// about 10 s; the same car with the default infiltration stays far below it.
#[test]
fn a_sealed_cabin_full_of_co2_stops_the_run() {
    let sealed = [
        "occupants.count=9",
        "occupants.co2_g_s=1",
        "cabin.volume_m3=0.5",
        "ventilation.infiltration_min_kg_s=0",
        "ventilation.leak_area_m2=0",
        "hvac.fan_kg_s=0",
        "hvac.recirc=true",
        "hvac.recirc_fraction=1",
    ];
    let mut e = Engine::new(
        config(&sealed),
        cycle::load("park:600", Path::new(".")).unwrap(),
    )
    .unwrap();
    while !e.finished() {
        e.advance();
    }
    let err = e.error().expect("the run stops");
    assert!(err.starts_with("solver: cabin CO₂ at "), "{err}");
    assert!(e.time_s() > 5.0 && e.time_s() < 20.0, "{}", e.time_s());
    let open = config(&["occupants.count=1", "hvac.fan_kg_s=0.05"]);
    let mut e = Engine::new(open, cycle::load("park:600", Path::new(".")).unwrap()).unwrap();
    while !e.finished() {
        e.advance();
    }
    assert!(e.error().is_none() && e.summary(0.0).co2_final_ppm < 5000.0);
}
