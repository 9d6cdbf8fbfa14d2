"""FK, J, J̇q̇, H, C, g from Python against what they must be: the DH product of the model's
own table, finite differences of FK and of H, the kinetic and potential energy, and the two
algorithms of the core (composite rigid bodies for H, Newton–Euler for C) against each other."""

import numpy as np
import pytest

import wam
from conftest import random_states

MODEL = wam.model()
STATES = random_states(20, seed=15)


def rot_z(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def dh(link, theta):
    """A = Rz(θ) Tz(d) Tx(a) Rx(α) as a 4×4 matrix, from the model's table."""
    ca, sa = np.cos(link["alpha_rad"]), np.sin(link["alpha_rad"])
    A = np.eye(4)
    A[:3, :3] = rot_z(theta) @ np.array([[1.0, 0.0, 0.0], [0.0, ca, -sa], [0.0, sa, ca]])
    A[:3, 3] = rot_z(theta) @ np.array([link["a_m"], 0.0, 0.0]) + np.array([0.0, 0.0, link["d_m"]])
    return A


def skew_to_vec(S):
    return np.array([S[2, 1] - S[1, 2], S[0, 2] - S[2, 0], S[1, 0] - S[0, 1]]) / 2.0


def com_positions(q):
    """Each link's COM in the base frame, from the FK frames and the model's COMs."""
    f = wam.fk(q).frames
    return [f[i + 1].R @ MODEL["links"][i]["com_m"] + f[i + 1].p for i in range(4)]


@pytest.mark.parametrize("q,dq", STATES[:8])
def test_fk_is_the_dh_product_of_the_models_table(q, dq):
    T = np.eye(4)
    fk = wam.fk(q)
    assert len(fk.frames) == 5
    np.testing.assert_array_equal(fk.frames[0].matrix, np.eye(4))
    for i in range(4):
        T = T @ dh(MODEL["links"][i], q[i])
        np.testing.assert_allclose(fk.frames[i + 1].matrix, T, atol=1e-14)
    T = T @ dh(MODEL["tool"], 0.0)
    np.testing.assert_allclose(fk.tool.matrix, T, atol=1e-14)
    np.testing.assert_array_equal(fk.p, fk.tool.p)
    np.testing.assert_array_equal(fk.R, fk.tool.R)
    for pose in fk.frames + [fk.tool]:
        np.testing.assert_allclose(pose.R @ pose.R.T, np.eye(3), atol=1e-14)
        assert np.linalg.det(pose.R) == pytest.approx(1.0, abs=1e-14)


@pytest.mark.parametrize("q,dq", STATES)
def test_jacobian_is_the_derivative_of_fk(q, dq):
    J = wam.jacobian(q)
    assert J.shape == (6, 4)
    h = 1e-6
    for i in range(4):
        e = np.zeros(4)
        e[i] = h
        a, b = wam.fk(q + e), wam.fk(q - e)
        np.testing.assert_allclose(J[:3, i], (a.p - b.p) / (2 * h), atol=1e-9)          # v of the tool point
        np.testing.assert_allclose(J[3:, i], skew_to_vec((a.R - b.R) / (2 * h) @ wam.fk(q).R.T), atol=1e-9)  # ω


@pytest.mark.parametrize("q,dq", STATES)
def test_jdot_qdot_is_the_derivative_of_j_along_dq(q, dq):
    h = 1e-6
    fd = (wam.jacobian(q + h * dq) @ dq - wam.jacobian(q - h * dq) @ dq) / (2 * h)
    np.testing.assert_allclose(wam.jdot_qdot(q, dq), fd, atol=1e-7)


@pytest.mark.parametrize("q,dq", STATES)
def test_mass_matrix_is_symmetric_positive_definite_and_newton_euler_agrees(q, dq):
    H = wam.mass_matrix(q)
    np.testing.assert_array_equal(H, H.T)
    assert np.linalg.eigvalsh(H).min() > 0.0
    g = wam.gravity_torque(q)
    for i in range(4):  # column i of H = τ(q, 0, e_i) − g(q), by the other algorithm
        e = np.zeros(4)
        e[i] = 1.0
        np.testing.assert_allclose(wam.inverse_dynamics(q, np.zeros(4), e) - g, H[:, i], atol=1e-13)
    ddq = dq[::-1]
    np.testing.assert_allclose(wam.inverse_dynamics(q, dq, ddq), H @ ddq + wam.bias_forces(q, dq), atol=1e-12)


@pytest.mark.parametrize("q,dq", STATES[:10])
def test_mass_matrix_from_the_kinetic_energy_of_the_links_and_rotors(q, dq):
    # H = Σ m Jvᵀ Jv + Jωᵀ (R I Rᵀ) Jω over the links, COM Jacobians by finite differences of the
    # COM positions, plus the reflected rotor inertia j2mpᵀ diag(I_r) j2mp.
    fk = wam.fk(q)
    h = 1e-6
    Jv = np.zeros((4, 3, 4))
    for k in range(4):
        e = np.zeros(4)
        e[k] = h
        a, b = com_positions(q + e), com_positions(q - e)
        for i in range(4):
            Jv[i][:, k] = (a[i] - b[i]) / (2 * h)
    H = np.zeros((4, 4))
    for i, link in enumerate(MODEL["links"]):
        Jw = np.zeros((3, 4))
        for k in range(i + 1):
            Jw[:, k] = fk.frames[k].R[:, 2]
        R = fk.frames[i + 1].R
        H += link["mass_kg"] * Jv[i].T @ Jv[i] + Jw.T @ (R @ link["inertia_kgm2"] @ R.T) @ Jw
    j2mp = MODEL["j2mp"]
    rotor = j2mp.T @ np.diag(MODEL["rotor_inertia_kgm2"]) @ j2mp
    np.testing.assert_allclose(MODEL["reflected_rotor_inertia"], rotor, atol=1e-15)
    np.testing.assert_allclose(wam.mass_matrix(q), H + rotor, atol=1e-8)


@pytest.mark.parametrize("q,dq", STATES[:10])
def test_gravity_is_the_gradient_of_the_potential_energy(q, dq):
    gvec = MODEL["gravity_m_s2"]

    def V(x):
        return -sum(l["mass_kg"] * gvec @ c for l, c in zip(MODEL["links"], com_positions(x)))

    h = 1e-6
    grad = np.array([(V(q + h * e) - V(q - h * e)) / (2 * h) for e in np.eye(4)])
    np.testing.assert_allclose(wam.gravity_torque(q), grad, atol=1e-7)
    np.testing.assert_array_equal(wam.bias_forces(q, np.zeros(4)), wam.gravity_torque(q))


@pytest.mark.parametrize("q,dq", STATES[:10])
def test_coriolis_from_the_christoffel_symbols_of_h(q, dq):
    # C(q, q̇) − g(q) = Σ_jk c_ijk q̇_j q̇_k, c_ijk = ½ (∂H_ij/∂q_k + ∂H_ik/∂q_j − ∂H_jk/∂q_i).
    h = 1e-6
    dH = np.array([(wam.mass_matrix(q + h * e) - wam.mass_matrix(q - h * e)) / (2 * h) for e in np.eye(4)])  # dH[k] = ∂H/∂q_k
    c = 0.5 * (np.einsum("kij->ijk", dH) + np.einsum("jik->ijk", dH) - np.einsum("ijk->ijk", dH))
    expected = np.einsum("ijk,j,k->i", c, dq, dq)
    np.testing.assert_allclose(wam.bias_forces(q, dq) - wam.gravity_torque(q), expected, atol=1e-7)
    # ... and Ḣ − 2N is skew-symmetric (N q̇ = C − g with N_ij = Σ_k c_ijk q̇_k).
    Hdot = np.einsum("kij,k->ij", dH, dq)
    Nmat = np.einsum("ijk,k->ij", c, dq)
    S = Hdot - 2 * Nmat
    np.testing.assert_allclose(S, -S.T, atol=1e-7)


def test_velocity_terms_are_quadratic_in_dq():
    q, dq = STATES[0]
    g = wam.gravity_torque(q)
    np.testing.assert_allclose(wam.bias_forces(q, 3.0 * dq) - g, 9.0 * (wam.bias_forces(q, dq) - g), rtol=1e-12, atol=1e-12)


FUNCTIONS = [
    ("fk", lambda x: wam.fk(x)),
    ("jacobian", lambda x: wam.jacobian(x)),
    ("mass_matrix", lambda x: wam.mass_matrix(x)),
    ("gravity_torque", lambda x: wam.gravity_torque(x)),
    ("bias_forces(q)", lambda x: wam.bias_forces(x, np.zeros(4))),
    ("bias_forces(dq)", lambda x: wam.bias_forces(np.zeros(4), x)),
    ("jdot_qdot(dq)", lambda x: wam.jdot_qdot(np.zeros(4), x)),
    ("inverse_dynamics(ddq)", lambda x: wam.inverse_dynamics(np.zeros(4), np.zeros(4), x)),
]
BAD = [
    ([0.0, 1.0, 2.0], "expected 4 values"),
    ([[0.0, 1.0, 2.0, 3.0]], r"got shape \(1, 4\)"),
    (np.zeros(5), r"got shape \(5,\)"),
    ("abcd", "expected numbers"),
    (None, "expected 4 values"),
    ([0.0, float("nan"), 0.0, 0.0], "not finite"),
    ([0.0, 0.0, float("inf"), 0.0], "not finite"),
]


@pytest.mark.parametrize("name,fn", FUNCTIONS, ids=[f[0] for f in FUNCTIONS])
@pytest.mark.parametrize("arg,message", BAD, ids=["short", "2d", "long", "str", "none", "nan", "inf"])
def test_bad_input_is_a_value_error(name, fn, arg, message):
    with pytest.raises(ValueError, match=message):
        fn(arg)


def test_any_sequence_of_numbers_is_taken():
    q = (0.1, -1.0, 0.2, 1.5)
    np.testing.assert_array_equal(wam.jacobian(q), wam.jacobian(np.array(q)))
    np.testing.assert_array_equal(wam.jacobian([0, -1, 0, 2]), wam.jacobian(np.array([0.0, -1.0, 0.0, 2.0])))
