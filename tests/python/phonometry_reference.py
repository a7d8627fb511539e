"""The ISO 2631-1 reference of tests/python/test_comfort.py: PyPI's phonometry, run in its own
environment (tests/python/.venv-phonometry, Python >= 3.13; `cargo xtask test` makes it and names
its interpreter in PHONOMETRY_PYTHON).

    python phonometry_reference.py SIGNALS.npz RESULT.json

SIGNALS.npz holds `fs` (Hz), `y_seat` (m), `records` (their names) and for each record NAME
`NAME/zv_ddot` and `NAME/theta_v_ddot` sampled at fs from t = 0 (the vehicle at rest before it).
RESULT.json gets, for each record and each weighted signal (aw_z: Wk of z̈_v, aw_seat: Wk of
z̈_v + y_seat θ̈_v, aw_roll: We of θ̈_v), the weighted samples, their r.m.s. over the record, their
VDV and the maximum of their running r.m.s. (τ = 1 s; ISO 2631-1 Eq. (3), exponential).

phonometry weights in the frequency domain, which is circular; the record is padded with zeros
long enough for the weighting's response to die out (its slowest pole, the 0.4 Hz band limit,
decays by e^-1 in 0.56 s), so the weighted samples are those of the causal filter started at rest.
"""

import json
import sys

import numpy as np
from phonometry.vibration import human_vibration as hv

PADDING_S = 30.0  # e^-54 of the slowest pole's response: far below the 1 % the test allows


def weighted(signal, fs, name):
    padded = np.concatenate([signal, np.zeros(int(PADDING_S * fs))])
    return hv.apply_weighting(padded, fs, name)[: signal.size]


def statistics(aw, fs):
    return {
        "samples": aw.tolist(),
        "rms": float(np.sqrt(np.mean(aw**2))),
        "vdv": hv.vibration_dose_value(aw, fs),
        "mtvv_exponential": float(np.max(hv.running_rms(aw, fs, integration_time=1.0, method="exponential"))),
    }


def main(signals_path, result_path):
    data = np.load(signals_path)
    fs, y_seat = float(data["fs"]), float(data["y_seat"])
    result = {}
    for name in data["records"]:
        zv_ddot, theta_v_ddot = data[f"{name}/zv_ddot"], data[f"{name}/theta_v_ddot"]
        result[str(name)] = {
            "aw_z": statistics(weighted(zv_ddot, fs, "Wk"), fs),
            "aw_seat": statistics(weighted(zv_ddot + y_seat * theta_v_ddot, fs, "Wk"), fs),
            "aw_roll": statistics(weighted(theta_v_ddot, fs, "We"), fs),
        }
    with open(result_path, "w", encoding="utf-8") as out:
        json.dump(result, out)


if __name__ == "__main__":
    main(*sys.argv[1:])
