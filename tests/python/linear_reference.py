"""Independent reference for the FMI 3.0 calculated parameters of HalfVehicleRoll: the study's
linear system x' = A x + B u, y = C x + D u + y0 and its natural modes omega_n, zeta, as functions
of the parameters. Written from docs/model.md ("The scalar equations", "Performance
characteristics and outputs", "Tyre lift-off", "Natural modes"), not from the FMU's sources.

The arrays are read off the scalar equations by probing with unit vectors, as reference.linearise
does: reference.rhs for A and B, and for C, D and y0 the 25 signals below, built from
reference.outputs and tyre_reference.mode_outputs in the study's mode (the linear tyre on the road,
no bump stop touched). y0 is the signals at x = 0, u = 0: the static tyre loads F_s in F_z.

The modes come from numpy's eigenvalues (LAPACK, balanced) of A's heave and roll systems apart;
real eigenvalues are paired by docs/model.md's rule, the pairing whose eigenvectors' position
parts are most nearly parallel.

Orders (the FMI 3.0 model description's; arrays are row-major there, flatten() here):
  x = (zv, theta_v, za, theta_a, zv_dot, theta_v_dot, za_dot, theta_a_dot)
  u = (z0l, z0r, dz0l, dz0r, Fa_l, Fa_r)
  y = SIGNAL_NAMES
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

import reference as ref
import tyre_reference as tyre

# y: the model's signals. "za-z0l", "za-z0r" and "zv-za" are the signed quantities whose
# magnitudes are the outputs f2l, f2r and f3.
SIGNAL_NAMES = (
    "zv", "theta_v", "za", "theta_a",
    "zv_dot", "theta_v_dot", "za_dot", "theta_a_dot",
    "zv_ddot", "theta_v_ddot", "za_ddot", "theta_a_ddot",
    "za-z0l", "za-z0r", "zv-za",
    "spring_defl_l", "spring_defl_r",
    "Fs_l", "Fs_r", "Ft_l", "Ft_r", "Fz_l", "Fz_r", "Fstop_l", "Fstop_r",
)
MODES = 4
# The FMI 3.0 calculated parameters: name -> shape.
SHAPES = {"A": (8, 8), "B": (8, 6), "C": (25, 8), "D": (25, 6), "y0": (25,), "omega_n": (4,), "zeta": (4,)}
# docs/model.md, "Natural modes": the default parameters' modes in ascending omega_n.
DEFAULT_MODE_NAMES = ("body roll", "body bounce", "axle hop", "axle tramp")


def params(**overrides) -> dict:
    """tyre_reference.tyre_params: the mechanical parameters and g (the contact parameters do not
    enter the study's mode)."""
    return tyre.tyre_params(**overrides)


def signals(x, u, p):
    """The 25 signals (rows of the result, SIGNAL_NAMES order) at states x (8, N), inputs u (6, N)
    in the study's mode."""
    x = np.asarray(x, dtype=float)
    u = np.asarray(u, dtype=float)
    mode = (tyre.LINEAR, tyre.LINEAR, tyre.FREE, tyre.FREE)
    out = tyre.mode_outputs(x, u, p, [mode] * x.shape[1])
    out["za-z0l"] = x[2] - u[0]
    out["za-z0r"] = x[2] - u[1]
    out["zv-za"] = x[0] - x[2]
    out.update({name: x[i] for i, name in enumerate(ref.STATE_NAMES)})
    return np.array([out[name] for name in SIGNAL_NAMES])


def linear_system(p) -> dict:
    """A, B, C, D (2-D) and y0 (1-D) for the parameters p."""
    a, b = ref.linearise(p)
    # Columns: x = 0, u = 0 (y0), then one unit state or input each.
    x = np.hstack([np.zeros((8, 1)), np.eye(8), np.zeros((8, 6))])
    u = np.hstack([np.zeros((6, 1)), np.zeros((6, 8)), np.eye(6)])
    y = signals(x, u, p)
    y0 = y[:, 0]
    return {"A": a, "B": b, "C": y[:, 1:9] - y0[:, None], "D": y[:, 9:] - y0[:, None], "y0": y0}


# Where heave's and roll's states are in x: for the symmetric vehicle they decouple (docs/model.md,
# "The scalar equations"), and each 2-DOF system's modes are computed apart.
SYSTEMS = {"heave": [0, 2, 4, 6], "roll": [1, 3, 5, 7]}


def pair_reals(shapes):
    """The pairing of four real eigenvalues (indices) whose shapes' summed |cos| is largest."""
    units = [s / np.linalg.norm(s) for s in shapes]
    pairings = ([(0, 1), (2, 3)], [(0, 2), (1, 3)], [(0, 3), (1, 2)])
    return max(pairings, key=lambda pairs: sum(abs(units[i] @ units[j]) for i, j in pairs))


def two_dof_modes(a):
    """[(omega_n, zeta, shape)] of the 2-DOF system x' = A x, x = (q1, q2, q1', q2'), shape the
    complex (q1, q2) amplitudes (for a real pair, the first eigenvalue's)."""
    values, vectors = np.linalg.eig(a)
    # A is real: complex eigenvalues come in exact conjugate pairs, real ones with im exactly 0
    # when LAPACK finds them in a 1x1 block.
    modes = [(abs(l), -l.real / abs(l), vectors[:2, i]) for i, l in enumerate(values) if l.imag > 0]
    reals = [(values[i].real, vectors[:2, i].real) for i in range(4) if values[i].imag == 0]
    pairs = {0: [], 2: [(0, 1)], 4: None}[len(reals)]
    if pairs is None:
        pairs = pair_reals([r[1] for r in reals])
    for i, j in pairs:
        l1, l2 = reals[i][0], reals[j][0]
        if not (l1 < 0 and l2 < 0):
            raise ValueError(f"real eigenvalues {l1}, {l2}: no natural frequency")
        w = np.sqrt(l1 * l2)
        modes.append((w, -(l1 + l2) / (2 * w), reals[i][1].astype(complex)))
    assert len(modes) == 2, values
    return modes


def modes_of(a):
    """(omega_n, zeta, names) of x' = A x, ascending in omega_n: each mode named by its system
    (heave or roll) and by whether the body or the axle moves more in its shape."""
    names = {("heave", True): "body bounce", ("heave", False): "axle hop",
             ("roll", True): "body roll", ("roll", False): "axle tramp"}
    heave, roll = SYSTEMS.values()
    if a[np.ix_(heave, roll)].any() or a[np.ix_(roll, heave)].any():
        raise ValueError("heave and roll are coupled")
    modes = []
    for system, states in SYSTEMS.items():
        for w, z, shape in two_dof_modes(a[np.ix_(states, states)]):
            modes.append((w, z, names[(system, abs(shape[0]) > abs(shape[1]))]))
    modes.sort(key=lambda m: m[0])
    return (np.array([m[0] for m in modes]), np.array([m[1] for m in modes]), [m[2] for m in modes])


def natural_modes(p):
    """(omega_n [rad/s], zeta), each (4,), ascending in omega_n."""
    omega_n, zeta, _ = modes_of(linear_system(p)["A"])
    return omega_n, zeta


def mass_and_stiffness(p):
    """M = diag(m_v, I_vx, m_a, I_ax) and K = -M A_qq (A_qq: A's lower-left block, the scalar
    equations' position terms divided by the masses), symmetric."""
    m = np.diag([p["m_v"], p["I_vx"], p["m_a"], p["I_ax"]])
    return m, -m @ linear_system(p)["A"][4:, :4]


def undamped_frequencies(p):
    """The roots omega of det(K - omega^2 M) = 0, ascending: the symmetric generalised eigenvalue
    problem (scipy.linalg.eigh), independent of A's eigenvalues."""
    m, k = mass_and_stiffness(p)
    return np.sqrt(scipy.linalg.eigh((k + k.T) / 2, m, eigvals_only=True))


def mode_names(p):
    """Each mode's name ("body roll", ...), in ascending omega_n."""
    return modes_of(linear_system(p)["A"])[2]


def calculated_parameters(p) -> dict:
    """Every FMI 3.0 calculated parameter by variable name, flattened row-major as the FMU
    serialises them: A, B, C, D, y0, omega_n, zeta."""
    arrays = linear_system(p)
    arrays["omega_n"], arrays["zeta"] = natural_modes(p)
    return {name: np.asarray(arrays[name]).reshape(shape).flatten() for name, shape in SHAPES.items()}

