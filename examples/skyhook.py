"""Skyhook damping of the body, closed around the HalfVehicleRoll FMU in an FMPy master loop.

    python examples/skyhook.py target/fmu/HalfVehicleRoll.fmu [--c-sky 3000]

The controller is plain Python between two communication steps. At each point t_n it reads the body
heave velocity `zv_dot` and roll rate `theta_v_dot`, forms the absolute (inertial) velocity of the
body where each spring/damper unit is attached,

    v_l = zv_dot + d * theta_v_dot     (left unit, y = +d)
    v_r = zv_dot - d * theta_v_dot     (right unit, y = -d),

and writes the actuator forces of an ideal skyhook damper, a damper hooked to a fixed point in the
sky above each unit:

    Fa_l = -c_sky * v_l,   Fa_r = -c_sky * v_r

(positive `Fa_*` pushes the body up and the axle down, so -c_sky v opposes the body's motion). The
actuators act beside the passive springs and dampers, which stay as they are. `zv_dot` and
`theta_v_dot` are states, with no direct dependence on any input (ModelStructure lists none), so
reading them, then setting the forces at the same point, is no algebraic loop.

Each sample n is read at t_n after both the road and the actuator forces for t_n are set, so the
accelerations and suspension forces recorded are those acting at that instant; then the FMU steps
to t_n+1 with both held. With c_sky = 0 the loop is a passive run.

Why c_sky = 3000 N s/m per unit: the sinusoidal road excites the body at 1 Hz, right at its heave
(about 1.0 Hz on springs and tyres) and roll (about 0.9 Hz) resonances, where damping the body's
absolute motion is what helps. 3000 N s/m per unit adds "sky" damping of about 0.2 of critical in
heave (2 c_sky against 2 sqrt(2 k m_v) = 30.6 kN s/m) and 0.16 in roll, beside the passive 0.37 and
0.30. On this road that takes a third to two fifths off the body's RMS and peak acceleration and a
fifth off its roll, and, because it tames the body's resonant overshoot, the suspension working
space f3 shrinks too. It asks at most ~2.4 kN of each actuator, under half the 5.1 kN the passive
damper beside it delivers at its peak: an actuator of a realistic size. Larger gains keep improving
comfort on this resonant road, but with diminishing returns per newton (6000 N s/m: another -27 %
RMS for +45 % force), and beyond ~8000 N s/m f3 grows again; `--sweep` prints the trade-off.
"""

from __future__ import annotations

import argparse
import shutil
import sys

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

H = 1e-3
STOP_TIME = 5.0
C_SKY = 3000.0  # N s/m per spring/damper unit, see the module docstring

# Recorded every sample; the comfort table uses zv_ddot, theta_v and f3.
RECORDED = ("zv", "zv_dot", "zv_ddot", "theta_v", "theta_v_dot", "theta_v_ddot", "za", "theta_a",
            "f1", "f3", "f4", "Fs_l", "Fs_r", "Fa_l", "Fa_r")


def sinusoidal_road(t, h=0.102, frequency=1.0):
    """The study's sinusoidal road (24.4 m wavelength at 24.4 m/s: 1 Hz): heights and their rates
    under the left and right tyre, the left at half the right's amplitude."""
    w = 2 * np.pi * frequency
    c, s = np.cos(w * t), np.sin(w * t)
    return {"z0l": h / 2 * (c - 1), "z0r": h * (c - 1), "dz0l": -h / 2 * w * s, "dz0r": -h * w * s}


def simulate(fmu_path, c_sky=C_SKY, stop_time=STOP_TIME, h=H, road=sinusoidal_road, start_values=None, delay=0):
    """Run the closed loop; returns name -> array over t_n = n h, n = 0..N, for `time` and RECORDED.

    `delay` (steps) makes the forces applied over the step from t_n those of the rates read at
    t_n-delay (zero before the first), as a master that passes values through another FMU does:
    tests/python/test_ssp_skyhook.py compares the SSP system with this loop at delay 1."""
    md = read_model_description(fmu_path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipdir = extract(fmu_path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier,
                    instanceName="vehicle")
    try:
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0, stopTime=stop_time)
        for name, value in (start_values or {}).items():
            fmu.setReal([vr[name]], [float(value)])
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        (d,) = fmu.getReal([vr["d"]])  # the lever arm of the units, from the FMU itself

        t = np.arange(int(round(stop_time / h)) + 1) * h  # the points fmpy.simulate_fmu uses
        u = road(t)
        road_vrs = [vr[n] for n in u]
        road_values = np.column_stack(list(u.values()))
        rate_vrs, force_vrs = [vr["zv_dot"], vr["theta_v_dot"]], [vr["Fa_l"], vr["Fa_r"]]
        recorded_vrs = [vr[n] for n in RECORDED]
        rows, rates = [], []
        for n, t_n in enumerate(t):
            fmu.setReal(road_vrs, list(road_values[n]))
            rates.append(fmu.getReal(rate_vrs))
            zv_dot, theta_v_dot = rates[n - delay] if n >= delay else (0.0, 0.0)
            fa_l = -c_sky * (zv_dot + d * theta_v_dot)
            fa_r = -c_sky * (zv_dot - d * theta_v_dot)
            fmu.setReal(force_vrs, [fa_l, fa_r])
            rows.append(fmu.getReal(recorded_vrs))
            if n + 1 < len(t):
                fmu.doStep(currentCommunicationPoint=t_n, communicationStepSize=t[n + 1] - t_n)
        fmu.terminate()
    finally:
        fmu.freeInstance()
        shutil.rmtree(unzipdir, ignore_errors=True)
    data = np.array(rows)
    result = {"time": t}
    result.update({name: data[:, i] for i, name in enumerate(RECORDED)})
    return result


def metrics(result):
    """The comfort and travel figures of a run."""
    return {
        "max |zv_ddot| (m/s2)": np.max(np.abs(result["zv_ddot"])),
        "RMS zv_ddot (m/s2)": np.sqrt(np.mean(result["zv_ddot"] ** 2)),
        "max |theta_v| (rad)": np.max(np.abs(result["theta_v"])),
        "max f3 = |zv - za| (m)": np.max(result["f3"]),
        "max |Fa| (N)": max(np.max(np.abs(result["Fa_l"])), np.max(np.abs(result["Fa_r"]))),
    }


def table(passive, skyhook, c_sky):
    """A Markdown table: passive vs skyhook, with the change in percent."""
    lines = [f"| sinusoidal road, 5 s at 1 ms | passive | skyhook c_sky = {c_sky:g} N s/m | change |",
             "|---|---:|---:|---:|"]
    for key, p in passive.items():
        s = skyhook[key]
        change = f"{100 * (s - p) / p:+.1f} %" if p else "–"
        label = key.replace("|", "\\|")  # a bare | would end the Markdown cell
        lines.append(f"| {label} | {p:.4g} | {s:.4g} | {change} |")
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("fmu", help="the packaged HalfVehicleRoll.fmu")
    parser.add_argument("--c-sky", type=float, default=C_SKY, help="skyhook gain per unit, N s/m")
    parser.add_argument("--sweep", action="store_true", help="also print the trade-off over c_sky")
    args = parser.parse_args(argv)
    passive = metrics(simulate(args.fmu, c_sky=0.0))
    skyhook = metrics(simulate(args.fmu, c_sky=args.c_sky))
    print(table(passive, skyhook, args.c_sky))
    if args.sweep:
        keys = list(passive)
        print("\n| c_sky (N s/m) | " + " | ".join(k.replace("|", "\\|") for k in keys) + " |")
        print("|---:|" + "---:|" * len(keys))
        for c_sky in (0, 1000, 2000, 3000, 4000, 6000, 8000, 12000):
            m = metrics(simulate(args.fmu, c_sky=c_sky))
            print(f"| {c_sky} | " + " | ".join(f"{m[k]:.4g}" for k in keys) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
