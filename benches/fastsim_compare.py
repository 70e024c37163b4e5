#!/usr/bin/env python3
"""Peer comparison: NREL FASTSim 3.1.0 against cabin on the same 100 x UDDS in one run.

FASTSim: its conventional vehicle with the lumped cabin and HVAC model
(2026_Chrysler_Pacifica_Select_thrml.yaml), dt 1 s (the cycle's own step), no history.
cabin: `cabin play --cycle udds --repeat 100` at its defaults (ROS2, sim.tol 0.05, steps of at most
1 s) and with steps capped at 0.1 s, on the hot case (35 °C, 50 % RH, sun) where its costly paths run.
Prints simulated seconds per wall second for each and the ratios, and how far cabin's answer
at dt 1 s (FASTSim's step) is from its answer at dt 0.1 s: the same job at the same step is
the side-by-side comparison; dt 0.1 s does ten times the steps for that difference.

    pip install fastsim==3.1.0
    cargo build --release
    python3 benches/fastsim_compare.py [path/to/cabin] [--pairs N]

With `--pairs N` (N > 1) it then runs FASTSim, cabin and cabin with its 1 Hz CSV trace one after
the other N times more and prints each round's ratios and their medians: on a shared VM the
rates move by tens of per cent between runs, so only runs close in time compare.
"""
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import fastsim as fsim

REPEAT = 100


def fastsim_rate():
    veh = fsim.Vehicle.from_resource("2026_Chrysler_Pacifica_Select_thrml.yaml")
    assert veh.veh_type() == "Conv"
    veh.set_save_interval(None)  # no history
    udds = fsim.Cycle.from_resource("udds.csv").to_dict()
    t1 = udds["time_seconds"]
    v1 = udds["speed_meters_per_second"]
    dur = t1[-1]
    t, v = [], []
    for k in range(REPEAT):
        for i in range(0 if k == 0 else 1, len(t1)):
            t.append(t1[i] + k * dur)
            v.append(v1[i])
    cyc = fsim.Cycle.from_dict(
        {"name": "udds_x100", "time_seconds": t, "speed_meters_per_second": v, "grade": [0.0] * len(t)}
    )
    sd = fsim.SimDrive(veh, cyc)
    start = time.perf_counter()
    sd.run()
    wall = time.perf_counter() - start
    return t[-1], wall


def cabin_rate(binary, dt, trace=False):
    with tempfile.TemporaryDirectory() as d:
        summary = Path(d) / "s.json"
        cmd = [binary, "play", "--cycle", "udds", "--repeat", str(REPEAT), "--set", f"sim.dt_s={dt}",
               "--set", "ambient.t_c=35", "--set", "ambient.rh=0.5",
               "-q", "--summary", str(summary)]
        if trace:
            cmd += ["--out", str(Path(d) / "t.csv")]
        subprocess.run(cmd, check=True)
        return json.loads(summary.read_text())


def rate(s):
    return s["duration_s"] / s["wall_s"]


def pairs(binary, n):
    """FASTSim, cabin and cabin with the 1 Hz trace, one after the other, `n` times."""
    vs_fastsim, trace_share = [], []
    for k in range(n):
        fs_sim, fs_wall = fastsim_rate()
        bare = rate(cabin_rate(binary, 1.0))
        traced = rate(cabin_rate(binary, 1.0, trace=True))
        vs_fastsim.append(bare / (fs_sim / fs_wall))
        trace_share.append(traced / bare)
        print(f"round {k + 1}: cabin {bare:10,.0f} sim-s/s = {vs_fastsim[-1]:5.2f}x FASTSim; "
              f"with the 1 Hz CSV {traced:10,.0f} = {trace_share[-1]:.2f}x the bare rate")
    print(f"median of {n}: {statistics.median(vs_fastsim):.2f}x FASTSim, "
          f"{statistics.median(trace_share):.2f}x the bare rate with the CSV")


def main():
    args = sys.argv[1:]
    n_pairs = 1
    if "--pairs" in args:
        i = args.index("--pairs")
        n_pairs = int(args[i + 1])
        del args[i : i + 2]
    binary = args[0] if args else "target/release/cabin"
    fs_sim, fs_wall = fastsim_rate()
    fs_rate = fs_sim / fs_wall
    print(f"FASTSim 3.1.0 conv + cabin/HVAC, dt 1 s : {fs_sim:9.0f} s simulated in {fs_wall:7.3f} s wall "
          f"= {fs_rate:12,.0f} sim-s/s")
    runs = {}
    for dt in (1.0, 0.1):
        s = runs[dt] = cabin_rate(binary, dt)
        sim, wall = s["duration_s"], s["wall_s"]
        rate = sim / wall
        print(f"cabin full model, dt {dt:<4} s           : {sim:9.0f} s simulated in {wall:7.3f} s wall "
              f"= {rate:12,.0f} sim-s/s  ({rate / fs_rate:6.1f}x FASTSim)")
    coarse, fine = runs[1.0], runs[0.1]
    dt_mean = coarse["t_cabin_mean_c"] - fine["t_cabin_mean_c"]
    dt_final = coarse["t_cabin_final_c"] - fine["t_cabin_final_c"]
    de_evap = coarse["e_evap_kj"] / fine["e_evap_kj"] - 1.0
    dfuel = coarse["fuel_hvac_l"] / fine["fuel_hvac_l"] - 1.0
    print(f"cabin at dt 1 s against dt 0.1 s: cabin mean {dt_mean:+.4f} K, final {dt_final:+.4f} K, "
          f"evaporator energy {100 * de_evap:+.2f} %, HVAC fuel {100 * dfuel:+.2f} %")
    if n_pairs > 1:
        pairs(binary, n_pairs)


if __name__ == "__main__":
    main()
