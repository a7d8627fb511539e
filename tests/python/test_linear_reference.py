"""Checks of linear_reference.py where they are independent of how it computes: the structure
docs/model.md gives the arrays, the eigen decomposition it rests on, and the modes against the
symmetric undamped problem det(K - omega^2 M) = 0 and proportional damping's closed form. The
FMU's calculated parameters are compared with this reference by the FMI 3.0 tests."""

import numpy as np
import pytest

import linear_reference as lin
import tyre_reference as tyre

# Parameter sets: the study's, with tyre damping, with both axle modes overdamped (real pairs), and
# another vehicle altogether.
CASES = {
    "study": {},
    "tyre damping": {"c_t": 300.0},
    "heavy damping": {"c": 60_000.0, "c_t": 20_000.0},
    "other vehicle": {"m_v": 900.0, "I_vx": 300.0, "m_a": 80.0, "I_ax": 12.0, "k": 20_000.0, "c": 1500.0,
                      "k_t": 150_000.0, "c_t": 100.0, "d": 0.6, "b": 0.8, "g": 9.80665},
}


def mechanical(p):
    """The mechanical parameters and g of p, to override."""
    return {name: p[name] for name in (*lin.ref.DEFAULT_PARAMS, "g")}


@pytest.fixture(params=list(CASES))
def p(request):
    return lin.params(**CASES[request.param])


def test_shapes(p):
    values = lin.calculated_parameters(p)
    assert list(values) == ["A", "B", "C", "D", "y0", "omega_n", "zeta"]
    for name, shape in lin.SHAPES.items():
        assert values[name].shape == (int(np.prod(shape)),), name
    assert len(lin.SIGNAL_NAMES) == 25


def test_structure_of_the_arrays(p):
    """docs/model.md, "State-space form": C's first rows are the states, the accelerations are A's
    and B's lower rows, F_z = F_s + F_t, F_stop = 0 with no stop touched; y0 is F_s in F_z alone."""
    s = lin.linear_system(p)
    row = {name: i for i, name in enumerate(lin.SIGNAL_NAMES)}
    np.testing.assert_array_equal(s["A"][:4], np.hstack([np.zeros((4, 4)), np.eye(4)]))
    np.testing.assert_array_equal(s["B"][:4], 0.0)
    np.testing.assert_array_equal(s["C"][:8], np.eye(8))
    np.testing.assert_array_equal(s["D"][:8], 0.0)
    np.testing.assert_allclose(s["C"][8:12], s["A"][4:], rtol=1e-14, atol=0)
    np.testing.assert_allclose(s["D"][8:12], s["B"][4:], rtol=1e-14, atol=0)
    for side in "lr":
        np.testing.assert_allclose(s["C"][row[f"Fz_{side}"]], s["C"][row[f"Ft_{side}"]], rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(s["D"][row[f"Fz_{side}"]], s["D"][row[f"Ft_{side}"]], rtol=1e-12, atol=1e-9)
        assert not s["C"][row[f"Fstop_{side}"]].any() and not s["D"][row[f"Fstop_{side}"]].any()
    expected_y0 = np.zeros(25)
    expected_y0[[row["Fz_l"], row["Fz_r"]]] = (p["m_v"] + p["m_a"]) * p["g"] / 2
    np.testing.assert_allclose(s["y0"], expected_y0, rtol=1e-12, atol=1e-9)


def test_the_arrays_reproduce_the_signals(p):
    """y = C x + D u + y0 at a random point is what the scalar signals give there."""
    rng = np.random.default_rng(3)
    x, u = rng.normal(size=8) * 0.01, rng.normal(size=6) * [0.01, 0.01, 0.1, 0.1, 100, 100]
    s = lin.linear_system(p)
    y = lin.signals(x[:, None], u[:, None], p)[:, 0]
    np.testing.assert_allclose(s["C"] @ x + s["D"] @ u + s["y0"], y, rtol=1e-10, atol=1e-9)
    np.testing.assert_allclose(s["A"] @ x + s["B"] @ u, lin.ref.rhs(x, u, p), rtol=1e-12, atol=1e-12)


def test_the_eigenvalues_decompose_a(p):
    a = lin.linear_system(p)["A"]
    values, vectors = np.linalg.eig(a)
    np.testing.assert_allclose(a @ vectors, vectors * values, atol=1e-10 * np.abs(a).max())
    # Each mode's omega_n^2 is the product of its two eigenvalues: all four multiply to det(A).
    omega_n, _ = lin.natural_modes(p)
    assert np.prod(omega_n**2) == pytest.approx(np.linalg.det(a), rel=1e-9)


def test_undamped_modes_are_det_k_minus_omega_squared_m(p):
    undamped = lin.params(**{**mechanical(p), "c": 0.0, "c_t": 0.0})
    omega_n, zeta = lin.natural_modes(undamped)
    np.testing.assert_allclose(omega_n, lin.undamped_frequencies(undamped), rtol=1e-12)
    np.testing.assert_allclose(zeta, 0.0, atol=1e-12)


@pytest.mark.parametrize("beta", [1e-3, 0.02, 0.5, 3.0])
def test_proportional_damping_gives_zeta_beta_omega_over_two(p, beta):
    """c/k = c_t/k_t = beta: C = beta K, each mode q'' + beta w^2 q' + w^2 q = 0; beta = 0.5
    overdamps all four (real pairs)."""
    q = lin.params(**{**mechanical(p), "c": beta * p["k"], "c_t": beta * p["k_t"]})
    omega = lin.undamped_frequencies(q)
    omega_n, zeta = lin.natural_modes(q)
    np.testing.assert_allclose(omega_n, omega, rtol=1e-9)
    np.testing.assert_allclose(zeta, beta * omega / 2, rtol=1e-9)


def test_the_studys_modes_as_documented():
    """docs/model.md, "Natural modes": names and values for the defaults."""
    p = lin.params()
    assert lin.mode_names(p) == list(lin.DEFAULT_MODE_NAMES)
    omega_n, zeta = lin.natural_modes(p)
    np.testing.assert_allclose(omega_n, [5.504, 6.631, 45.05, 72.67], rtol=2e-4)
    np.testing.assert_allclose(omega_n / (2 * np.pi), [0.8760, 1.055, 7.171, 11.57], rtol=5e-4)
    np.testing.assert_allclose(zeta, [0.2558, 0.2602, 0.5666, 0.3883], atol=1e-4)
    undamped_hz = lin.undamped_frequencies(lin.params(c=0.0)) / (2 * np.pi)
    np.testing.assert_allclose(undamped_hz, [0.863, 1.011, 7.481, 11.74], rtol=1e-3)


def test_real_eigenvalues_pair_by_shape():
    x, y = np.array([1.0, 0.0]), np.array([0.0, 1.0])
    assert sorted(lin.pair_reals([x, y, -x + 0.1 * y, y + 0.1 * x])) == [(0, 2), (1, 3)]


def test_a_vehicle_in_the_air_has_rigid_body_modes():
    """Both wheels off the road: nothing holds the vehicle, A is singular, and the double zero
    eigenvalues of its heave and roll come out as a rounding-size pair, refused when real."""
    a, _, _ = tyre.affine(tyre.tyre_params(), (tyre.AIR, tyre.AIR, tyre.FREE, tyre.FREE))
    try:
        omega_n, _, _ = lin.modes_of(a)
    except ValueError:
        return
    assert omega_n[0] < 1e-6 * omega_n[-1], omega_n
