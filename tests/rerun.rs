//! The Rerun mirror through the real binary: a saved recording read back holds the promised
//! entities and equals the CSV; an absent viewer and a viewer that dies mid-run cost a warning,
//! never the run or its CSV.

use crate::common::{cabin, command, tmp};
use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};
use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::io::BufReader;
use std::net::{TcpListener, TcpStream};
use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};

fn free_port() -> u16 {
    TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// CSV rows as (time, column → value).
fn csv(path: &Path) -> Vec<BTreeMap<String, f64>> {
    let text = fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| {
            head.iter()
                .zip(l.split(','))
                .map(|(h, v)| (h.to_string(), v.parse().unwrap()))
                .collect()
        })
        .collect()
}

/// Every data chunk of the recording (the blueprint's chunks left out), by entity path.
fn chunks(path: &Path) -> BTreeMap<String, Vec<Chunk>> {
    let file = BufReader::new(fs::File::open(path).unwrap());
    let mut out: BTreeMap<String, Vec<Chunk>> = BTreeMap::new();
    for msg in DecoderApp::decode_lazy(file) {
        if let LogMsg::ArrowMsg(store, arrow) = msg.expect("a valid .rrd") {
            if store.is_blueprint() {
                continue;
            }
            let c = Chunk::from_arrow_msg(&arrow).unwrap();
            out.entry(c.entity_path().to_string()).or_default().push(c);
        }
    }
    out
}

/// (sim time in s, first f64 of the component) of every row of an entity.
fn values(chunks: &[Chunk], component: &'static str) -> Vec<(f64, f64)> {
    let mut v = Vec::new();
    for c in chunks {
        if c.is_static() {
            continue;
        }
        let times = c.iter_indices(&"sim_time".into()).map(|(t, _)| t.as_i64());
        let data = c.iter_slices::<f64>(component.into());
        for (t, d) in times.zip(data) {
            if let Some(&x) = d.first() {
                v.push((t as f64 * 1e-9, x));
            }
        }
    }
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    v
}

#[test]
fn a_saved_recording_holds_the_scene_and_equals_the_csv() {
    let d = tmp("save");
    let o = cabin(
        &d,
        &[
            "play",
            "--cycle",
            "lap",
            "--rerun",
            "save=lap.rrd",
            "--out",
            "lap.csv",
            "-q",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rec = chunks(&d.join("lap.rrd"));
    let paths: BTreeSet<&str> = rec.keys().map(|s| s.as_str()).collect();
    for p in [
        "/world",
        "/world/road",
        "/world/ground",
        "/world/vehicle",
        "/world/vehicle/body",
        "/world/vehicle/cabin",
        "/world/vehicle/wheel_fl",
        "/world/vehicle/wheel_fl/spin",
        "/world/vehicle/wheel_rr/spin/tyre",
        "/world/wheel_forces",
        "/world/trajectory/head",
        "/world/trajectory/00000",
        "/events",
    ]
    .into_iter()
    .chain(cabin::mirror::series::SERIES.iter().map(|s| s.path))
    {
        assert!(paths.contains(p), "{p} missing from {paths:?}");
    }

    // The cabin temperature equals the CSV at every CSV time (to the CSV's 4 decimals).
    let rows = csv(&d.join("lap.csv"));
    let t_cabin = values(&rec["/thermal/cabin_temp_c"], "Scalars:scalars");
    let rh = values(&rec["/humidity/cabin_rh"], "Scalars:scalars");
    for row in &rows {
        let t = row["time_s"];
        // The same instant; the row of the run's end (112.47 s, printed to 0.01 s) the one
        // within 0.005 s.
        let find = |v: &[(f64, f64)]| {
            v.iter()
                .filter(|(tv, _)| (tv - t).abs() <= 0.005 + 1e-9)
                .min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs()))
                .unwrap_or_else(|| panic!("no value at {t} s"))
                .1
        };
        assert!(
            (find(&t_cabin) - row["t_cabin_c"]).abs() <= 0.5e-4 + 1e-12,
            "{t} s"
        );
        assert!(
            (find(&rh) - row["rh_cabin"]).abs() <= 0.5e-5 + 1e-12,
            "{t} s"
        );
    }
    // One sample per step start (dt 1 s: 0 … 112 s, the last step's start included) and the
    // end (the lap ends at 112.47 s, the CSV's last row); one pose per frame
    // (25 Hz) and the end.
    let end = t_cabin.last().unwrap().0;
    assert!(end > 112.0 && end < 113.0, "{end}");
    assert_eq!(t_cabin.len(), (end / 1.0 - 1e-6).ceil() as usize + 1);
    let poses = rec["/world/vehicle"]
        .iter()
        .filter(|c| !c.is_static())
        .map(|c| c.num_rows())
        .sum::<usize>();
    assert_eq!(
        poses,
        (end * 25.0 + 1e-9).floor() as usize + 2,
        "the grid and the end"
    );
    // The trajectory's closed segments hold every frame once (plus one shared point each).
    let seg_rows: usize = rec
        .iter()
        .filter(|(p, _)| p.starts_with("/world/trajectory/0"))
        .map(|(_, c)| c.len())
        .sum();
    assert_eq!(seg_rows, ((poses - 1) as f64 / 125.0).ceil() as usize);
}

/// A viewer opening a saved file reads it from the start: the static scene (each series's
/// name and colour, the car's meshes, the road) comes before the first frame, so the plots
/// are styled and the car is there from the first screen (userpass10 #30: a 10 MB UDDS
/// recording showed raw entity names, default colours and no car while it loaded, the static
/// chunks being the file's last, written at the end of a run shorter than the batcher's 5 s).
#[test]
fn a_saved_recording_opens_with_its_scene_before_its_frames() {
    let d = tmp("order");
    let o = cabin(
        &d,
        &["play", "--cycle", "udds", "--rerun", "save=udds.rrd", "-q"],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let file = BufReader::new(fs::File::open(d.join("udds.rrd")).unwrap());
    // (entity path, static) of every data chunk, in the file's order.
    let mut order: Vec<(String, bool)> = Vec::new();
    for msg in DecoderApp::decode_lazy(file) {
        if let LogMsg::ArrowMsg(store, arrow) = msg.expect("a valid .rrd")
            && !store.is_blueprint()
        {
            let c = Chunk::from_arrow_msg(&arrow).unwrap();
            order.push((c.entity_path().to_string(), c.is_static()));
        }
    }
    let first_frame = order
        .iter()
        .position(|(p, st)| !st && p == "/world/vehicle")
        .expect("a pose");
    let scene: Vec<&str> = ["/world/vehicle/body", "/world/vehicle/cabin", "/world/road"]
        .into_iter()
        .chain(cabin::mirror::series::SERIES.iter().map(|s| s.path))
        .collect();
    for p in scene {
        let at = order
            .iter()
            .position(|(q, st)| *st && q == p)
            .unwrap_or_else(|| panic!("{p}: no static chunk"));
        assert!(
            at < first_frame,
            "{p}: static chunk {at} of {} after the first frame's {first_frame}",
            order.len()
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// The blueprint's chunks of a recording, by entity path.
fn blueprint_chunks(path: &Path) -> BTreeMap<String, Vec<Chunk>> {
    let file = BufReader::new(fs::File::open(path).unwrap());
    let mut out: BTreeMap<String, Vec<Chunk>> = BTreeMap::new();
    for msg in DecoderApp::decode_lazy(file) {
        if let LogMsg::ArrowMsg(store, arrow) = msg.expect("a valid .rrd")
            && store.is_blueprint()
        {
            let c = Chunk::from_arrow_msg(&arrow).unwrap();
            out.entry(c.entity_path().to_string()).or_default().push(c);
        }
    }
    out
}

/// A file opened after the run shows the whole run in every plot, not the viewer's 60 s
/// around the time cursor (its default for more than 60 s of data): each time-series view's
/// time axis is set to everything.
#[test]
fn a_saved_recordings_plots_show_the_whole_run() {
    use rerun::blueprint::components::{TimeRange, ViewClass};
    use rerun::datatypes::TimeRangeBoundary;
    let d = tmp("window");
    // US06: 600 s, ten times the viewer's default window.
    let o = cabin(
        &d,
        &["play", "--cycle", "us06", "--rerun", "save=us06.rrd", "-q"],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let bp = blueprint_chunks(&d.join("us06.rrd"));
    let class_of = |cs: &[Chunk]| -> Option<String> {
        cs.iter().find_map(|c| {
            let v = c
                .component_batch::<ViewClass>("ViewBlueprint:class_identifier".into(), 0)?
                .ok()?;
            v.first().map(|x| x.0.as_str().to_string())
        })
    };
    let plots: Vec<&String> = bp
        .iter()
        .filter(|(_, cs)| class_of(cs).as_deref() == Some("TimeSeries"))
        .map(|(p, _)| p)
        .collect();
    assert!(plots.len() >= 9, "{:?}", bp.keys().collect::<Vec<_>>());
    for p in plots {
        let axis = bp
            .get(&format!("{p}/TimeAxis"))
            .unwrap_or_else(|| panic!("{p}: no time axis"));
        let range: Vec<TimeRange> = axis
            .iter()
            .find_map(|c| c.component_batch::<TimeRange>("TimeAxis:view_range".into(), 0))
            .expect("a view range")
            .unwrap();
        assert_eq!(range.len(), 1);
        assert_eq!(
            (range[0].0.start, range[0].0.end),
            (TimeRangeBoundary::Infinite, TimeRangeBoundary::Infinite),
            "{p}"
        );
        // A plot of one series hides its legend (the title names it; the legend covered
        // the data's lower left, userpass10 #31); a plot of several keeps it.
        use rerun::components::{Name, Visible};
        let name = bp[p]
            .iter()
            .find_map(|c| c.component_batch::<Name>("ViewBlueprint:display_name".into(), 0))
            .expect("a name")
            .unwrap()[0]
            .to_string();
        let hidden = bp.get(&format!("{p}/PlotLegend")).is_some_and(|cs| {
            cs.iter().any(|c| {
                c.component_batch::<Visible>("PlotLegend:visible".into(), 0)
                    .and_then(|v| v.ok())
                    .is_some_and(|v| v.first().is_some_and(|x| !x.0.0))
            })
        });
        let single = [
            "Humidity (kg/kg)",
            "CO₂ (ppm)",
            "Outside h (W/m²K)",
            "Speed (m/s)",
        ];
        assert_eq!(hidden, single.contains(&name.as_str()), "{name}");
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// On a straight road the road view looks across the road, the whole road in its width, so
/// the trail's length is the car's progress (issue 24 item 9; the viewer's own fit looked
/// along the road's diagonal, where it was a few pixels): the eye stands 0.55 road lengths
/// from the road's middle, 25° up, on the right of the direction of travel (south for the
/// default heading, east). The road's length is the distance the summary reports. On the lap
/// (a track) the viewer's fit of the whole track stays.
#[test]
fn a_straight_roads_view_is_framed_across_the_road() {
    use rerun::components::Position3D;
    let d = tmp("eye");
    let o = cabin(
        &d,
        &[
            "play",
            "--cycle",
            "us06",
            "--rerun",
            "save=us06.rrd",
            "--summary",
            "s.json",
            "-q",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(d.join("s.json")).unwrap()).unwrap();
    let length_m = summary["distance_m"].as_f64().unwrap();
    assert!(length_m > 12_000.0, "US06 is 12.9 km: {length_m}");
    let bp = blueprint_chunks(&d.join("us06.rrd"));
    let eyes: Vec<&Vec<Chunk>> = bp
        .iter()
        .filter(|(p, _)| p.ends_with("/EyeControls3D"))
        .map(|(_, cs)| cs)
        .collect();
    assert_eq!(eyes.len(), 1, "{:?}", bp.keys().collect::<Vec<_>>());
    let point = |name: &'static str| -> [f64; 3] {
        let v: Vec<Position3D> = eyes[0]
            .iter()
            .find_map(|c| c.component_batch::<Position3D>(name.into(), 0))
            .unwrap_or_else(|| panic!("no {name}"))
            .unwrap();
        let p = v[0].0.0;
        [p[0] as f64, p[1] as f64, p[2] as f64]
    };
    let (eye, target) = (
        point("EyeControls3D:position"),
        point("EyeControls3D:look_target"),
    );
    let tol = 0.005 * length_m;
    let dist = 0.55 * length_m;
    let (sin, cos) = 25f64.to_radians().sin_cos();
    for (got, want) in [
        (target, [length_m / 2.0, 0.0, 0.0]),
        (eye, [length_m / 2.0, -dist * cos, dist * sin]),
    ] {
        for k in 0..3 {
            assert!((got[k] - want[k]).abs() < tol, "{got:?} against {want:?}");
        }
    }

    let o = cabin(
        &d,
        &["play", "--cycle", "lap", "--rerun", "save=lap.rrd", "-q"],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let bp = blueprint_chunks(&d.join("lap.rrd"));
    assert!(!bp.keys().any(|p| p.ends_with("/EyeControls3D")));
    let _ = std::fs::remove_dir_all(&d);
}

/// The component names (`Transform3D:translation`, …) an entity's static and temporal
/// chunks carry.
fn components_of(chunks: &[Chunk]) -> (BTreeSet<String>, BTreeSet<String>) {
    let (mut fixed, mut moving) = (BTreeSet::new(), BTreeSet::new());
    for c in chunks {
        let set = if c.is_static() {
            &mut fixed
        } else {
            &mut moving
        };
        set.extend(c.component_descriptors().map(|d| d.component.to_string()));
    }
    (fixed, moving)
}

/// The Rerun 0.36.3 viewer forgets an entity's static translation once a rotation-only
/// transform is logged later on the same entity (it drew all four tyres at the car's
/// origin). No entity of the recording may hold both; the wheels' translations sit in frames
/// of their own, with their spin on a child, and put each wheel on its axle.
#[test]
fn no_rotating_entity_loses_its_translation() {
    let d = tmp("frames");
    let o = cabin(
        &d,
        &["play", "--cycle", "lap", "--rerun", "save=lap.rrd", "-q"],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rec = chunks(&d.join("lap.rrd"));
    let (tr, q) = ("Transform3D:translation", "Transform3D:quaternion");
    let mut spinning = 0;
    for (path, cs) in &rec {
        let (fixed, moving) = components_of(cs);
        if moving.contains(q) {
            assert!(
                moving.contains(tr) || !fixed.contains(tr),
                "{path}: a static translation and a rotation-only transform over time"
            );
            spinning += 1;
        }
    }
    // The body and the four spins turn.
    assert_eq!(spinning, 5, "{:?}", rec.keys().collect::<Vec<_>>());
    let v = cabin::config::Config::default().model.vehicle;
    let x_front = v.wheelbase_m * (1.0 - v.front_weight_fraction);
    for (wheel, x, y) in [
        ("fl", x_front, v.track_m / 2.0),
        ("rr", x_front - v.wheelbase_m, -v.track_m / 2.0),
    ] {
        let cs = &rec[&format!("/world/vehicle/wheel_{wheel}")];
        let (fixed, moving) = components_of(cs);
        assert!(fixed.contains(tr) && moving.is_empty(), "wheel_{wheel}");
        let t: Vec<f32> = cs
            .iter()
            .filter(|c| c.is_static())
            .flat_map(|c| {
                c.iter_slices::<[f32; 3]>(tr.into())
                    .flat_map(|s| s.iter().flatten().copied())
                    .collect::<Vec<f32>>()
            })
            .collect();
        let want = [x, y, v.wheel_radius_m].map(|a| a as f32);
        assert!(
            t.len() == 3 && (0..3).all(|k| (t[k] - want[k]).abs() < 1e-5),
            "wheel_{wheel} at {t:?}, its axle at {want:?}"
        );
        let (_, spin) = components_of(&rec[&format!("/world/vehicle/wheel_{wheel}/spin")]);
        assert!(spin.contains(q) && !spin.contains(tr), "wheel_{wheel}/spin");
    }
}

/// Nothing listens where the viewer should be: said at once and as such, not as a viewer
/// that is "not keeping up" (a long, fast run used to fill the queue first).
#[test]
fn an_absent_viewer_costs_a_warning_not_the_run() {
    let d = tmp("absent");
    let port = free_port();
    let url = format!("connect=rerun+http://127.0.0.1:{port}/proxy");
    let o = cabin(
        &d,
        &[
            "play", "--cycle", "lap", "--repeat", "200", "--rerun", &url, "--out", "t.csv", "-q",
        ],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains(&format!(
            "no viewer answered at rerun+http://127.0.0.1:{port}/proxy"
        )) && err.contains("refused"),
        "{err}"
    );
    assert!(
        !err.contains("keeping up") && !err.contains("dropped"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(!err.contains("panicked"), "{err}");
    let rows = csv(&d.join("t.csv"));
    // The run went to the end of 200 laps of 112.47 s.
    let last = rows.last().unwrap()["time_s"];
    assert!((last - 200.0 * 112.474).abs() < 1.0, "{last}");
}

/// A recording that cannot be written (a full disk) fails the run, saying so; the trace is
/// still complete and the summary names the error.
#[test]
#[cfg(target_os = "linux")]
fn a_recording_on_a_full_disk_fails_the_run() {
    let d = tmp("rrd-full");
    let o = cabin(
        &d,
        &[
            "play",
            "--cycle",
            "us06",
            "--rerun",
            "save=/dev/full",
            "--out",
            "t.csv",
            "--summary",
            "s.json",
            "-q",
        ],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--rerun save=/dev/full") && err.contains("No space left"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(csv(&d.join("t.csv")).len(), 601);
    let s: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(d.join("s.json")).unwrap()).unwrap();
    assert!(
        s["error"].as_str().unwrap_or("").contains("No space left"),
        "{s}"
    );
}

#[test]
fn a_viewer_killed_mid_run_costs_a_warning_not_the_run() {
    let d = tmp("killed");
    let port = free_port();
    // A second cabin serves a Rerun gRPC proxy: the first streams to it like to a viewer.
    let mut server = command(
        &d,
        &[
            "play",
            "--cycle",
            "udds",
            "--pace",
            "50",
            "-q",
            "--rerun",
            &format!("serve={port}"),
        ],
    )
    .stdout(Stdio::null())
    .stderr(Stdio::null())
    .spawn()
    .unwrap();
    let t0 = Instant::now();
    while TcpStream::connect(("127.0.0.1", port)).is_err() {
        assert!(
            t0.elapsed() < Duration::from_secs(10),
            "the server never bound"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let client = command(
        &d,
        &[
            "play",
            "--cycle",
            "udds",
            "--pace",
            "400",
            "--out",
            "t.csv",
            "-q",
            "--rerun",
            &format!("connect=127.0.0.1:{port}"),
        ],
    )
    .stderr(Stdio::piped())
    .spawn()
    .unwrap();
    // The client under way (its trace has rows) before its viewer goes: a fixed wait could
    // end before it connected on a loaded machine.
    assert!(
        crate::common::wait_for_lines(&d.join("t.csv"), 3),
        "the client wrote no rows"
    );
    server.kill().unwrap();
    server.wait().unwrap();
    let o = client.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("went away"), "{err}");
    let rows = csv(&d.join("t.csv"));
    assert_eq!(rows.len(), 1370, "every row of UDDS (1369 s) at 1 Hz");
}

/// The workbench mirrors too: its header says so, its keys land in the event log at their
/// simulated time, and a restart starts a new recording beside the first.
#[test]
fn the_workbench_logs_its_keys_and_restarts_into_a_new_file() {
    use cabin::config::Config;
    use cabin::mirror::RerunParams;
    use cabin::tui::app::App;
    use cabin::tui::keymap::{Action, Keymap};
    use cabin::tui::theme::Theme;
    use ratatui::Terminal;
    use ratatui::backend::TestBackend;

    let d = tmp("tui");
    let file = d.join("session.rrd");
    let lap = cabin::cycle::load("lap", Path::new("cycles")).unwrap();
    let mut a = App::new(Config::default(), lap, Path::new("cycles")).unwrap();
    a.mirror_to(RerunParams {
        mode: format!("save={}", file.display()),
        ..Default::default()
    })
    .unwrap();
    let keys = Keymap::new(&BTreeMap::new()).unwrap();
    let mut t = Terminal::new(TestBackend::new(100, 30)).unwrap();
    t.draw(|f| cabin::tui::ui::draw(f, &a, &keys, &Theme::PLAIN))
        .unwrap();
    let top: String = (0..100)
        .map(|x| t.backend().buffer()[(x, 0)].symbol().to_string())
        .collect();
    assert!(top.contains("◆ rerun"), "{top}");
    for _ in 0..50 {
        a.step_once();
    }
    a.handle(Action::ToggleAc);
    for _ in 0..50 {
        a.step_once();
    }
    a.handle(Action::Restart);
    a.step_once();
    a.close().unwrap();

    let rec = chunks(&file);
    let mut texts = Vec::new();
    for c in &rec["/events"] {
        for s in c.iter_slices::<String>("TextLog:text".into()) {
            texts.extend(s.iter().map(|t| t.to_string()));
        }
    }
    assert!(
        texts.iter().any(|t| t == "hvac.ac = false (workbench)"),
        "{texts:?}"
    );
    assert!(texts.iter().any(|t| t == "cycle lap start"), "{texts:?}");
    let second = d.join("session-2.rrd");
    assert!(chunks(&second).contains_key("/thermal/cabin_temp_c"));
}
