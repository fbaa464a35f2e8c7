import numpy as np
import pytest

from anyskill_cli.geometry.rotations import normalize, quat_to_matrix
from anyskill_cli.humanoid import kinematics, mjcf, spec


def test_body_order_and_counts():
    assert spec.BODY_NAMES == (
        "pelvis", "torso", "head", "right_upper_arm", "right_lower_arm", "right_hand",
        "left_upper_arm", "left_lower_arm", "left_hand", "right_thigh", "right_shin", "right_foot",
        "left_thigh", "left_shin", "left_foot",
    )
    assert spec.NUM_DOFS == 28
    assert abs(spec.TOTAL_MASS - 48.9) < 0.5


def test_asset_is_generated_from_the_table():
    assert mjcf.ASSET.read_text() == mjcf.build_xml(), "run `python -m anyskill_cli.humanoid.mjcf` after editing spec.py"


def test_mujoco_model_matches_the_table():
    import mujoco

    m = mujoco.MjModel.from_xml_path(str(mjcf.ASSET))
    assert (m.nq, m.nv, m.nu) == (35, 34, 28)
    assert abs(m.body_mass.sum() - 48.9) < 0.5
    assert [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, i) for i in range(1, m.nbody)] == list(spec.BODY_NAMES)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    assert d.ncon == 0  # zero pose at the spawn height: no self-contact, feet just above the floor
    lowest = kinematics.lowest_points(d.xpos[1:][None], d.xmat[1:].reshape(1, -1, 3, 3))[0]
    sole_gap = lowest.min()
    assert 0.0 < sole_gap < 0.02
    assert abs((spec.SPAWN_HEIGHT - sole_gap) - 0.88) < 0.01  # pelvis about 0.88 m above the soles
    assert abs(d.xpos[1 + spec.HEAD_ID, 2] - 1.35) < 0.02
    np.testing.assert_allclose(m.actuator_gainprm[:, 0], spec.DOF_KP)
    np.testing.assert_allclose(m.actuator_forcerange[:, 1], spec.DOF_TORQUE)


def test_numpy_kinematics_equal_mujoco():
    import mujoco

    m = mujoco.MjModel.from_xml_path(str(mjcf.ASSET))
    d = mujoco.MjData(m)
    rng = np.random.default_rng(0)
    for _ in range(5):
        dof = rng.uniform(spec.DOF_LOWER, spec.DOF_UPPER)
        q = normalize(rng.normal(size=4))
        d.qpos[:3] = rng.normal(size=3)
        d.qpos[3:7] = q
        d.qpos[7:] = dof
        mujoco.mj_kinematics(m, d)
        pos, rot = kinematics.forward(d.qpos[:3].copy(), quat_to_matrix(q), dof)
        np.testing.assert_allclose(pos, d.xpos[1:], atol=1e-10)
        np.testing.assert_allclose(rot, d.xmat[1:].reshape(-1, 3, 3), atol=1e-10)


def test_centre_of_mass_and_its_velocity_equal_mujoco():
    import mujoco

    from anyskill_cli.envs.observations import body_state

    m = mujoco.MjModel.from_xml_path(str(mjcf.ASSET))
    d = mujoco.MjData(m)
    rng = np.random.default_rng(1)
    for _ in range(5):
        d.qpos[:3] = rng.normal(size=3)
        d.qpos[3:7] = normalize(rng.normal(size=4))
        d.qpos[7:] = rng.uniform(spec.DOF_LOWER, spec.DOF_UPPER)
        d.qvel[:] = rng.normal(size=m.nv)
        mujoco.mj_forward(m, d)
        mujoco.mj_subtreeVel(m, d)
        st = body_state(d.qpos[None].copy(), d.qvel[None].copy())
        np.testing.assert_allclose(kinematics.centre_of_mass(st.body_pos, st.body_rot)[0], d.subtree_com[1], atol=1e-7)
        v = kinematics.centre_of_mass_velocity(st.body_rot, st.body_lin_vel, st.body_ang_vel)[0]
        np.testing.assert_allclose(v, d.subtree_linvel[1], atol=1e-8)


def test_support_polygon_and_distance_outside():
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    assert kinematics.distance_outside(np.array([0.5, 0.5]), square) == 0.0
    assert kinematics.distance_outside(np.array([2.0, 0.5]), square) == pytest.approx(1.0)
    assert kinematics.distance_outside(np.array([2.0, 2.0]), square) == pytest.approx(np.sqrt(2.0))
    # Standing in the rest pose: both soles flat, the centre of mass over them, the polygon as wide
    # as the stance and as long as a foot (17.7 cm).
    pos, rot = kinematics.forward(np.array([0.0, 0.0, spec.SPAWN_HEIGHT]), np.eye(3), np.zeros(spec.NUM_DOFS))
    poly = kinematics.support_polygon(pos, rot, spec.FOOT_IDS)
    assert np.ptp(poly[:, 0]) == pytest.approx(2 * spec.FOOT_BOX_HALF[0])
    assert kinematics.distance_outside(kinematics.centre_of_mass(pos, rot)[:2], poly) == 0.0
    lean = pos.copy()
    lean[:, 0] -= 0.2  # every body 20 cm back, the feet left where they were
    lean[list(spec.FOOT_IDS)] = pos[list(spec.FOOT_IDS)]
    heel = poly[:, 0].min()
    com = kinematics.centre_of_mass(lean, rot)
    assert kinematics.distance_outside(com[:2], poly) == pytest.approx(heel - com[0], abs=1e-9)


def test_pybullet_loads_the_same_file():
    pybullet = pytest.importorskip("pybullet")
    cid = pybullet.connect(pybullet.DIRECT)
    try:
        ids = pybullet.loadMJCF(str(mjcf.ASSET), physicsClientId=cid)
        robot = ids[-1]
        names = [pybullet.getJointInfo(robot, j, physicsClientId=cid)[1].decode() for j in range(pybullet.getNumJoints(robot, physicsClientId=cid))]
        hinges = [n for n in names if n in spec.DOF_NAMES]
        assert hinges == list(spec.DOF_NAMES)
        for j, n in enumerate(names):
            if n in spec.DOF_NAMES:
                info = pybullet.getJointInfo(robot, j, physicsClientId=cid)
                k = spec.DOF_NAMES.index(n)
                assert abs(info[8] - spec.DOF_LOWER[k]) < 1e-5 and abs(info[9] - spec.DOF_UPPER[k]) < 1e-5
    finally:
        pybullet.disconnect(cid)


def test_action_mapping():
    scale, offset = spec.action_scale_offset()
    knee = spec.DOF_NAMES.index("right_knee_y")
    assert np.isclose(offset[knee], np.deg2rad(80)) and np.isclose(scale[knee], 0.7 * np.deg2rad(160))
    shoulder = spec.DOF_NAMES.index("right_shoulder_x")
    assert np.isclose(scale[shoulder], np.pi)  # min(pi, 1.2 * 180 deg)
    a = np.random.default_rng(0).uniform(-1, 1, (5, spec.NUM_DOFS))  # action_pose undoes pose_action
    np.testing.assert_allclose(spec.pose_action(spec.action_pose(a)), a, atol=1e-12)
    np.testing.assert_allclose(spec.action_pose(np.full(spec.NUM_DOFS, 3.0)), offset + scale)  # clipped to [-1, 1]


def test_random_actions_never_make_the_physics_diverge():
    """Regression: with the damping in the actuator (kv) and a force limit, 55 of 60 such rollouts
    diverged under implicitfast; the PD damping is now joint damping."""
    import mujoco

    m = mujoco.MjModel.from_xml_path(str(mjcf.ASSET))
    scale, offset = spec.action_scale_offset()
    rng = np.random.default_rng(0)
    for _ in range(20):
        d = mujoco.MjData(m)
        d.qpos[7:] = 0.5 * rng.uniform(spec.DOF_LOWER, spec.DOF_UPPER)
        for _ in range(60):
            d.ctrl[:] = offset + scale * rng.uniform(-1, 1, spec.NUM_DOFS)
            for _ in range(4):
                mujoco.mj_step(m, d)
        assert d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number == 0
        assert np.isfinite(d.qpos).all()
