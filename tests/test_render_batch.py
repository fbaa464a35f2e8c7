"""Cameras as data and the batched renderer (anyskill_cli.render.camera / batch)."""

from __future__ import annotations

import numpy as np
import pytest

from anyskill_cli.render.camera import Camera, eye_position, look_at


def test_look_at_is_mujocos_free_camera_convention():
    # Looking from +x towards the origin: MuJoCo's azimuth 180 (forward = -x), level.
    dist, az, el = look_at(np.array([3.0, 0.0, 1.0]), np.array([0.0, 0.0, 1.0]))
    assert dist == pytest.approx(3.0) and az == pytest.approx(180.0) and el == pytest.approx(0.0)
    # Looking down at 45 degrees from +y.
    dist, az, el = look_at(np.array([0.0, 1.0, 1.0]), np.array([0.0, 0.0, 0.0]))
    assert dist == pytest.approx(2 ** 0.5) and az == pytest.approx(-90.0) and el == pytest.approx(-45.0)
    # eye_position inverts it for any eye.
    rng = np.random.default_rng(0)
    for _ in range(20):
        eye, target = rng.normal(size=3), rng.normal(size=3)
        d, a, e = look_at(eye, target)
        np.testing.assert_allclose(eye_position(target, d, a, e), eye, atol=1e-9)


def test_hlc_camera_sits_3m_in_front_of_the_start_and_follows_the_pelvis():
    cam = Camera.hlc((1.0, 2.0))
    assert cam.eye == (4.0, 2.0, 1.0)
    look, dist, az, el = cam.aim(np.array([1.5, 2.0, 0.9]))
    np.testing.assert_allclose(look, [1.5, 2.0, 0.9])  # re-aimed at the pelvis
    np.testing.assert_allclose(eye_position(look, dist, az, el), cam.eye, atol=1e-9)  # the eye does not move
    track = Camera.track(distance=2.0, azimuth=90.0, elevation=-10.0)
    look, dist, az, el = track.aim(np.array([5.0, 1.0, 0.4]))
    assert list(look) == [5.0, 1.0, 0.9] and (dist, az, el) == (2.0, 90.0, -10.0)  # steady horizon
    fixed = Camera.fixed((0, -3, 1), (0, 0, 1))
    assert fixed.aim(np.array([9.0, 9.0, 9.0]))[0].tolist() == [0.0, 0.0, 1.0]
    with pytest.raises(ValueError):
        Camera("orbit")


def test_batch_render_shapes_determinism_and_per_pose_cameras():
    from anyskill_cli.render.batch import BatchRenderer

    q = np.zeros((3, 35))
    q[:, 2] = 0.89
    q[:, 3] = 1.0
    q[1, 0] = 1.0  # the second character stands 1 m further from the camera
    with BatchRenderer(64, 48) as r:
        imgs = r.render(q, Camera.hlc())
        assert imgs.shape == (3, 48, 64, 3) and imgs.dtype == np.uint8
        np.testing.assert_array_equal(imgs[0], imgs[2])  # same pose, same camera: same image
        assert np.abs(imgs[0].astype(int) - imgs[1]).mean() > 1.0  # a different pose shows
        again = r.render(q[:1], [Camera.hlc()])
        np.testing.assert_array_equal(again[0], imgs[0])  # the renderer is reusable
        with pytest.raises(ValueError, match="2 cameras for 3 poses"):
            r.render(q, [Camera.hlc()] * 2)
