#!/usr/bin/env python3
"""Peer comparison: NREL FASTSim 3.1.0 against cabin on the same 100 x UDDS in one run.

FASTSim: its conventional vehicle with the lumped cabin and HVAC model
(2026_Chrysler_Pacifica_Select_thrml.yaml), dt 1 s (the cycle's own step), no history.
cabin: `cabin play --cycle udds --repeat 100` at dt 1 s and at its default dt 0.1 s.
Prints simulated seconds per wall second for each and the ratios.

    pip install fastsim==3.1.0
    cargo build --release
    python3 benches/fastsim_compare.py [path/to/cabin]
"""
import json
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


def cabin_rate(binary, dt):
    with tempfile.TemporaryDirectory() as d:
        summary = Path(d) / "s.json"
        cmd = [binary, "play", "--cycle", "udds", "--repeat", str(REPEAT), "--set", f"sim.dt_s={dt}",
               "-q", "--summary", str(summary)]
        subprocess.run(cmd, check=True)
        s = json.loads(summary.read_text())
        return s["duration_s"], s["wall_s"]


def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else "target/release/cabin"
    fs_sim, fs_wall = fastsim_rate()
    fs_rate = fs_sim / fs_wall
    print(f"FASTSim 3.1.0 conv + cabin/HVAC, dt 1 s : {fs_sim:9.0f} s simulated in {fs_wall:7.3f} s wall "
          f"= {fs_rate:12,.0f} sim-s/s")
    for dt in (1.0, 0.1):
        sim, wall = cabin_rate(binary, dt)
        rate = sim / wall
        print(f"cabin full model, dt {dt:<4} s           : {sim:9.0f} s simulated in {wall:7.3f} s wall "
              f"= {rate:12,.0f} sim-s/s  ({rate / fs_rate:6.1f}x FASTSim)")


if __name__ == "__main__":
    main()
