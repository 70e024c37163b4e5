"""`import cabin` against the command line it stands for (issue 25, item 3): the same trace
and summary as `cabin play`, the same rows as `cabin sweep`, errors as ValueError carrying
cabin's message. Run by .ci/fmu_python.sh with CABIN_BIN set to the `cabin` binary."""

import csv
import json
import math
import os
import subprocess
from pathlib import Path

import polars as pl
import pytest

import cabin

REPO = Path(__file__).resolve().parents[2]
BIN = os.environ.get("CABIN_BIN", "")

if not (BIN and Path(BIN).is_file()):
    pytest.fail("set CABIN_BIN to the cabin binary (.ci/fmu_python.sh does)", pytrace=False)


@pytest.fixture(autouse=True)
def in_repo(monkeypatch):
    # The command line and the module both find user cycles in ./cycles.
    monkeypatch.chdir(REPO)


def cli(*args):
    subprocess.run([BIN, *args], check=True, cwd=REPO, stdout=subprocess.DEVNULL)


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def decimals(text):
    return len(text.split(".")[1]) if "." in text else 0


@pytest.mark.parametrize("cycle,sets", [
    ("udds", {}),
    ("us06", {"ambient.t_c": 38, "control.mode": "auto", "vehicle.powertrain": "ev"}),
])
def test_play_equals_the_cli_trace_and_summary(tmp_path, cycle, sets):
    out, summary = tmp_path / "t.csv", tmp_path / "s.json"
    args = ["play", "--cycle", cycle, "--out", str(out), "--summary", str(summary), "--quiet"]
    for k, v in sets.items():
        args += ["--set", f"{k}={v}"]
    cli(*args)
    rows = read_csv(out)
    trace, summ = cabin.play(cycle=cycle, set=sets)
    assert trace.columns == list(rows[0].keys())
    assert trace.height == len(rows)
    # Each number as the CSV prints it: equal to the decimals it shows.
    for name in trace.columns:
        col = trace[name].to_list()
        places = max(decimals(r[name]) for r in rows)
        tol = 0.5 * 10.0 ** -places * (1 + 1e-9)
        for i, r in enumerate(rows):
            assert abs(col[i] - float(r[name])) <= tol, (name, i, col[i], r[name])
    want = json.loads(summary.read_text())
    want.pop("wall_s"), summ.pop("wall_s")
    assert summ == want


def test_sweep_equals_the_cli_rows(tmp_path):
    out = tmp_path / "sweep.csv"
    cli("sweep", "--cycle", "lap", "--grid", "ambient.t_c=20,35",
        "--grid", "vehicle.powertrain=ice,ev", "--out", str(out), "-q", "--jobs", "2")
    rows = read_csv(out)
    df = cabin.sweep(cycle="lap", grid={"ambient.t_c": [20, 35], "vehicle.powertrain": ["ice", "ev"]},
                     jobs=2)
    assert df.height == len(rows) == 4
    shared = [c for c in rows[0] if c in df.columns and c != "wall_s"]
    assert len(shared) > 40, shared
    for r, d in zip(rows, df.iter_rows(named=True)):
        for c in shared:
            text, v = r[c], d[c]
            if text == "" or v is None:
                assert text == "" and v is None, (c, text, v)
            elif isinstance(v, str):
                assert v == text, (c, v, text)
            elif isinstance(v, bool):
                assert str(v).lower() == text, (c, v, text)
            else:
                # The CLI writes 6 significant digits (report::sweep::number).
                assert float(f"{float(v):.5e}") == pytest.approx(float(text), rel=1e-12, abs=1e-300), (c, v, text)


def test_errors_are_value_errors_with_cabins_message():
    with pytest.raises(ValueError, match=r"ambient\.t_c = 90 is out of range \(allowed -40 to 55\)"):
        cabin.play(cycle="udds", set={"ambient.t_c": 90})
    with pytest.raises(ValueError, match="nowhere.toml"):
        cabin.play(cycle="udds", config="nowhere.toml")
    with pytest.raises(ValueError, match="no_such_cycle"):
        cabin.play(cycle="no_such_cycle")
    with pytest.raises(ValueError, match=r"ambient\.t_c = 90"):
        cabin.sweep(cycle="lap", grid={"ambient.t_c": [20, 90]})


def test_keys_have_units_and_ranges():
    k = cabin.keys()
    row = k.filter(k["key"] == "ambient.t_c").row(0, named=True)
    # config.toml's default and the checks' range (physics/cabin.rs: -40 to 55 °C).
    assert row["unit"] == "°C" and row["default"] == "30.0"
    assert (row["min"], row["max"]) == (-40.0, 55.0)
    assert k.height > 100 and k["key"].is_unique().all()


def test_cycles_lists_the_shipped_ones():
    c = cabin.cycles()
    udds = c.filter(c["name"] == "udds").row(0, named=True)
    # EPA's UDDS: 1369 s, 11.99 km (7.45 mi).
    assert udds["duration_s"] == 1369.0
    assert abs(udds["distance_m"] - 11990) < 30


def test_a_grid_value_on_its_own_is_one_value_and_jobs_0_is_refused():
    # {"ambient.t_c": "30"} used to run the string's characters: two runs, at 3 and 0 °C.
    df = cabin.sweep(cycle="lap", grid={"ambient.t_c": "30", "vehicle.powertrain": "ev"})
    assert df.height == 1
    row = df.row(0, named=True)
    assert (row["ambient.t_c"], row["vehicle.powertrain"]) == (30.0, "ev")
    assert row["t_amb_c"] == 30.0
    assert cabin.sweep(cycle="lap", grid={"ambient.t_c": 25}).height == 1
    # jobs=0 used to mean every core (0 is falsy); `cabin sweep --jobs 0` refuses it.
    with pytest.raises(ValueError, match="jobs=0: give at least 1 worker thread"):
        cabin.sweep(cycle="lap", jobs=0)



def test_one_set_string_is_one_key_not_its_characters():
    # set="hvac.ac=false" used to be split into characters ("--set h: expected KEY=VALUE").
    _, off = cabin.play(cycle="lap", set="hvac.ac=false")
    _, listed = cabin.play(cycle="lap", set=["hvac.ac=false"])
    _, both = cabin.play(cycle="lap", set="hvac.ac=false; ambient.t_c=35")
    _, on = cabin.play(cycle="lap")
    assert off["e_compressor_kj"] == listed["e_compressor_kj"] == 0.0
    assert on["e_compressor_kj"] > 0.0
    assert both["t_amb_c"] == 35.0 and both["e_compressor_kj"] == 0.0


def test_counts_that_are_not_whole_are_refused():
    # repeat=2.9 used to run 2 laps; `cabin play --repeat 2.9` refuses it.
    with pytest.raises(ValueError, match=r"repeat=2\.9: give a whole number"):
        cabin.play(cycle="lap", repeat=2.9)
    with pytest.raises(ValueError, match=r"jobs=1\.5: give a whole number of worker"):
        cabin.sweep(cycle="lap", jobs=1.5)
    _, s = cabin.play(cycle="lap", repeat=2.0)
    _, one = cabin.play(cycle="lap")
    assert abs(s["duration_s"] - 2 * one["duration_s"]) < 1e-9


def test_a_key_prefix_that_names_nothing_is_refused_as_the_command_refuses_it():
    # keys("hvca") used to be an empty table; `cabin keys hvca` exits 2 naming the sections.
    with pytest.raises(ValueError, match="no key starts with `hvca`.*ambient"):
        cabin.keys("hvca")
    with pytest.raises(ValueError, match="cabin keys climates"):
        cabin.keys("climates")
    assert cabin.keys("hvac.").height > 10


def test_a_bool_grid_column_is_bool():
    df = cabin.sweep(cycle="lap", grid={"hvac.ac": [True, False]})
    assert df["hvac.ac"].to_list() == [True, False]
    assert df["e_compressor_kj"][0] > 0.0 and df["e_compressor_kj"][1] == 0.0


def test_whole_number_columns_are_integers():
    # The gear and the 0/1 flags came back as floats.
    trace, _ = cabin.play(cycle="lap")
    for c in ("gear", "ac", "pmv_in_iso_range"):
        assert trace[c].dtype == pl.Int64, c
    assert trace["gear"].max() >= 3 and set(trace["ac"].unique().to_list()) <= {0, 1}


def test_numpy_counts_are_whole_numbers():
    np = pytest.importorskip("numpy")
    _, s = cabin.play(cycle="lap", repeat=np.int64(2))
    _, one = cabin.play(cycle="lap")
    assert abs(s["duration_s"] - 2 * one["duration_s"]) < 1e-9
    assert cabin.sweep(cycle="lap", grid={"ambient.t_c": [30]}, jobs=np.int32(1)).height == 1


def test_numpy_scalars_are_the_numbers_they_are():
    # np.float64(35.0) was written as "np.float64(35.0)" and refused, np.bool_(False) as
    # "False" (userpass14 #2).
    np = pytest.importorskip("numpy")
    _, s = cabin.play(cycle="lap", set={"ambient.t_c": np.float64(35.0), "hvac.ac": np.bool_(False)})
    assert s["t_amb_c"] == 35.0 and s["e_compressor_kj"] == 0.0
    df = cabin.sweep(cycle="lap", grid={"ambient.t_c": np.linspace(20, 40, 3),
                                        "hvac.ac": np.array([True, False])})
    assert df["ambient.t_c"].to_list() == [20.0, 20.0, 30.0, 30.0, 40.0, 40.0]
    assert df["hvac.ac"].to_list() == [True, False] * 3
    assert cabin.sweep(cycle="lap", grid={"ambient.t_c": np.float32(25.0)}).height == 1


def test_a_count_too_large_is_a_value_error():
    with pytest.raises(ValueError, match="repeat=100000000000000000000: number too large"):
        cabin.play(cycle="lap", repeat=10**20)


def test_sweep_columns_do_not_depend_on_what_ran():
    # An ICE-only grid had no EV columns and a Null `climate` (userpass14 #9).
    ice = cabin.sweep(cycle="lap", grid={"ambient.t_c": [20, 35]})
    both = cabin.sweep(cycle="lap", grid={"vehicle.powertrain": ["ice", "ev"]})
    for c in ("ev_hvac_kwh", "ev_drive_kwh", "ev_range_penalty_pct"):
        assert c in ice.columns and ice[c].null_count() == 2, c
    assert ice["climate"].dtype == pl.String
    shared = [c for c in both.columns if c != "vehicle.powertrain"]
    assert [c for c in ice.columns if c != "ambient.t_c"] == shared


def test_warnings_go_through_pythons_warnings():
    # They were written to file descriptor 2, past sys.stderr and `warnings` (userpass14 #8).
    with pytest.warns(cabin.CabinWarning, match="control.mode auto does not read hvac.fan_kg_s"):
        cabin.play(cycle="lap", set={"control.mode": "auto", "hvac.fan_kg_s": 0.1})
    with pytest.warns(cabin.CabinWarning, match="hvac.fan_kg_s"):
        cabin.sweep(cycle="lap", set={"control.mode": "auto"}, grid={"hvac.fan_kg_s": [0.05, 0.1]})


def test_keys_lists_only_sections_it_has():
    # The refusal named climates, procedures and tui.keys, which keys() then refused.
    with pytest.raises(ValueError) as e:
        cabin.keys("nope")
    listed = str(e.value).split("(the sections: ")[1].rstrip(")").split(", ")
    assert "hvac" in listed and "climates" not in listed and "tui" not in listed
    for s in listed:
        assert cabin.keys(s).height > 0, s
    with pytest.raises(ValueError, match="not set by value"):
        cabin.keys("procedures")


def test_a_warning_points_at_the_callers_line():
    with pytest.warns(cabin.CabinWarning) as got:
        cabin.play(cycle="lap", set={"control.mode": "auto", "hvac.fan_kg_s": 0.1})
    assert got[0].filename == __file__, got[0].filename


def test_warnings_come_before_an_error():
    # A run that warns and then fails said only the error (review33 #3).
    sealed = {"control.mode": "auto", "hvac.fan_kg_s": 0.1, "hvac.recirc": True,
              "hvac.recirc_fraction": 1, "occupants.count": 9, "occupants.co2_g_s": 1,
              "cabin.volume_m3": 0.5, "ventilation.infiltration_min_kg_s": 0,
              "ventilation.leak_area_m2": 0}
    with pytest.warns(cabin.CabinWarning, match="hvac.fan_kg_s") as got:
        with pytest.raises(ValueError, match="cabin CO₂ at"):
            cabin.play(cycle="park:60", set=sealed)
    assert got[0].filename == __file__, got[0].filename


def test_a_grid_value_given_twice_is_refused_as_the_command_refuses_it():
    # userpass16 #5: three identical runs; `cabin sweep --grid ambient.t_c=20,20.0` refuses.
    with pytest.raises(ValueError, match="the value 20 is given twice"):
        cabin.sweep(cycle="lap", grid={"ambient.t_c": [20, 20.0]})


def test_ctrl_c_stops_a_sweep_at_once():
    # userpass16 #1: the interrupt came only after the whole sweep had run, the GIL held.
    import signal
    import sys
    import time

    child = (
        "import cabin\n"
        "print('started', flush=True)\n"
        "try:\n"
        "    cabin.sweep('udds', grid={'ambient.t_c': list(range(-40, 56)),"
        " 'ambient.rh': [0.2, 0.5, 0.8]}, set={'sim.dt_s': 0.01}, jobs=1)\n"
        "    print('finished')\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted')\n"
    )
    p = subprocess.Popen([sys.executable, "-c", child], stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "started"
    time.sleep(2.0)  # into the sweep's first runs
    p.send_signal(signal.SIGINT)
    sent = time.time()
    out, _ = p.communicate(timeout=300)
    assert out.strip() == "interrupted", out
    # The whole grid (288 runs at dt 0.01 s) takes minutes; a stop is a step of the run.
    assert time.time() - sent < 30.0


def test_a_user_cycle_that_does_not_read_is_a_warning(tmp_path):
    # userpass16 #7: it was dropped from the list without a word; `cabin cycles` warns.
    (tmp_path / "typo.csv").write_text("time_s,speed_mps\n0,0\n1,abc\n")
    with pytest.warns(cabin.CabinWarning, match="typo.csv"):
        df = cabin.cycles(tmp_path)
    assert "typo" not in df["name"].to_list()
    assert "udds" in df["name"].to_list()


def test_arguments_are_read_as_what_they_are():
    # userpass16 #10: each of these was misread (bytes iterated as ints, an array as text).
    import numpy as np

    with pytest.raises(TypeError, match="not None"):
        cabin.play(None)
    _, a = cabin.play("lap", set=b"ambient.t_c=35")
    assert a["t_amb_c"] == 35.0
    _, b = cabin.play(b"lap", set={"vehicle.gear_ratios": np.array([4.0, 2.0, 1.0]),
                                   "vehicle.upshift_kmh": (20, 40)})
    _, c = cabin.play("lap", set="vehicle.gear_ratios=[4,2,1];vehicle.upshift_kmh=[20,40]")
    assert b["fuel_traction_l"] == c["fuel_traction_l"]
    assert cabin.sweep(cycle="lap", grid={"ambient.t_c": np.array(25.0)}).height == 1
    with pytest.raises(TypeError, match="grid: give a dict"):
        cabin.sweep(cycle="lap", grid=[("ambient.t_c", [20])])
    with pytest.raises(ValueError, match="rate=True"):
        cabin.play("lap", rate=True)
