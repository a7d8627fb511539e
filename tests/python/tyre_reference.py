"""Independent reference for tyre lift-off and bump stops (issue #14), written from docs/model.md
("Equations of motion", "State-space form", "Tyre lift-off", "Tyre contact and bump stops",
"Energy"), not from the FMU's sources.

The model is piecewise linear: each wheel is in one of the states contact / air / separating (or
"linear", the study's tyre that also pulls, with tyre_lift_off = false), each suspension in one of
free / jounce / rebound, and within each combination (a mode) the equations are linear with a
constant term. Here every mode is typed in as scalar force laws (reusing reference.forces for the
linear elements) and Newton/Euler per body; the affine right-hand side A x + B u + e of a mode is
then read off those scalar equations by probing with unit vectors, as reference.linearise does.

The integration is scipy's DOP853 (rtol 1e-11) with terminal event functions for the "leaves when"
columns of the docs' tables; at each event the mode is switched by those tables and the integration
restarts in the new mode. The inputs are what the FMU sees: the values set at the communication
points, ramped with the slopes given by fmi2SetRealInputDerivatives (order 1) over each step, so
the reference integrates piecewise per communication interval (intervals over which the ramp goes
on unchanged, e.g. a flat road, are joined into one piece: the same input function).

Conventions (the FMU's and reference.py's):
  x = (zv, theta_v, za, theta_a, zv_dot, theta_v_dot, za_dot, theta_a_dot)
  u = (z0l, z0r, dz0l, dz0r, Fa_l, Fa_r)
Positions are deviations from static equilibrium; F_s = (m_v + m_a) g / 2 is each tyre's static load.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np
import scipy.integrate
import scipy.linalg

import reference as ref

# The parameters issue #14 adds, with the FMU's defaults (docs/model.md, "Tyre lift-off" and
# "Bump stops"), besides reference.DEFAULT_PARAMS; tyre_lift_off is the FMU's Boolean parameter.
EXTRA_DEFAULTS = {
    "g": 9.81,
    "k_stop": 0.0,
    "clearance_jounce": 0.1,
    "clearance_rebound": 0.1,
}
BOOLEAN_DEFAULTS = {"tyre_lift_off": False}

TYRE_OUTPUT_NAMES = ("Fz_l", "Fz_r", "LTR", "Fstop_l", "Fstop_r")
BOOLEAN_OUTPUT_NAMES = ("contact_l", "contact_r")
REAL_OUTPUT_NAMES = ref.OUTPUT_NAMES + TYRE_OUTPUT_NAMES

SIDES = ("left", "right")
CONTACT, AIR, SEPARATING, LINEAR = "contact", "air", "separating", "linear"
FREE, JOUNCE, REBOUND = "free", "jounce", "rebound"
TYRE_STATES = (CONTACT, AIR, SEPARATING)
STOP_STATES = (FREE, JOUNCE, REBOUND)

RTOL = 1e-11
ATOL = 1e-14
MAX_STEP = 2e-3      # keeps DOP853 from stepping over a short dip of a switching function
MAX_SWITCHES = 64    # per step, as the FMU's
# A switching function this close to zero (at an event, where it *is* zero up to the location
# error) is judged by its rate instead of its value (docs: "judged by its rate").
ZERO_TOL = {"F": 1e-6, "delta": 1e-11, "sigma_j": 1e-11, "sigma_r": 1e-11}


def tyre_params(**overrides) -> dict:
    """reference.params plus the issue's parameters; unknown names are refused."""
    mech = {k: v for k, v in overrides.items() if k in ref.DEFAULT_PARAMS}
    rest = {k: v for k, v in overrides.items() if k not in ref.DEFAULT_PARAMS}
    unknown = set(rest) - set(EXTRA_DEFAULTS) - set(BOOLEAN_DEFAULTS)
    if unknown:
        raise KeyError(f"unknown parameter(s) {sorted(unknown)}")
    p = ref.params(**mech)
    for name, default in EXTRA_DEFAULTS.items():
        p[name] = float(rest.get(name, default))
    p["tyre_lift_off"] = bool(rest.get("tyre_lift_off", BOOLEAN_DEFAULTS["tyre_lift_off"]))
    return p


def fmu_real_parameters(p) -> dict:
    """The Real parameters of p, by FMU name, to set on the FMU."""
    return {name: p[name] for name in (*ref.DEFAULT_PARAMS, *EXTRA_DEFAULTS)}


def static_load(p) -> float:
    """F_s = (m_v + m_a) g / 2, each tyre's static load (docs/model.md, "Tyre lift-off")."""
    return (p["m_v"] + p["m_a"]) * p["g"] / 2


def _key(p):
    return tuple(sorted(p.items()))


# --------------------------------------------------------------------------------------------------
# The equations in a mode (docs/model.md, "Tyre contact and bump stops")
# --------------------------------------------------------------------------------------------------
# mode = (tyre_l, tyre_r, stop_l, stop_r), tyre in (contact, air, separating, linear), stop in
# (free, jounce, rebound).

def initial_mode(p):
    tyre = CONTACT if p["tyre_lift_off"] else LINEAR
    return (tyre, tyre, FREE, FREE)


def spring_deflections(x, p):
    """delta_l, delta_r: extension at the springs (y = +-d) from the static position."""
    zv, thv, za, tha = x[0], x[1], x[2], x[3]
    d = p["d"]
    return zv + d * thv - za - d * tha, zv - d * thv - za + d * tha


def tyre_compressions(x, u, p):
    """delta_t (compression from unloaded) and its rate, per side:
    delta_t,l = F_s/k_t + z0l - za - b theta_a, right with z0r and + b theta_a."""
    za, tha, dza, dtha = x[2], x[3], x[6], x[7]
    b, kt = p["b"], p["k_t"]
    offset = static_load(p) / kt
    dl = offset + u[0] - za - b * tha
    dr = offset + u[1] - za + b * tha
    ddl = u[2] - dza - b * dtha
    ddr = u[3] - dza + b * dtha
    return dl, dr, ddl, ddr


def linear_loads(x, u, p):
    """F_lin = F_s + F_t (the linear tyre law's total load), per side; F_t from reference.forces."""
    _, _, ft_l, ft_r = ref.forces(x, u, p)
    fs = static_load(p)
    return fs + ft_l, fs + ft_r


def stop_force(delta, state, p):
    """F_stop on the body at the spring: -k_stop (delta + s_j) in jounce, -k_stop (delta - s_r) in
    rebound, 0 when free."""
    ks = p["k_stop"]
    if state == JOUNCE:
        return -ks * (delta + p["clearance_jounce"])
    if state == REBOUND:
        return -ks * (delta - p["clearance_rebound"])
    return 0.0 * delta


def mode_forces(x, u, p, mode):
    """(Fs_l, Fs_r, Ft_l, Ft_r, Fstop_l, Fstop_r) in a mode: suspension (spring, damper, actuator)
    and stop forces on the body, dynamic tyre forces on the axle (F_t = -F_s off the road)."""
    fs_l, fs_r, ft_l, ft_r = ref.forces(x, u, p)
    off = -static_load(p)
    tyre_l, tyre_r, stop_l, stop_r = mode
    ft_l = ft_l if tyre_l in (CONTACT, LINEAR) else off + 0.0 * ft_l
    ft_r = ft_r if tyre_r in (CONTACT, LINEAR) else off + 0.0 * ft_r
    dl, dr = spring_deflections(x, p)
    return fs_l, fs_r, ft_l, ft_r, stop_force(dl, stop_l, p), stop_force(dr, stop_r, p)


def mode_rhs(x, u, p, mode):
    """dx/dt in a mode: Newton/Euler per body, with the stops in parallel with the springs."""
    fs_l, fs_r, ft_l, ft_r, fst_l, fst_r = mode_forces(x, u, p, mode)
    d, b = p["d"], p["b"]
    body_l, body_r = fs_l + fst_l, fs_r + fst_r  # on the body at y = +d / -d; the axle feels -that
    zv_ddot = (body_l + body_r) / p["m_v"]
    thv_ddot = d * (body_l - body_r) / p["I_vx"]
    za_ddot = (-(body_l + body_r) + ft_l + ft_r) / p["m_a"]
    tha_ddot = (-d * (body_l - body_r) + b * (ft_l - ft_r)) / p["I_ax"]
    return np.array([x[4], x[5], x[6], x[7], zv_ddot, thv_ddot, za_ddot, tha_ddot])


@functools.lru_cache(maxsize=None)
def _affine(pkey, mode):
    p = dict(pkey)
    e = mode_rhs(np.zeros(8), np.zeros(6), p, mode)
    a = np.column_stack([mode_rhs(v, np.zeros(6), p, mode) - e for v in np.eye(8)])
    b = np.column_stack([mode_rhs(np.zeros(8), v, p, mode) - e for v in np.eye(6)])
    return a, b, e


def affine(p, mode):
    """(A, B, e) with dx/dt = A x + B u + e in the mode, probed from mode_rhs."""
    return _affine(_key(p), mode)


# --------------------------------------------------------------------------------------------------
# Switching functions and the tables of docs/model.md
# --------------------------------------------------------------------------------------------------
# Keys (side, kind), kind: "F" (F_lin), "delta" (delta_t), "sigma_j" (delta + s_j),
# "sigma_r" (s_r - delta). All are affine in (x, u).

SWITCH_KEYS = tuple((side, kind) for side in SIDES for kind in ("F", "delta", "sigma_j", "sigma_r"))


def switching_values(x, u, p, constant=True):
    """Every switching function at (x, u); constant=False drops the constant terms, which turns it
    into the rate when given (dx/dt, du/dt)."""
    fs = static_load(p) if constant else 0.0
    sj = p["clearance_jounce"] if constant else 0.0
    sr = p["clearance_rebound"] if constant else 0.0
    kt, ct, b = p["k_t"], p["c_t"], p["b"]
    za, tha, dza, dtha = x[2], x[3], x[6], x[7]
    comp_l = u[0] - za - b * tha
    comp_r = u[1] - za + b * tha
    rate_l = u[2] - dza - b * dtha
    rate_r = u[3] - dza + b * dtha
    dl, dr = spring_deflections(x, p)
    return {
        ("left", "F"): fs + kt * comp_l + ct * rate_l,
        ("left", "delta"): fs / kt + comp_l,
        ("left", "sigma_j"): dl + sj,
        ("left", "sigma_r"): sr - dl,
        ("right", "F"): fs + kt * comp_r + ct * rate_r,
        ("right", "delta"): fs / kt + comp_r,
        ("right", "sigma_j"): dr + sj,
        ("right", "sigma_r"): sr - dr,
    }


@functools.lru_cache(maxsize=None)
def _switch_rows(pkey):
    p = dict(pkey)
    g0 = switching_values(np.zeros(8), np.zeros(6), p)
    rows = {}
    for key in SWITCH_KEYS:
        gx = np.array([switching_values(v, np.zeros(6), p)[key] - g0[key] for v in np.eye(8)])
        gu = np.array([switching_values(np.zeros(8), v, p)[key] - g0[key] for v in np.eye(6)])
        rows[key] = (gx, gu, g0[key])
    return rows


def switch_rows(p):
    """key -> (gx, gu, g0), g = gx . x + gu . u + g0 (probed from switching_values)."""
    return _switch_rows(_key(p))


def active_switches(mode, p):
    """[(key, direction, terminal)] of the mode: the "leaves when" columns. direction is the sign
    the function takes on leaving (solve_ivp's crossing direction)."""
    out = []
    for side, tyre, stop in ((SIDES[0], mode[0], mode[2]), (SIDES[1], mode[1], mode[3])):
        if tyre == CONTACT:
            out.append(((side, "F"), -1, True))
        elif tyre == AIR:
            out.append(((side, "delta"), +1, True))
        elif tyre == SEPARATING:
            out.append(((side, "F"), +1, True))
            out.append(((side, "delta"), -1, True))
        else:  # LINEAR: no mode change, but the load's sign changes are recorded (contact_*, warning)
            out.append(((side, "F"), 0, False))
        if p["k_stop"] > 0:
            if stop == FREE:
                out.append(((side, "sigma_j"), -1, True))
                out.append(((side, "sigma_r"), -1, True))
            elif stop == JOUNCE:
                out.append(((side, "sigma_j"), +1, True))
            else:
                out.append(((side, "sigma_r"), +1, True))
    return out


def _judged(value, rate, tol):
    """Sign of a switching function; at (numerically) zero, the sign of its rate."""
    if value > tol:
        return 1
    if value < -tol:
        return -1
    return int(np.sign(rate))


def next_tyre_state(state, sign_f, sign_delta):
    """The contact table of docs/model.md; None when the wheel stays."""
    if state == CONTACT and sign_f < 0:
        return SEPARATING if sign_delta > 0 else AIR
    if state == AIR and sign_delta > 0:
        return SEPARATING if sign_f < 0 else CONTACT
    if state == SEPARATING:
        if sign_f > 0:
            return CONTACT
        if sign_delta < 0:
            return AIR
    return None


def next_stop_state(state, sign_j, sign_r):
    """The bump stops: free -> jounce when delta < -s_j, -> rebound when delta > s_r; back to free
    when the penetration is gone."""
    if state == FREE:
        if sign_j < 0:
            return JOUNCE
        if sign_r < 0:
            return REBOUND
    elif state == JOUNCE and sign_j > 0:
        return FREE
    elif state == REBOUND and sign_r > 0:
        return FREE
    return None


def settle(mode, x, u, udot, p, forced=None):
    """Apply the tables until the mode is consistent at (x, u). forced = (key, sign): a function
    that has just crossed zero (an event), taken with the sign it crosses to in the first round.
    Returns (mode, [(side, element, from, to)])."""
    changes = []
    for _ in range(MAX_SWITCHES):
        vals = switching_values(x, u, p)
        rates = switching_values(mode_rhs(x, u, p, mode), udot, p, constant=False)
        sign = {key: _judged(vals[key], rates[key], ZERO_TOL[key[1]]) for key in SWITCH_KEYS}
        if forced is not None:
            sign[forced[0]] = forced[1]
            forced = None
        new = list(mode)
        for i, side in enumerate(SIDES):
            if mode[i] != LINEAR:
                s = next_tyre_state(mode[i], sign[(side, "F")], sign[(side, "delta")])
                if s is not None:
                    changes.append((side, "tyre", mode[i], s))
                    new[i] = s
            if p["k_stop"] > 0:
                s = next_stop_state(mode[2 + i], sign[(side, "sigma_j")], sign[(side, "sigma_r")])
                if s is not None:
                    changes.append((side, "stop", mode[2 + i], s))
                    new[2 + i] = s
        new = tuple(new)
        if new == mode:
            return mode, changes
        mode = new
    raise RuntimeError(f"more than {MAX_SWITCHES} switches at one instant: {changes}")


# --------------------------------------------------------------------------------------------------
# Simulation with ramped inputs
# --------------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Event:
    t: float
    side: str      # "left" / "right"
    element: str   # "tyre" / "stop"
    before: str
    after: str

    def message(self):
        """The FMU's logEvents message for this switch."""
        return f"t = {self.t!r} s: {self.side} {self.element} {self.before} -> {self.after}"


@dataclass
class Run:
    """A reference run: states, inputs and modes at the communication points, the events."""
    p: dict
    t: np.ndarray            # (N+1,)
    u: np.ndarray            # (N+1, 6): the input set at each point
    slopes: np.ndarray       # (N, 6): the ramp over each step
    x: np.ndarray            # (N+1, 8)
    modes: list              # N+1 modes in force at the points
    events: list = field(default_factory=list)        # [Event], mode switches
    sign_changes: list = field(default_factory=list)  # linear tyre: [(t, side, +-1)] of F_lin
    event_states: list = field(default_factory=list)  # [(t, x, u, key)] at each located event

    def outputs(self):
        return mode_outputs(self.x.T, self.u.T, self.p, self.modes)

    def event_times(self):
        return np.array([e.t for e in self.events])

    def near_event(self, tol=1e-9, include_sign_changes=True):
        """Boolean mask of the points within tol of an event (or of a linear load sign change)."""
        times = [e.t for e in self.events]
        if include_sign_changes:
            times += [t for t, _, _ in self.sign_changes]
        mask = np.zeros(len(self.t), dtype=bool)
        for te in times:
            mask |= np.abs(self.t - te) <= tol
        return mask


def mode_outputs(x, u, p, modes):
    """Every Real output (reference.OUTPUT_NAMES and the issue's) and the Boolean contact outputs,
    for states x (8, N) with inputs u (6, N) and one mode per column."""
    x = np.asarray(x, dtype=float)
    u = np.asarray(u, dtype=float)
    n = x.shape[1]
    out = {name: np.empty(n) for name in REAL_OUTPUT_NAMES}
    out.update({name: np.empty(n, dtype=bool) for name in BOOLEAN_OUTPUT_NAMES})
    fs = static_load(p)
    groups = {}
    for i, m in enumerate(modes):
        groups.setdefault(m, []).append(i)
    for mode, idx in groups.items():
        idx = np.array(idx)
        xs, us = x[:, idx], u[:, idx]
        o = ref.outputs(xs, us, p)  # kinematics, deflections, Fs: the same in every mode
        xdot = mode_rhs(xs, us, p, mode)
        _, _, ft_l, ft_r, fst_l, fst_r = mode_forces(xs, us, p, mode)
        f_lin_l, f_lin_r = linear_loads(xs, us, p)
        fz_l = f_lin_l if mode[0] in (CONTACT, LINEAR) else 0.0 * f_lin_l
        fz_r = f_lin_r if mode[1] in (CONTACT, LINEAR) else 0.0 * f_lin_r
        total = fz_l + fz_r
        with np.errstate(invalid="ignore", divide="ignore"):
            ltr = np.where(total == 0, 0.0, (fz_l - fz_r) / np.where(total == 0, 1.0, total))
        o.update({
            "zv_ddot": xdot[4], "theta_v_ddot": xdot[5], "za_ddot": xdot[6], "theta_a_ddot": xdot[7],
            "f1": np.abs(xdot[4]),
            "Ft_l": ft_l, "Ft_r": ft_r,
            "Fz_l": fz_l, "Fz_r": fz_r, "LTR": ltr,
            "Fstop_l": fst_l, "Fstop_r": fst_r,
        })
        for name in REAL_OUTPUT_NAMES:
            out[name][idx] = o[name]
        out["contact_l"][idx] = (mode[0] == CONTACT) if mode[0] != LINEAR else (fz_l >= 0)
        out["contact_r"][idx] = (mode[1] == CONTACT) if mode[1] != LINEAR else (fz_r >= 0)
    return out


def energy(x, u, p, modes=None):
    """docs/model.md "Energy": kinetic + springs + tyres (compression only) + stops + gravity
    (m_v + m_a) g z_a. x (8, N); u only for the road height (a flat road: zeros)."""
    x = np.asarray(x, dtype=float)
    u = np.asarray(u, dtype=float)
    zv, thv, za, tha, dzv, dthv, dza, dtha = x
    kinetic = 0.5 * (p["m_v"] * dzv**2 + p["I_vx"] * dthv**2 + p["m_a"] * dza**2 + p["I_ax"] * dtha**2)
    dl, dr = spring_deflections(x, p)
    springs = 0.5 * p["k"] * (dl**2 + dr**2)
    tl, tr, _, _ = tyre_compressions(x, u, p)
    tyres = 0.5 * p["k_t"] * (np.maximum(tl, 0.0) ** 2 + np.maximum(tr, 0.0) ** 2)
    sj, sr = p["clearance_jounce"], p["clearance_rebound"]

    def penetration(delta):
        return np.maximum(-(delta + sj), 0.0) + np.maximum(delta - sr, 0.0)

    stops = 0.5 * p["k_stop"] * (penetration(dl) ** 2 + penetration(dr) ** 2)
    gravity = (p["m_v"] + p["m_a"]) * p["g"] * za
    return kinetic + springs + tyres + stops + gravity


def _pieces(t, u, slopes):
    """Join consecutive steps over which the input goes on along the same ramp: [(i0, i1)], the
    piece from t[i0] to t[i1]."""
    pieces = []
    i0 = 0
    n = len(t) - 1
    for i in range(1, n):
        same_slope = np.allclose(slopes[i], slopes[i - 1], rtol=1e-9, atol=1e-12)
        continuous = np.allclose(u[i], u[i0] + slopes[i0] * (t[i] - t[i0]), rtol=1e-12, atol=1e-14)
        if not (same_slope and continuous):
            pieces.append((i0, i))
            i0 = i
    pieces.append((i0, n))
    return pieces


def simulate(t, u, slopes, p, x0=None, rtol=RTOL, atol=ATOL):
    """The reference run on communication points t (N+1) with inputs u (N+1, 6) set at them and
    ramped with slopes (N, 6) over each step. x0: the start state (deviations from equilibrium)."""
    t = np.asarray(t, dtype=float)
    u = np.asarray(u, dtype=float)
    slopes = np.asarray(slopes, dtype=float)
    assert u.shape == (len(t), 6) and slopes.shape == (len(t) - 1, 6)
    x = np.zeros(8) if x0 is None else np.asarray(x0, dtype=float)
    xs = np.empty((len(t), 8))
    modes = [None] * len(t)
    run = Run(p=p, t=t, u=u, slopes=slopes, x=xs, modes=modes)
    rows = switch_rows(p)

    mode, changes = settle(initial_mode(p), x, u[0], slopes[0], p)
    for side, element, before, after in changes:
        run.events.append(Event(float(t[0]), side, element, before, after))
    xs[0] = x
    modes[0] = mode

    for i0, i1 in _pieces(t, u, slopes):
        ta, tb = t[i0], t[i1]
        ua, s = u[i0], slopes[i0]
        # The start of a step: the inputs may have jumped; bring the mode up to date.
        mode, changes = settle(mode, x, ua, s, p)
        for side, element, before, after in changes:
            run.events.append(Event(float(ta), side, element, before, after))
        tc = ta
        switches = 0
        while True:
            a, b, e = affine(p, mode)
            c0 = b @ ua + e
            c1 = b @ s

            def f(tt, y, a=a, c0=c0, c1=c1):
                return a @ y + c0 + c1 * (tt - ta)

            active = active_switches(mode, p)
            events = []
            for key, direction, terminal in active:
                gx, gu, g0 = rows[key]
                cu0 = gu @ ua + g0
                cu1 = gu @ s

                def ev(tt, y, gx=gx, cu0=cu0, cu1=cu1):
                    return gx @ y + cu0 + cu1 * (tt - ta)

                ev.terminal = terminal
                ev.direction = direction
                events.append(ev)
            idx = np.arange(i0 + 1, i1 + 1)
            idx = idx[t[idx] > tc]
            sol = scipy.integrate.solve_ivp(
                f, (tc, tb), x, method="DOP853", rtol=rtol, atol=atol, max_step=MAX_STEP,
                t_eval=t[idx], events=events or None,
            )
            assert sol.success, sol.message
            got = len(sol.t)
            if got:
                xs[idx[:got]] = sol.y.T
            for j in idx[:got]:
                modes[j] = mode
            # Sign changes of a linear tyre's load (no mode change) are recorded; the earliest
            # terminal event ends this solve.
            fired = None
            for (key, direction, terminal), te, ye in zip(active, sol.t_events or [], sol.y_events or []):
                if not terminal:
                    for tk, yk in zip(te, ye):
                        rate = switching_values(f(tk, yk), s, p, constant=False)[key]
                        run.sign_changes.append((float(tk), key[0], int(np.sign(rate))))
                elif len(te):
                    if fired is None or te[0] < fired[0]:
                        fired = (te[0], ye[0], key, direction)
            if sol.status != 1:
                x = sol.y[:, -1] if got else x
                assert got and sol.t[-1] == tb
                break
            te, ye, key, direction = fired
            switches += 1
            if switches > MAX_SWITCHES * (i1 - i0):  # the FMU's limit is per step
                raise RuntimeError(f"more than {MAX_SWITCHES} switches per step in [{ta}, {tb}]")
            ue = ua + s * (te - ta)
            run.event_states.append((float(te), ye.copy(), ue.copy(), key))
            mode, changes = settle(mode, ye, ue, s, p, forced=(key, direction))
            for side, element, before, after in changes:
                run.events.append(Event(float(te), side, element, before, after))
            x = ye.copy()
            tc = te
            if tb - tc < 1e-10:
                # The switch is at the end of the piece: one Euler step covers what is left.
                a, b, e = affine(p, mode)
                x = x + (a @ x + b @ (ua + s * (tc - ta)) + e) * (tb - tc)
                xs[i1] = x
                modes[i1] = mode
                break
    run.sign_changes.sort()
    return run


# --------------------------------------------------------------------------------------------------
# Inputs as the FMU sees them
# --------------------------------------------------------------------------------------------------

def chord_slopes(t, u):
    """The slope over each step that takes each input from its value at t_n to that at t_n+1."""
    return np.diff(u, axis=0) / np.diff(t)[:, None]


def sampled(road, t):
    """A reference.Road at the points t: (u (N+1, 6), chord slopes (N, 6))."""
    u = road.inputs(t).T
    return u, chord_slopes(t, u)


@dataclass(frozen=True)
class PiecewiseLinearRoad:
    """Heights piecewise linear in time through knots (left and right), the rates their exact
    (piecewise-constant, right-continuous) derivatives."""
    left: tuple   # ((t, z), ...)
    right: tuple

    def inputs(self, t):
        t = np.asarray(t, dtype=float)
        rows = []
        for knots in (self.left, self.right):
            kt, kz = np.array(knots, dtype=float).T
            rows.append(np.interp(t, kt, kz))
        for knots in (self.left, self.right):
            kt, kz = np.array(knots, dtype=float).T
            rate = np.diff(kz) / np.diff(kt)
            j = np.searchsorted(kt, t, side="right") - 1
            inside = (j >= 0) & (j < len(rate))
            rows.append(np.where(inside, rate[np.clip(j, 0, len(rate) - 1)], 0.0))
        zero = np.zeros_like(t)
        return np.array([*rows, zero, zero])

    def sampled(self, t):
        """(u, slopes): heights ramp with their chords; the rates are constant over each step of a
        grid that contains every knot (slope 0), and jump at the knots."""
        u = self.inputs(t).T
        slopes = chord_slopes(t, u)
        slopes[:, 2:4] = 0.0
        return u, slopes


def triangular_bumps(bumps, base=0.0):
    """Knots of triangular bumps [(start, duration, height)], peak in the middle."""
    knots = [(-1.0, base)]
    for start, duration, height in sorted(bumps):
        knots += [(start, base), (start + duration / 2, base + height), (start + duration, base)]
    knots.append((1e6, base))
    return tuple(knots)
