import numpy as np

from anyskill_cli.geometry import rotations as r


def test_quaternion_matrix_round_trip_and_rotation():
    rng = np.random.default_rng(0)
    q = r.normalize(rng.normal(size=(200, 4)))
    m = r.quat_to_matrix(q)
    q2 = r.matrix_to_quat(m)
    np.testing.assert_allclose(np.abs(np.sum(q * q2, -1)), 1.0, atol=1e-12)
    v = rng.normal(size=(200, 3))
    np.testing.assert_allclose(r.quat_rotate(q, v), np.einsum("nij,nj->ni", m, v), atol=1e-12)


def test_both_euler_solutions_reproduce_the_matrix():
    rng = np.random.default_rng(1)
    m = r.quat_to_matrix(r.normalize(rng.normal(size=(100, 4))))
    a, b = r.matrix_to_euler_xyz(m)
    np.testing.assert_allclose(r.euler_to_matrix(a, "xyz"), m, atol=1e-9)
    np.testing.assert_allclose(r.euler_to_matrix(b, "xyz"), m, atol=1e-9)


def test_slerp_midpoint_and_minimal_rotation():
    q0 = np.array([1.0, 0, 0, 0])
    q1 = r.axis_angle_to_quat(np.array([0, 0, 1.0]), np.array(np.pi / 2))
    mid = r.quat_slerp(q0, q1, 0.5)
    np.testing.assert_allclose(r.quat_to_axis_angle(mid), [0, 0, np.pi / 4], atol=1e-12)
    a = r.normalize(np.random.default_rng(2).normal(size=(50, 3)))
    b = r.normalize(np.random.default_rng(3).normal(size=(50, 3)))
    np.testing.assert_allclose(np.einsum("nij,nj->ni", r.minimal_rotation(a, b), a), b, atol=1e-9)
    np.testing.assert_allclose(np.einsum("nij,nj->ni", r.minimal_rotation(a, -a), a), -a, atol=1e-9)


def test_angular_velocity_of_constant_spin():
    t = np.arange(30) / 30.0
    m = r.axis_rotation("z", 2.0 * t)
    w = r.angular_velocity(m, 1 / 30)
    np.testing.assert_allclose(w[1:-1], np.tile([0, 0, 2.0], (28, 1)), atol=1e-3)
