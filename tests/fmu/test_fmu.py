"""The cabin FMU as an importer no one here wrote sees it: FMPy 0.3.32 (issue 25, item 2).

Run by .ci/fmu_python.sh with CABIN_FMU (the bundled cabin.fmu) and CABIN_BIN (the `cabin`
binary, for `cabin play` as the reference) in the environment.
"""

import ctypes
import json
import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi3 import FMU3Slave
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

REPO = Path(__file__).resolve().parents[2]
FMU = os.environ.get("CABIN_FMU", "")
BIN = os.environ.get("CABIN_BIN", "")
# docs/model.md, "Solver": the accuracy the solver states for the cabin air, K.
SOLVER_ACCURACY_K = 0.05

if not (FMU and Path(FMU).is_file() and BIN and Path(BIN).is_file()):
    pytest.fail(
        "set CABIN_FMU to the bundled cabin.fmu and CABIN_BIN to the cabin binary "
        "(.ci/fmu_python.sh does)",
        pytrace=False,
    )


def udds():
    c = np.genfromtxt(REPO / "cycles" / "udds.csv", delimiter=",", names=True)
    return c["time_s"], c["speed_mps"]


def run_play(tmp_path, cycle, option, name, sets):
    """`cabin play` on a cycle with one output (`--out` or `--summary`): its path."""
    out = tmp_path / name
    cmd = [BIN, "play", "--cycle", str(cycle), option, str(out), "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, cwd=REPO)
    return out


def play(tmp_path, cycle, *sets):
    """`cabin play` on a cycle: the trace as a structured array."""
    out = run_play(tmp_path, cycle, "--out", "play.csv", sets)
    return np.genfromtxt(out, delimiter=",", names=True)


def play_summary(tmp_path, cycle, *sets):
    """`cabin play` on a cycle: its summary."""
    return json.loads(run_play(tmp_path, cycle, "--summary", "play.json", sets).read_text())


def inputs(t, v, a):
    """An input table for FMPy (which interpolates linearly between rows)."""
    sig = np.zeros(len(t), dtype=[("time", float), ("speed_mps", float), ("accel_mps2", float)])
    sig["time"], sig["speed_mps"], sig["accel_mps2"] = t, v, a
    return sig


def test_validate_fmu_is_clean():
    assert validate_fmu(FMU) == []


def test_units_and_descriptions_on_every_variable():
    md = read_model_description(FMU)
    assert md.fmiVersion == "3.0" and md.coSimulation is not None
    names = {v.name: v for v in md.modelVariables}
    for v in md.modelVariables:
        assert v.description, v.name
        if v.type == "Float64":
            assert v.unit, v.name
    assert names["t_cabin_c"].unit == "degC" and names["t_cabin_c"].causality == "output"
    assert names["speed_mps"].unit == "m/s" and names["speed_mps"].causality == "input"
    assert names["config"].causality == "structuralParameter"
    for load in ["met", "dir", "dif", "ref", "amb", "exh", "eng", "ven", "hvac"]:
        assert names[f"q_{load}_w"].unit == "W"


def test_no_inputs_runs_on_the_defaults_with_finite_outputs():
    r = simulate_fmu(FMU, stop_time=120, output_interval=5)
    md = read_model_description(FMU)
    outs = [v.name for v in md.modelVariables if v.causality == "output"]
    r = simulate_fmu(FMU, stop_time=120, output_interval=5, output=outs)
    for name in outs:
        assert np.all(np.isfinite(r[name].astype(float))), name
    # The defaults: 30 °C outside, the cabin starts at the ambient and the AC pulls it down.
    assert r["t_cabin_c"][0] == pytest.approx(30.0)
    assert r["t_cabin_c"][-1] < 30.0


def test_udds_at_0_1_s_is_cabin_play(tmp_path):
    # With sim.dt_s = 0.1 the engine's grid is the communication step: `cabin play` on the
    # same config takes the same pieces. The speed is the cycle's (linear between its 1 s
    # samples, as FMPy interpolates it), the acceleration each second's slope, held.
    t, v = udds()
    a = np.append(np.diff(v) / np.diff(t), 0.0)
    tt = np.ravel(np.column_stack([t, t + 1 - 1e-6]))[:-1]
    sig = inputs(tt, np.interp(tt, t, v), np.ravel(np.column_stack([a, a]))[:-1])
    sets = ["sim.dt_s=0.1"]
    ref = play(tmp_path, "udds", *sets)
    r = simulate_fmu(FMU, stop_time=t[-1], output_interval=0.1, input=sig,
                     start_values={"set": ";".join(sets)}, output=["t_cabin_c", "distance_m"])
    idx = np.rint(ref["time_s"] / 0.1).astype(int)
    assert np.allclose(r["time"][idx], ref["time_s"])
    err = np.abs(r["t_cabin_c"][idx] - ref["t_cabin_c"])
    print(f"udds at 0.1 s: largest difference to cabin play {err.max():.4f} K")
    assert err.max() < SOLVER_ACCURACY_K, f"{err.max()} K at {ref['time_s'][err.argmax()]} s"
    assert r["distance_m"][-1] == pytest.approx(ref["distance_m"][-1], rel=1e-3)


def test_udds_at_10_s_is_cabin_play_on_the_cycle_the_importer_gives(tmp_path):
    # At 10 s the importer tells the FMU the speed every 10 s: the drive it gives is the UDDS
    # sampled at 10 s, speed and acceleration of each 10 s segment. `cabin play` drives that
    # cycle (a CSV of those samples) on the default config.
    t, v = udds()
    tk = np.arange(0.0, t[-1] + 1e-9, 10.0)
    vk = np.interp(tk, t, v)
    ak = np.append(np.diff(vk) / 10.0, 0.0)
    cycle = tmp_path / "udds_10s.csv"
    cycle.write_text("time_s,speed_mps\n" + "".join(f"{a!r},{b!r}\n" for a, b in zip(tk.tolist(), vk.tolist())))
    ref = play(tmp_path, cycle)
    # A step table for the acceleration: each segment's slope through the segment.
    tt = np.ravel(np.column_stack([tk, tk + 10 - 1e-6]))[:-1]
    sig = inputs(tt, np.interp(tt, tk, vk), np.ravel(np.column_stack([ak, ak]))[:-1])
    r = simulate_fmu(FMU, stop_time=tk[-1], output_interval=10.0, input=sig, output=["t_cabin_c"])
    assert len(r) == len(tk)
    want = np.interp(r["time"], ref["time_s"], ref["t_cabin_c"])
    err = np.abs(r["t_cabin_c"] - want)
    print(f"udds at 10 s: largest difference to cabin play {err.max():.4f} K")
    assert err.max() < SOLVER_ACCURACY_K, f"{err.max()} K at {r['time'][err.argmax()]} s"


def test_two_simulations_are_identical():
    t, v = udds()
    sig = inputs(t, v, np.zeros_like(t))[["time", "speed_mps"]]
    one = simulate_fmu(FMU, stop_time=300, output_interval=2.5, input=sig, output=["t_cabin_c", "co2_ppm"])
    two = simulate_fmu(FMU, stop_time=300, output_interval=2.5, input=sig, output=["t_cabin_c", "co2_ppm"])
    assert np.array_equal(one["t_cabin_c"], two["t_cabin_c"])
    assert np.array_equal(one["co2_ppm"], two["co2_ppm"])


class Instance:
    """One instance driven by hand through FMPy's FMI 3 binding, with its log kept."""

    def __init__(self, unzipped, md, name, **strings):
        self.log = []
        self.md = md
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.fmu = FMU3Slave(guid=md.guid, unzipDirectory=unzipped,
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)

        def logger(env, status, category, message):
            self.log.append(message.decode())

        self.fmu.instantiate(logMessage=logger)
        for key, value in strings.items():
            self.fmu.setString([self.vr[key]], [value])

    def start(self):
        self.fmu.enterInitializationMode(startTime=0.0)
        self.fmu.exitInitializationMode()

    def get(self, name):
        return self.fmu.getFloat64([self.vr[name]])[0]

    def set(self, name, value):
        self.fmu.setFloat64([self.vr[name]], [value])


@pytest.fixture(scope="module")
def unzipped(tmp_path_factory):
    return extract(FMU, unzipdir=str(tmp_path_factory.mktemp("fmu")))


@pytest.fixture(scope="module")
def md():
    return read_model_description(FMU)


def run_alone(unzipped, md, name, steps, **strings):
    i = Instance(unzipped, md, name, **strings)
    i.start()
    out = []
    for k in range(steps):
        i.set("speed_mps", 10.0 + k % 7)
        i.fmu.doStep(currentCommunicationPoint=k * 3.0, communicationStepSize=3.0)
        out.append(i.get("t_cabin_c"))
    i.fmu.terminate()
    i.fmu.freeInstance()
    return out


def test_two_instances_with_different_configs_do_not_interfere(unzipped, md, tmp_path):
    cold = tmp_path / "cold.toml"
    cold.write_text("[ambient]\nt_c = -10.0\n[control]\nmode = \"auto\"\n")
    steps = 60
    alone_hot = run_alone(unzipped, md, "hot", steps, set="ambient.t_c=38")
    alone_cold = run_alone(unzipped, md, "cold", steps, config=str(cold))
    hot = Instance(unzipped, md, "hot2", set="ambient.t_c=38")
    cold_i = Instance(unzipped, md, "cold2", config=str(cold))
    hot.start()
    cold_i.start()
    assert hot.get("t_amb_c") == 38.0 and cold_i.get("t_amb_c") == -10.0
    both_hot, both_cold = [], []
    for k in range(steps):
        for inst, out in [(hot, both_hot), (cold_i, both_cold)]:
            inst.set("speed_mps", 10.0 + k % 7)
            inst.fmu.doStep(currentCommunicationPoint=k * 3.0, communicationStepSize=3.0)
            out.append(inst.get("t_cabin_c"))
    assert both_hot == alone_hot and both_cold == alone_cold
    # Each ran its own config: 3 s in, each cabin is still near its own ambient.
    assert abs(alone_hot[0] - 38.0) < 1.0 and abs(alone_cold[0] + 10.0) < 1.0


def test_out_of_range_parameter_is_an_error_with_cabins_message(unzipped, md):
    i = Instance(unzipped, md, "bad", set="ambient.t_c=90")
    with pytest.raises(FMICallException) as e:
        i.fmu.enterInitializationMode(startTime=0.0)
    assert e.value.status == 3  # fmi3Error
    assert any("parameter set: ambient.t_c = 90" in m and "allowed -40 to 55" in m
               and "--set" not in m for m in i.log), i.log
    i.fmu.freeInstance()


def test_missing_config_file_is_an_error_naming_it(unzipped, md, tmp_path):
    missing = tmp_path / "nowhere" / "config.toml"
    i = Instance(unzipped, md, "nofile", config=str(missing))
    with pytest.raises(FMICallException):
        i.fmu.enterInitializationMode(startTime=0.0)
    assert any(str(missing) in m for m in i.log), i.log
    i.fmu.freeInstance()


def test_a_step_at_the_wrong_time_is_refused_at_a_large_start_time(unzipped, md):
    # userpass16 #9: at a start of 1e9 s, doStep(1e9 + 500, 1) was taken.
    i = Instance(unzipped, md, "late")
    i.fmu.enterInitializationMode(startTime=1e9)
    i.fmu.exitInitializationMode()
    i.fmu.doStep(currentCommunicationPoint=1e9, communicationStepSize=1.0)
    with pytest.raises(FMICallException) as e:
        i.fmu.doStep(currentCommunicationPoint=1e9 + 500.0, communicationStepSize=1.0)
    assert e.value.status == 3
    i.fmu.doStep(currentCommunicationPoint=1e9 + 1.0, communicationStepSize=1.0)
    i.fmu.terminate()
    i.fmu.freeInstance()


def test_a_wrong_token_is_named_as_written(unzipped, md):
    # userpass16 #12: the message showed Rust's `Some("…")`.
    log = []
    fmu = FMU3Slave(guid="{wrong}", unzipDirectory=unzipped,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="tok")
    with pytest.raises(Exception):
        fmu.instantiate(logMessage=lambda env, status, category, message: log.append(message.decode()))
    assert any("instantiation token `{wrong}` is not this binary's `" in m for m in log), log
    fmu.freeLibrary()


def test_a_track_route_is_refused_not_run_straight(unzipped, md):
    # userpass16 #3: the track was read, then the importer's speed ran on a straight road.
    i = Instance(unzipped, md, "track", set='route.kind="track"')
    with pytest.raises(FMICallException) as e:
        i.fmu.enterInitializationMode(startTime=0.0)
    assert e.value.status == 3  # fmi3Error
    assert any('route.kind = "track"' in m and "heading_deg" in m for m in i.log), i.log
    i.fmu.freeInstance()


def test_nan_input_is_an_error_and_the_run_goes_on(unzipped, md):
    i = Instance(unzipped, md, "nan")
    i.start()
    i.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=1.0)
    with pytest.raises(FMICallException) as e:
        i.set("speed_mps", math.nan)
    assert e.value.status == 3
    assert any("speed_mps = NaN" in m and "not a finite number" in m for m in i.log), i.log
    with pytest.raises(FMICallException):
        i.set("t_amb_c", 90.0)
    assert any("ambient.t_c = 90" in m for m in i.log), i.log
    # The bad values were refused: the run goes on with the last good ones.
    i.fmu.doStep(currentCommunicationPoint=1.0, communicationStepSize=1.0)
    assert math.isfinite(i.get("t_cabin_c")) and i.get("t_amb_c") == 30.0
    i.fmu.terminate()
    i.fmu.freeInstance()


def constant_inputs(stop, **values):
    """An input table holding each named input at one value from 0 to `stop`."""
    sig = np.zeros(2, dtype=[("time", float)] + [(k, float) for k in values])
    sig["time"] = [0.0, stop]
    for k, v in values.items():
        sig[k] = v
    return sig


def test_no_irradiance_given_is_no_sun(tmp_path):
    # DNI = DHI = 0 under the default clear sky: no sun reaches the car, which is the run with
    # the sun switched off (`cabin play --set sun.enabled=false`) on the same 120 s standstill.
    cycle = tmp_path / "park.csv"
    cycle.write_text("time_s,speed_mps\n0,0\n120,0\n")
    ref = play(tmp_path, cycle, "sun.enabled=false")
    r = simulate_fmu(FMU, stop_time=120, output_interval=1.0, output=["t_cabin_c", "q_dir_w"],
                     input=constant_inputs(120, dni_w_m2=0.0, dhi_w_m2=0.0))
    sunny = simulate_fmu(FMU, stop_time=120, output_interval=1.0, output=["t_cabin_c", "q_dir_w"])
    assert np.all(r["q_dir_w"] == 0.0) and np.all(sunny["q_dir_w"] > 100.0)
    err = np.abs(np.interp(ref["time_s"], r["time"], r["t_cabin_c"]) - ref["t_cabin_c"])
    assert err.max() <= 1e-4, err.max()  # the trace's resolution


def test_dni_is_the_beam_of_a_fixed_sun(tmp_path):
    # Under `sun.model = fixed` (a test cell's lamps, straight down) a DNI of 500 W/m² is the
    # run of `sun.fixed_w_m2 = 500`; the default 850 W/m² run differs from it.
    cycle = tmp_path / "park.csv"
    cycle.write_text("time_s,speed_mps\n0,0\n120,0\n")
    ref = play(tmp_path, cycle, "sun.model=fixed", "sun.fixed_w_m2=500")
    lamps = play(tmp_path, cycle, "sun.model=fixed")
    r = simulate_fmu(FMU, stop_time=120, output_interval=1.0, output=["t_cabin_c"],
                     start_values={"set": "sun.model=fixed"},
                     input=constant_inputs(120, dni_w_m2=500.0))
    got = np.interp(ref["time_s"], r["time"], r["t_cabin_c"])
    assert np.abs(got - ref["t_cabin_c"]).max() <= 1e-4
    assert np.abs(lamps["t_cabin_c"] - ref["t_cabin_c"]).max() > 0.05


def test_irradiance_out_of_range_is_an_error(unzipped, md):
    i = Instance(unzipped, md, "sky")
    i.start()
    with pytest.raises(FMICallException):
        i.set("dni_w_m2", 5000.0)
    assert any("dni_w_m2 = 5000" in m and "at most 1500 W/m2" in m for m in i.log), i.log
    i.fmu.freeInstance()


def test_a_stop_inside_a_step_stops_there(unzipped, md, tmp_path):
    # 5 m/s braking at 1 m/s² stops after 5 s and 12.5 m, whatever the step: one step of
    # 10 s (it drove 25 m, the speed taken as linear to 0 over the whole step), two of 5 s,
    # and `cabin play` on the same stop as a cycle.
    cycle = tmp_path / "stop.csv"
    cycle.write_text("time_s,speed_mps\n0,5\n5,0\n10,0\n")
    ref = play(tmp_path, cycle)
    for steps in ([10.0], [5.0, 5.0], [2.5, 7.5]):
        i = Instance(unzipped, md, f"stop{len(steps)}")
        i.start()
        t = 0.0
        for h in steps:
            v = max(0.0, 5.0 - t)
            i.set("speed_mps", v)
            i.set("accel_mps2", -1.0 if v > 0.0 else 0.0)
            i.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            t += h
        assert abs(i.get("distance_m") - 12.5) < 1e-9, (steps, i.get("distance_m"))
        assert abs(i.get("t_cabin_c") - ref["t_cabin_c"][-1]) <= 1e-4, steps
        i.fmu.freeInstance()


def test_one_refused_value_leaves_the_others_of_its_call_set(unzipped, md):
    # An RH of 2 is refused; the blower and the ambient given with it in the same call are
    # set, in either order (the values after the bad one used to be dropped).
    for names, values in [(["fan_kg_s", "rh_amb", "t_amb_c"], [0.1, 2.0, 35.0]),
                          (["t_amb_c", "rh_amb", "fan_kg_s"], [35.0, 2.0, 0.1])]:
        i = Instance(unzipped, md, "multi")
        i.start()
        with pytest.raises(FMICallException):
            i.fmu.setFloat64([i.vr[n] for n in names], values)
        assert any("ambient.rh = 2" in m for m in i.log), i.log
        i.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=1.0)
        assert i.get("t_amb_c") == 35.0 and i.get("fan_kg_s") == 0.1, names
        assert i.get("rh_amb") == 0.5
        i.fmu.freeInstance()


def test_a_missing_value_marker_is_no_irradiance_given(unzipped, md):
    # A weather record's −999 means "not given", as −1 does: the configured sun runs. The
    # XML gives no lower bound an importer would refuse it by.
    for v in md.modelVariables:
        if v.name in ("dni_w_m2", "dhi_w_m2"):
            assert v.min is None and float(v.max) > 0.0, v.name
    runs = {}
    for dni in (-1.0, -999.0):
        i = Instance(unzipped, md, "marker")
        i.start()
        i.set("dni_w_m2", dni)
        i.set("dhi_w_m2", dni)
        i.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=60.0)
        runs[dni] = (i.get("t_cabin_c"), i.get("q_dir_w"))
        assert not i.log, i.log
        i.fmu.freeInstance()
    assert runs[-999.0] == runs[-1.0] and runs[-1.0][1] > 100.0



@pytest.mark.parametrize("powertrain,field", [("ice", "fuel_traction_l"), ("ev", "ev_drive_kwh")])
def test_speed_alone_gives_the_drives_energy(unzipped, md, tmp_path, powertrain, field):
    # userpass8 #1: with only the speed given (what simulate_fmu does with a speed column),
    # the speed held with the last step's change as its acceleration overstated the
    # powertrain's work by half m dv^2 a step (+3 % ICE traction fuel, +8 % EV drive energy
    # at 1 s). The speed now ramps from one communication point's value to the next's, a
    # step behind: the drive's energy is play's on the same cycle.
    t, v = udds()
    ref = play_summary(tmp_path, "udds", f"vehicle.powertrain={powertrain}")
    i = Instance(unzipped, md, "speed-alone", set=f"vehicle.powertrain={powertrain}")
    i.start()
    for k in range(int(t[-1])):
        i.set("speed_mps", float(np.interp(k, t, v)))
        i.fmu.doStep(currentCommunicationPoint=float(k), communicationStepSize=1.0)
    got = i.get(field)
    assert got == pytest.approx(ref[field], rel=1e-3), (got, ref[field])
    assert abs(i.get("t_cabin_c") - ref["t_cabin_final_c"]) < SOLVER_ACCURACY_K
    i.fmu.terminate()
    i.fmu.freeInstance()


def test_outputs_show_inputs_set_before_the_first_step(unzipped, md, tmp_path):
    # userpass8 #4: the sun switched off before initialization showed the configured sun's
    # 764 W in q_dir_w until the first step; play's first row has none.
    i = Instance(unzipped, md, "sun-off")
    i.fmu.setBoolean([i.vr["sun_on"]], [False])
    i.start()
    assert i.get("q_dir_w") == 0.0
    # A setting at a communication point shows at once too: the sun back on, at 0 s and
    # after steps the importer drove (review32 F4).
    i.fmu.setBoolean([i.vr["sun_on"]], [True])
    assert i.get("q_dir_w") > 100.0
    for k in range(5):
        i.set("speed_mps", 5.0)
        i.fmu.doStep(currentCommunicationPoint=float(k), communicationStepSize=1.0)
    lit = i.get("q_dir_w")
    assert lit > 100.0
    # Off: what the glass lets in and the skins absorb goes at once; the walls still give
    # up the little of the beam's heat they stored in five seconds.
    i.fmu.setBoolean([i.vr["sun_on"]], [False])
    assert 0.0 <= i.get("q_dir_w") < 0.01 * lit, (i.get("q_dir_w"), lit)
    i.fmu.terminate()
    # userpass8 #6: no input is taken after terminate.
    with pytest.raises(FMICallException):
        i.set("speed_mps", 3.0)
    assert any("Terminated" in m for m in i.log), i.log
    i.fmu.freeInstance()


def test_a_start_date_without_a_weather_file_is_refused_as_play_refuses_it(unzipped, md):
    # userpass8 #5: `cabin play --set weather.start=07-21T14:00` exits 2; the FMU ran the
    # defaults.
    i = Instance(unzipped, md, "start-alone", set="weather.start=07-21T14:00")
    with pytest.raises(FMICallException):
        i.start()
    assert any("needs a weather file" in m for m in i.log), i.log
    i.fmu.freeInstance()


def test_a_first_step_of_a_subnormal_length_then_ordinary_ones(unzipped, md):
    # The second step hung the host at 100 % CPU: the solver's suggestion after a step of
    # 5e-324 s divided the next one into steps of 0 s (userpass14 #1).
    i = Instance(unzipped, md, "tiny")
    i.start()
    i.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=5e-324)
    i.fmu.doStep(currentCommunicationPoint=5e-324, communicationStepSize=1.0)
    i.fmu.doStep(currentCommunicationPoint=1.0, communicationStepSize=0.5)
    assert math.isfinite(i.get("t_cabin_c"))
    i.fmu.terminate()
    i.fmu.freeInstance()


def test_no_step_past_a_defined_stop_time(unzipped, md):
    # FMI 3.0: past a defined stop time the FMU returns fmi3Error (it stepped on).
    i = Instance(unzipped, md, "stop")
    i.fmu.enterInitializationMode(startTime=0.0, stopTime=2.0)
    i.fmu.exitInitializationMode()
    i.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=1.0)
    i.fmu.doStep(currentCommunicationPoint=1.0, communicationStepSize=1.0)
    with pytest.raises(FMICallException) as e:
        i.fmu.doStep(currentCommunicationPoint=2.0, communicationStepSize=1.0)
    assert e.value.status == 3
    assert any("past the stop time 2 s" in m for m in i.log), i.log
    i.fmu.freeInstance()
    j = Instance(unzipped, md, "backwards")
    with pytest.raises(FMICallException):
        j.fmu.enterInitializationMode(startTime=100.0, stopTime=50.0)
    assert any("before the start time" in m for m in j.log), j.log
    j.fmu.freeInstance()


def test_a_start_value_out_of_range_is_refused_when_written(unzipped, md):
    # It was taken, then failed fmi3EnterInitializationMode (userpass14 #5).
    i = Instance(unzipped, md, "early")
    with pytest.raises(FMICallException) as e:
        i.set("t_amb_c", 90.0)
    assert e.value.status == 3
    assert any("t_amb_c = 90" in m and "allowed -40 to 55" in m for m in i.log), i.log
    i.set("t_amb_c", 35.0)
    i.start()
    assert i.get("t_amb_c") == 35.0
    i.fmu.terminate()
    i.fmu.freeInstance()


def test_keys_and_inputs_the_mode_does_not_read_are_warned_of(unzipped, md):
    # The command line warns of them on stderr; the FMU said nothing (userpass14 #6).
    i = Instance(unzipped, md, "", set="control.mode=auto; hvac.fan_kg_s=0.1")
    i.start()
    assert any(m.startswith("cabin: parameter set hvac.fan_kg_s=0.1: control.mode auto does not read")
               for m in i.log), i.log
    i.set("fan_kg_s", 0.12)
    i.set("fan_kg_s", 0.11)
    said = [m for m in i.log if m.startswith("cabin: input fan_kg_s: control.mode auto does not read")]
    assert len(said) == 1, i.log
    i.fmu.terminate()
    i.fmu.freeInstance()


def test_a_weather_file_s_filled_hours_are_warned_of(unzipped, md, tmp_path):
    # `cabin play --weather` warns of them on stderr; the FMU said nothing (userpass16 #4).
    src = REPO / "cycles" / "weather" / "USA_IL_Chicago-OHare.Intl.AP.725300_TMY3.epw"
    lines = src.read_text().splitlines(True)
    for k in range(8 + 4780, 8 + 4800):
        f = lines[k].split(",")
        f[6] = "99.9"  # the dry bulb's missing code
        lines[k] = ",".join(f)
    gap = tmp_path / "gap.epw"
    gap.write_text("".join(lines))
    i = Instance(unzipped, md, "gap", set=f"weather.file={gap}")
    i.start()
    assert any("Dry Bulb Temperature: 20 hours missing" in m and "filled" in m for m in i.log), i.log
    i.fmu.terminate()
    i.fmu.freeInstance()


def test_warnings_judge_the_starting_mode_and_return_fmi3warning(unzipped, md):
    # The config's mode was judged before the importer's control_mode start value; and a
    # warning came with fmi3OK (review33 #4, #6).
    i = Instance(unzipped, md, "modes", set="control.mode=auto; hvac.fan_kg_s=0.1")
    i.fmu.setInt64([i.vr["control_mode"]], [1])  # manual
    i.start()
    assert not any("does not read hvac.fan_kg_s" in m for m in i.log), i.log
    i.fmu.setInt64([i.vr["control_mode"]], [2])  # auto
    status = i.fmu.fmi3SetFloat64(i.fmu.component, (ctypes.c_uint32 * 1)(i.vr["fan_kg_s"]), 1,
                                  (ctypes.c_double * 1)(0.12), 1)
    assert status == 1, status  # fmi3Warning
    assert any("input fan_kg_s: control.mode auto does not read" in m for m in i.log), i.log
    n = len(i.log)
    i.fmu.setDebugLogging(False, ["logStatusWarning"])
    i.set("heat", 0.5)
    assert len(i.log) == n, i.log
    i.fmu.terminate()
    i.fmu.freeInstance()
