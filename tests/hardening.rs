//! Issue 23 ("Hardening, round 2"): each item's failing input, given to the real binary.
//! Every one ends with a one-line message naming the file and line (exit 2), or runs to a
//! finite end; none panics or aborts.

use crate::common::{cabin, fails_with, no_panic, stderr, tmp};
use std::fmt::Write;
use std::fs;
use std::time::{Duration, Instant};

/// Item 5: a heater capacity time constant the fixed step cannot follow panicked
/// (heat_source.rs:176, exit 101); it is refused by name, and the fastest one taken runs
/// finite at the longest step.
#[test]
fn a_heater_time_constant_the_step_cannot_follow_is_refused() {
    let d = tmp("ptc-tau");
    let base = [
        "play",
        "--cycle",
        "udds",
        "-q",
        "--set",
        "ambient.t_c=-10",
        "--set",
        "vehicle.powertrain=ev",
        "--set",
        "control.mode=auto",
    ];
    let with = |extra: &[&str]| {
        let mut a: Vec<&str> = base.to_vec();
        a.extend_from_slice(extra);
        cabin(&d, &a)
    };
    let o = with(&["--set", "ev.ptc_tau_s=0.01"]);
    fails_with(&o, &["ev.ptc_tau_s = 0.01", "allowed 2 to 3600", "step"]);
    let o = with(&[
        "--set",
        "ev.ptc_tau_s=2",
        "--set",
        "sim.dt_s=1",
        "--summary",
        "s.json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(d.join("s.json")).unwrap()).unwrap();
    let t = s["t_cabin_final_c"].as_f64().unwrap();
    // Warmed from −10 °C toward the auto set point.
    assert!(t > 15.0 && t < 30.0, "{t}");
}

fn gpx(points: &str) -> String {
    format!(
        "<?xml version=\"1.0\"?>\n<gpx version=\"1.1\">\n<trk><trkseg>\n{points}</trkseg></trk>\n</gpx>\n"
    )
}

fn pt(lat: f64, time: &str) -> String {
    format!("<trkpt lat=\"{lat}\" lon=\"13\"><ele>10</ele><time>{time}</time></trkpt>\n")
}

/// Item 1: routes that aborted the process or ran to NaN with exit 0 are refused at their
/// line; one in `cycles/` is listed as an error and the listing goes on.
#[test]
fn bad_routes_are_refused_at_their_line() {
    let d = tmp("gpx-bad");
    let t0 = "2020-01-01T00:00:00Z";
    let files = [
        (
            "far.gpx",
            gpx(&format!(
                "{}{}",
                pt(45.0, t0),
                pt(45.001, "2140-01-01T00:00:00Z")
            )),
            "far.gpx: line 5: <time> is 43829.0 days after the first point's (line 4)",
        ),
        (
            "y9999.gpx",
            gpx(&format!(
                "{}{}",
                pt(45.0, t0),
                pt(45.001, "9999-12-31T23:59:59Z")
            )),
            "y9999.gpx: line 5: <time> is",
        ),
        (
            "jump.gpx",
            gpx(&format!(
                "{}{}",
                pt(40.0, t0),
                pt(49.0, "2020-01-01T00:00:01Z")
            )),
            "jump.gpx: line 5: this point is",
        ),
        (
            "feb31.gpx",
            gpx(&format!(
                "{}{}",
                pt(45.0, t0),
                pt(45.001, "2020-02-31T00:00:00Z")
            )),
            "feb31.gpx: line 5: <time> `2020-02-31T00:00:00Z` has no day 31",
        ),
        (
            "deep.gpx",
            gpx(&format!(
                "<trkpt lat=\"45\" lon=\"13\">{}</trkpt>\n",
                "<e>".repeat(20_000)
            )),
            "deep.gpx: line 4: not well-formed XML: elements nested more than 256 deep",
        ),
    ];
    let cycles = d.join("cycles");
    fs::create_dir_all(&cycles).unwrap();
    for (name, text, want) in &files {
        fs::write(d.join(name), text).unwrap();
        fs::write(cycles.join(name), text).unwrap();
        let o = cabin(&d, &["play", "--cycle", name, "-q"]);
        fails_with(&o, &[want]);
        assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
    }
    // The listing names each bad file and still lists the shipped cycles.
    let o = cabin(&d, &["cycles"]);
    no_panic(&o);
    let all = format!("{}{}", String::from_utf8_lossy(&o.stdout), stderr(&o));
    assert!(all.contains("udds"), "{all}");
    for (name, ..) in &files {
        assert!(all.contains(name), "{name} not in: {all}");
    }
    // A file in ISO-8859-1 that says so drives.
    let latin1: Vec<u8> = format!(
        "<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>\n<gpx><trk><name>Z\u{fc}rich</name><trkseg>\n{}{}</trkseg></trk></gpx>\n",
        pt(45.0, t0),
        pt(45.001, "2020-01-01T00:00:20Z")
    )
    .chars()
    .map(|c| c as u8)
    .collect();
    fs::write(d.join("latin1.gpx"), latin1).unwrap();
    let o = cabin(
        &d,
        &["play", "--cycle", "latin1.gpx", "-q", "--summary", "s.json"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
}

/// Item 1: a route of a million timed points (11.6 days at 1 Hz, 111 MB) is read in
/// seconds; the old reader was quadratic in the points (a 2 M-point file took over 10 min).
#[test]
fn a_million_point_route_reads_in_seconds() {
    let d = tmp("gpx-big");
    let n = 1_000_000;
    let mut pts = String::with_capacity(n * 110);
    for k in 0..n {
        let (day, s) = (1 + k / 86_400, k % 86_400);
        let _ = writeln!(
            pts,
            "<trkpt lat=\"{:.7}\" lon=\"13\"><ele>10</ele><time>2020-01-{day:02}T{:02}:{:02}:{:02}Z</time></trkpt>",
            45.0 + (k % 2000) as f64 * 1e-4 * if (k / 2000) % 2 == 0 { 1.0 } else { -1.0 }
                + if (k / 2000) % 2 == 0 { 0.0 } else { 0.2 },
            s / 3600,
            (s / 60) % 60,
            s % 60
        );
    }
    fs::create_dir_all(d.join("cycles")).unwrap();
    fs::write(d.join("cycles/big.gpx"), gpx(&pts)).unwrap();
    drop(pts);
    let start = Instant::now();
    let o = cabin(&d, &["cycles", "--json"]);
    let took = start.elapsed();
    assert!(o.status.success(), "{}", stderr(&o));
    let listing = String::from_utf8_lossy(&o.stdout);
    assert!(listing.contains("big.gpx"), "{listing}");
    assert!(took < Duration::from_secs(60), "{took:?}");
    let _ = fs::remove_dir_all(&d);
}

/// The shipped EPW with `f(field index, value) -> new value` applied to every record.
fn epw_with(edit: impl Fn(usize, &str) -> String) -> String {
    let t = fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/cycles/weather/USA_IL_Chicago-OHare.Intl.AP.725300_TMY3.epw"
    ))
    .unwrap();
    t.lines()
        .enumerate()
        .map(|(i, l)| {
            if i < 8 {
                return l.to_string();
            }
            l.split(',')
                .enumerate()
                .map(|(k, v)| edit(k, v))
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Item 2: weather that ran to NaN with exit 0 is refused with the reason, records with a
/// field too many or too few are refused at their line, and an endless input is read no
/// further than the size limit.
#[test]
fn weather_at_its_edges_is_refused_with_the_reason() {
    let d = tmp("weather-edges");
    let hot = epw_with(|k, v| match k {
        6 => "70".into(),
        9 => "31000".into(),
        _ => v.into(),
    });
    fs::write(d.join("hot.epw"), hot).unwrap();
    let sun = epw_with(|k, v| if k == 13 { "9998".into() } else { v.into() });
    fs::write(d.join("sun.epw"), sun).unwrap();
    let wide = epw_with(|k, v| if k == 34 { format!("{v},0") } else { v.into() });
    fs::write(d.join("wide.epw"), wide).unwrap();
    for (file, want) in [
        (
            "hot.epw",
            "hot.epw: line 9: field `Dry Bulb Temperature`: 70 is out of range (allowed -70 to 60): the highest",
        ),
        (
            "sun.epw",
            "sun.epw: line 9: field `Global Horizontal Radiation`: 9998 is out of range (allowed 0 to 1500)",
        ),
        (
            "wide.epw",
            "wide.epw: line 9: a record has 35 fields, found 36",
        ),
        (
            "/dev/zero",
            "/dev/zero: larger than the 64 MB an input of this kind may be",
        ),
    ] {
        let o = cabin(&d, &["play", "--cycle", "udds", "-q", "--weather", file]);
        fails_with(&o, &[want]);
        assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
    }
}

/// Item 6: no command writes over one of its inputs — the cycle, the weather, the route's
/// track, a config or a script — whichever output names it; each is refused before anything
/// is written, and the input keeps its bytes.
#[test]
fn no_output_replaces_an_input() {
    let d = tmp("inputs");
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    fs::copy(
        root.join("cycles/weather/USA_IL_Chicago-OHare.Intl.AP.725300_TMY3.epw"),
        d.join("w.epw"),
    )
    .unwrap();
    fs::copy(root.join("cycles/lap.toml"), d.join("track.toml")).unwrap();
    fs::write(d.join("c.csv"), "time_s,speed_mps\n0,0\n10,5\n20,0\n").unwrap();
    fs::write(d.join("s.toml"), "[[at]]\ntime_s = 5\nhvac.recirc = true\n").unwrap();
    fs::write(d.join("cfg.toml"), "[weather]\nfile = \"w.epw\"\n").unwrap();
    fs::create_dir_all(d.join("cmp")).unwrap();
    fs::write(d.join("cmp/A.csv"), "time_s,speed_mps\n0,0\n10,5\n20,0\n").unwrap();
    fs::write(d.join("cmp/co2.svg"), "# a config named like a figure\n").unwrap();
    let before: Vec<(String, Vec<u8>)> = [
        "w.epw",
        "track.toml",
        "c.csv",
        "s.toml",
        "cfg.toml",
        "cmp/A.csv",
        "cmp/co2.svg",
    ]
    .iter()
    .map(|f| (f.to_string(), fs::read(d.join(f)).unwrap()))
    .collect();
    let track = [
        "--set",
        "route.kind=track",
        "--set",
        "route.track=track.toml",
    ];
    let mut cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec![
                "play",
                "--cycle",
                "c.csv",
                "--weather",
                "w.epw",
                "--out",
                "w.epw",
            ],
            "is the --weather file",
        ),
        (
            vec![
                "play",
                "--cycle",
                "c.csv",
                "--weather",
                "w.epw",
                "--summary",
                "./w.epw",
            ],
            "is the --weather file",
        ),
        (
            vec![
                "play",
                "--cycle",
                "c.csv",
                "--weather",
                "w.epw",
                "--rerun",
                "save=w.epw",
            ],
            "is the --weather file",
        ),
        (
            vec![
                "play", "--cycle", "c.csv", "--config", "cfg.toml", "--out", "w.epw",
            ],
            "is the --weather file",
        ),
        (
            vec![
                "play",
                "--cycle",
                "c.csv",
                "--config",
                "cfg.toml",
                "--summary",
                "cfg.toml",
            ],
            "is the --config file",
        ),
        (
            vec![
                "play", "--cycle", "c.csv", "--script", "s.toml", "--out", "s.toml",
            ],
            "is the --script file",
        ),
        (
            vec!["play", "--cycle", "udds+c.csv", "--out", "c.csv"],
            "is the --cycle file",
        ),
        (
            vec![
                "compare",
                "--cycle",
                "c.csv",
                "--a",
                "",
                "--b",
                "",
                "--config",
                "cmp/co2.svg",
                "--out",
                "cmp",
            ],
            "is the --config file",
        ),
        (
            vec![
                "compare",
                "--cycle",
                "cmp/A.csv",
                "--a",
                "",
                "--b",
                "",
                "--out",
                "cmp",
            ],
            "is the --cycle file",
        ),
        (
            vec!["sweep", "--cycle", "udds+c.csv", "--out", "c.csv", "-q"],
            "is the --cycle file",
        ),
        (
            vec![
                "sweep",
                "--cycle",
                "udds",
                "--weather",
                "w.epw",
                "--out",
                "w.epw",
                "-q",
            ],
            "is the --weather file",
        ),
        (
            vec![
                "procedure",
                "sc03",
                "--config",
                "cfg.toml",
                "--json",
                "w.epw",
            ],
            "is the --weather file",
        ),
    ];
    let mut with_track = vec!["play", "--cycle", "c.csv", "--out", "track.toml"];
    with_track.extend_from_slice(&track);
    cases.push((with_track, "is the route.track file"));
    // A file named as the weather in a compare variant, written as that variant's trace.
    fs::copy(d.join("w.epw"), d.join("cmp/B.csv")).unwrap();
    cases.push((
        vec![
            "compare",
            "--cycle",
            "c.csv",
            "--a",
            "",
            "--b",
            "weather.file=cmp/B.csv",
            "--out",
            "cmp",
        ],
        "is the --weather file",
    ));
    for (args, want) in &cases {
        let o = cabin(&d, args);
        fails_with(&o, &[want, "refusing to overwrite an input"]);
        for (f, bytes) in &before {
            assert_eq!(&fs::read(d.join(f)).unwrap(), bytes, "{args:?} changed {f}");
        }
    }
    assert!(!d.join("cmp/summary.json").exists() && !d.join("summary.json").exists());
}

/// Item 8: a variant's name cannot forge markup in report.html or the figures: every user
/// string is escaped in content and attributes, and a figure's file name is a URL.
#[test]
fn names_cannot_forge_the_report() {
    let d = tmp("forge");
    fs::write(d.join("c.csv"), "time_s,speed_mps\n0,0\n10,5\n20,0\n").unwrap();
    let evil = "x\" onerror=\"alert(1)";
    let o = cabin(
        &d,
        &[
            "compare",
            "--cycle",
            "c.csv",
            "--a",
            "",
            "--b",
            "",
            "--variant",
            &format!("{evil}:hvac.ac=false"),
            "--out",
            "out",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let html = fs::read_to_string(d.join("out/report.html")).unwrap();
    // No attribute may follow a quote that a name closed, and no tag a name opened.
    assert!(!html.contains("\" onerror="), "{html}");
    assert!(html.contains("x&quot; onerror=&quot;alert(1)"), "{html}");
    // The figure is named by its URL, percent-encoded (RFC 3986): `"` %22, space %20, `=` %3D.
    assert!(
        html.contains("src=\"loads_x%22%20onerror%3D%22alert%281%29.svg\""),
        "{html}"
    );
    assert!(d.join(format!("out/loads_{evil}.svg")).is_file());
    for f in fs::read_dir(d.join("out")).unwrap() {
        let p = f.unwrap().path();
        if p.extension().is_some_and(|e| e == "svg") {
            let svg = fs::read_to_string(&p).unwrap();
            assert!(!svg.contains("\" onerror="), "{}", p.display());
        }
    }
}

/// Item 8: a cycle file whose name opens with a quote and holds a line end (`"q⏎x.csv`) is
/// one quoted field in the sweep's CSV, written as RFC 4180 §2 rules 6–7 say (`"""q⏎x.csv"`:
/// enclosed in quotes, its quote doubled), and the sweep still resumes its own file (a run
/// cut mid-row is redone, the whole one kept) and merges it.
#[test]
fn names_cannot_forge_the_sweep_csv() {
    let d = tmp("forge-csv");
    let name = "\"q\nx.csv";
    fs::write(d.join(name), "time_s,speed_mps\n0,0\n10,5\n20,0\n").unwrap();
    let args = [
        "sweep",
        "--cycle",
        name,
        "--grid",
        "hvac.ac=true,false",
        "--jobs",
        "1",
        "--out",
        "s.csv",
        "-q",
    ];
    let o = cabin(&d, &args);
    assert!(o.status.success(), "{}", stderr(&o));
    let full = fs::read_to_string(d.join("s.csv")).unwrap();
    let quoted = "\"\"\"q\nx.csv\"";
    assert!(full.contains(&format!("\n1,{quoted},,true,")), "{full}");
    assert!(full.contains(&format!("\n2,{quoted},,false,")), "{full}");
    // Killed while writing run 2's row: the row is cut after its quoted line end.
    let cut = full.find("\n2,").unwrap() + 8;
    fs::write(d.join("s.csv"), &full[..cut]).unwrap();
    let o = cabin(&d, &args);
    assert!(o.status.success(), "{}", stderr(&o));
    let resumed = fs::read_to_string(d.join("s.csv")).unwrap();
    assert!(resumed.ends_with('\n'));
    // Run 1 kept (its bytes as written), run 2 redone once: same rows but wall_s.
    assert_eq!(resumed[..cut - 8], full[..cut - 8]);
    assert_eq!(resumed.matches(&format!("\n2,{quoted},,false,")).count(), 1);
    assert_eq!(resumed.lines().count(), full.lines().count());
    let o = cabin(&d, &["sweep", "merge", "s.csv", "--out", "m.csv"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("merged 2 runs"), "{}", stderr(&o));
}

/// Item 8: `rerun.mode = "save=../x.rrd"` in a config cannot write outside the output
/// folder: play, compare, sweep and the workbench refuse it by name before writing anything
/// (the workbench before it asks for a terminal).
#[test]
fn a_config_recording_cannot_leave_the_output_folder() {
    let d = tmp("rerun-escape");
    fs::create_dir_all(d.join("in")).unwrap();
    fs::write(d.join("in/c.toml"), "[rerun]\nmode = \"save=../x.rrd\"\n").unwrap();
    let cases: [&[&str]; 6] = [
        &["play", "--cycle", "udds", "--config", "c.toml", "-q"],
        &[
            "play",
            "--cycle",
            "udds",
            "--set",
            "rerun.mode=\"save=/tmp/x.rrd\"",
            "-q",
        ],
        &[
            "compare", "--cycle", "udds", "--config", "c.toml", "--a", "", "--b", "", "--out",
            "cmp",
        ],
        &[
            "sweep",
            "--cycle",
            "udds",
            "--config",
            "c.toml",
            "--grid",
            "hvac.ac=true,false",
            "--out",
            "s.csv",
            "-q",
        ],
        &["tui", "--cycle", "udds", "--config", "c.toml"],
        &["tui", "--config", "c.toml", "--out", "t.csv"],
    ];
    for args in cases {
        let o = cabin(&d.join("in"), args);
        fails_with(&o, &["rerun.mode = \"save=", "output folder", "no `..`"]);
        assert_eq!(fs::read_dir(d.join("in")).unwrap().count(), 1, "{args:?}");
    }
    assert!(!d.join("x.rrd").exists());
}

/// `args` run with standard output closed (`cabin … >&-`): its status and standard error.
fn with_stdout_closed(dir: &std::path::Path, args: &[&str]) -> (Option<i32>, String) {
    let o = std::process::Command::new("sh")
        .current_dir(dir)
        .arg("-c")
        .arg("exec \"$0\" \"$@\" >&-")
        .arg(env!("CARGO_BIN_EXE_cabin"))
        .args(args)
        .output()
        .unwrap();
    (o.status.code(), stderr(&o))
}

/// Item 7: with standard output closed (`>&-`) a command that prints reports a write error
/// and exits nonzero, as GNU tools do (`ls >&-`: "write error: Bad file descriptor"); before,
/// it exited 0 having printed nothing. A file cabin opens never takes the closed stream's
/// place: the trace gets the trace, not the table. `>/dev/null` is no error.
#[test]
#[cfg(target_os = "linux")]
fn a_closed_stdout_is_a_write_error() {
    let d = tmp("stdout-closed");
    for args in [
        &["keys"][..],
        &["cycles"],
        &["--version"],
        &["play", "--cycle", "us06", "--out", "t.csv"],
        &["sweep", "--cycle", "us06", "-q"],
    ] {
        let (code, err) = with_stdout_closed(&d, args);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(
            err.contains("write error: standard output: Bad file descriptor"),
            "{args:?}: {err}"
        );
        assert!(!err.contains("panicked"), "{err}");
    }
    let t = fs::read_to_string(d.join("t.csv")).unwrap();
    assert!(t.starts_with("time_s,"), "{}", &t[..t.len().min(200)]);
    // US06 at 1 Hz: 601 rows and the header, nothing else.
    assert_eq!(t.lines().count(), 602);
    // Nothing to print: nothing to fail.
    let (code, err) = with_stdout_closed(&d, &["play", "--cycle", "us06", "-q"]);
    assert_eq!(code, Some(0), "{err}");
    let o = crate::common::command(&d, &["keys"])
        .stdout(fs::File::create("/dev/null").unwrap())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
}

/// A tmpfs of `kb` KiB mounted at a fresh directory for the test's life (root only: `None`
/// elsewhere, and the caller says so).
struct SmallDisk(std::path::PathBuf);

impl SmallDisk {
    fn mount(name: &str, kb: usize) -> Option<SmallDisk> {
        let d = tmp(name).join("disk");
        fs::create_dir_all(&d).unwrap();
        let ok = std::process::Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={kb}k"), "tmpfs"])
            .arg(&d)
            .stderr(std::process::Stdio::null())
            .status()
            .is_ok_and(|s| s.success());
        ok.then_some(SmallDisk(d))
    }

    /// Fill what is left with one file.
    fn fill(&self) {
        use std::io::Write;
        let mut f = fs::File::create(self.0.join("filler")).unwrap();
        let block = [0u8; 4096];
        while f.write_all(&block).is_ok() {}
    }
}

impl Drop for SmallDisk {
    fn drop(&mut self) {
        let _ = std::process::Command::new("umount").arg(&self.0).status();
    }
}

/// Item 7: after ENOSPC no output is left half-written: compare's figures are each whole or
/// absent (no truncated PNG), a merge keeps the previous merged file (no 0-byte file), a
/// Parquet conversion leaves no `x.parquet.tmp`; each failure says "No space left" and exits
/// 2. Needs a small tmpfs, so root (as CI runs); elsewhere it says it did not run.
#[test]
#[cfg(target_os = "linux")]
fn a_full_disk_leaves_nothing_half_written() {
    let Some(disk) = SmallDisk::mount("enospc", 192) else {
        eprintln!("a_full_disk_leaves_nothing_half_written: not run (mounting a tmpfs needs root)");
        return;
    };
    let d = disk.0.parent().unwrap().to_path_buf();
    fs::write(d.join("c.csv"), "time_s,speed_mps\n0,0\n10,5\n20,0\n").unwrap();
    let no_tmp = |dir: &std::path::Path| {
        for e in fs::read_dir(dir).unwrap() {
            let n = e.unwrap().file_name().to_string_lossy().into_owned();
            assert!(!n.ends_with(".tmp"), "{n} left in {}", dir.display());
        }
    };
    // compare: the traces fit, the figures do not all.
    let o = cabin(
        &d,
        &[
            "compare",
            "--cycle",
            "c.csv",
            "--a",
            "",
            "--b",
            "hvac.ac=false",
            "--out",
            "disk/cmp",
        ],
    );
    fails_with(&o, &["No space left"]);
    let cmp = disk.0.join("cmp");
    no_tmp(&cmp);
    for e in fs::read_dir(&cmp).unwrap() {
        let p = e.unwrap().path();
        let b = fs::read(&p).unwrap();
        match p.extension().and_then(|e| e.to_str()) {
            // A PNG ends with its IEND chunk (PNG spec §11.2.5): type and its fixed CRC.
            Some("png") => assert!(b.ends_with(b"IEND\xaeB`\x82"), "{} cut", p.display()),
            Some("svg") => assert!(b.ends_with(b"</svg>\n"), "{} cut", p.display()),
            Some("json") => {
                serde_json::from_slice::<serde_json::Value>(&b).unwrap();
            }
            _ => {}
        }
    }
    fs::remove_dir_all(&cmp).unwrap();
    // merge: the previous merged file is kept whole.
    let o = cabin(
        &d,
        &["sweep", "--cycle", "c.csv", "--out", "disk/s.csv", "-q"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = cabin(&d, &["sweep", "merge", "disk/s.csv", "--out", "disk/m.csv"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let merged = fs::read(disk.0.join("m.csv")).unwrap();
    disk.fill();
    let o = cabin(&d, &["sweep", "merge", "disk/s.csv", "--out", "disk/m.csv"]);
    fails_with(
        &o,
        &["disk/m.csv", "No space left", "the file is as it was"],
    );
    assert_eq!(fs::read(disk.0.join("m.csv")).unwrap(), merged);
    no_tmp(&disk.0);
    #[cfg(feature = "parquet")]
    {
        // The journal is whole (resumed: nothing to run), its Parquet file does not fit.
        fs::remove_file(disk.0.join("filler")).unwrap();
        let o = cabin(
            &d,
            &["sweep", "--cycle", "c.csv", "--out", "disk/x.parquet", "-q"],
        );
        assert!(o.status.success(), "{}", stderr(&o));
        fs::remove_file(disk.0.join("x.parquet")).unwrap();
        disk.fill();
        let o = cabin(
            &d,
            &["sweep", "--cycle", "c.csv", "--out", "disk/x.parquet", "-q"],
        );
        fails_with(&o, &["x.parquet", "No space left"]);
        assert!(!disk.0.join("x.parquet").exists());
        no_tmp(&disk.0);
    }
}

/// Item 2 / 11: cabin air pushed past its boiling point by extreme weather (55 °C outside,
/// saturated, at the lowest pressure allowed, 50 kPa, where water boils at 81.3 °C — Wagner &
/// Pruss, IAPWS-95 — with the cabin started at 90 °C) ran to NaN with exit 0. The start above
/// the boiling point is a joint constraint of `cabin.t_init_c` and `ambient.p_pa` (item 3),
/// refused before the run: exit 2, the message names the key set and what to change, and
/// nothing is written.
#[test]
fn boiling_cabin_air_is_refused_before_the_run() {
    let d = tmp("boil");
    let o = cabin(
        &d,
        &[
            "play",
            "--cycle",
            "udds",
            "-q",
            "--set",
            "ambient.t_c=55",
            "--set",
            "ambient.rh=1",
            "--set",
            "ambient.p_pa=50000",
            "--set",
            "cabin.t_init_c=90",
            "--summary",
            "s.json",
            "--out",
            "t.csv",
        ],
    );
    fails_with(
        &o,
        &[
            "--set cabin.t_init_c=90: cabin.t_init_c = 90: water boils at 81.3 °C",
            "set cabin.t_init_c below 81.3",
        ],
    );
    assert!(!d.join("s.json").exists() && !d.join("t.csv").exists());
}

/// userpass12 #1: `play --rate 1e17` without a trace never ended (the row clock counted 1e17
/// rows a simulated second) and a signal then left a 0-byte summary. Without a trace the rate
/// is at most a row a step: the run ends, with the summary of the default rate.
#[test]
fn a_huge_rate_without_a_trace_ends_with_the_same_summary() {
    let d = tmp("huge-rate");
    let summary = |rate: &str, name: &str| {
        let o = cabin(
            &d,
            &[
                "play",
                "-q",
                "--cycle",
                "us06",
                "--rate",
                rate,
                "--summary",
                name,
            ],
        );
        no_panic(&o);
        assert!(o.status.success(), "{}", stderr(&o));
        let s = fs::read_to_string(d.join(name)).unwrap();
        // The wall time is the only field that may differ.
        s.lines()
            .filter(|l| !l.contains("\"wall_s\""))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(summary("1e17", "a.json"), summary("1", "b.json"));
    let _ = fs::remove_dir_all(&d);
}

/// userpass12 #6: values the EPW dictionary reads as missing (at or above a field's missing
/// code, or empty) were filled without a word; the run now says which field and how many
/// hours. The shipped file, complete, says nothing.
#[test]
fn filled_weather_hours_are_said() {
    let d = tmp("weather-filled");
    let run = |file: &str| {
        let o = cabin(
            &d,
            &[
                "play",
                "--cycle",
                "us06",
                "-q",
                "--weather",
                file,
                "--start",
                "06-16T16:30",
            ],
        );
        no_panic(&o);
        assert!(o.status.success(), "{}", stderr(&o));
        stderr(&o)
    };
    let shipped = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/cycles/weather/USA_IL_Chicago-OHare.Intl.AP.725300_TMY3.epw"
    );
    assert!(!run(shipped).contains("warning"), "{}", run(shipped));
    // Three hours' dry bulb at 100 (the code is 99.9), one wind speed empty.
    let text = fs::read_to_string(shipped).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    for (line, field, value) in [
        (4008, 6, "100"),
        (4009, 6, "1e308"),
        (4010, 6, "99.9"),
        (5000, 21, ""),
    ] {
        let mut f: Vec<String> = lines[line].split(',').map(String::from).collect();
        f[field] = value.into();
        lines[line] = f.join(",");
    }
    fs::write(d.join("gaps.epw"), lines.join("\n")).unwrap();
    let e = run("gaps.epw");
    assert!(
        e.contains("weather.file gaps.epw: Dry Bulb Temperature: 3 hours missing"),
        "{e}"
    );
    assert!(e.contains("Wind Speed: 1 hour missing"), "{e}");
    let _ = fs::remove_dir_all(&d);
}

/// userpass12 #8: a message echoes a field's first 40 characters, not a 5 MB one, and a
/// huge number in its exponent form, not 309 digits.
#[test]
fn messages_echo_an_excerpt_of_a_huge_value() {
    let d = tmp("excerpt");
    let long = "1".repeat(100_000);
    fs::write(
        d.join("h.csv"),
        format!("time_s,speed_mps\n0,0\n1,{long}\n"),
    )
    .unwrap();
    let o = cabin(&d, &["play", "-q", "--cycle", "h.csv"]);
    fails_with(&o, &["h.csv: line 3: column `speed_mps`", "…"]);
    assert!(stderr(&o).len() < 300, "{} bytes", stderr(&o).len());
    fs::write(d.join("c.toml"), "[ambient]\nt_c = 1e308\n").unwrap();
    let o = cabin(&d, &["play", "-q", "--cycle", "udds", "--config", "c.toml"]);
    fails_with(&o, &["c.toml: line 2: ambient.t_c = 1e308 is out of range"]);
    let _ = fs::remove_dir_all(&d);
}
