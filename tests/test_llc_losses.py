"""Loss terms of the low-level controller on hand-built tensors (anyskill_cli.llc.losses)."""

from __future__ import annotations

import math

import pytest
import torch

from anyskill_cli.llc import losses as L


def test_gradient_penalty_of_a_linear_discriminator_is_its_squared_weight_norm():
    w = torch.tensor([1.0, -2.0, 0.5], requires_grad=True)
    x = torch.randn(4, 3, requires_grad=True)
    gp = L.gradient_penalty((x * w).sum(-1), x)
    assert gp.item() == pytest.approx(1 + 4 + 0.25)
    assert gp.requires_grad  # the penalty itself trains the discriminator


def test_gradient_penalty_is_zero_for_a_constant_logit():
    x = torch.randn(5, 2, 3, requires_grad=True)
    assert L.gradient_penalty(x.sum((1, 2)) * 0.0 + 1.0, x).item() == 0.0


def test_alignment_is_mean_squared_distance():
    e1 = torch.tensor([[1.0, 0.0], [0.0, 1.0]])
    e2 = torch.tensor([[1.0, 0.0], [1.0, 0.0]])
    assert L.alignment_loss(e1, e2).item() == pytest.approx((0 + 2) / 2)


def test_uniformity_prefers_spread_encodings():
    antipodal = torch.tensor([[1.0, 0.0], [-1.0, 0.0]])
    assert L.uniformity_loss(antipodal).item() == pytest.approx(-8.0)  # log exp(-2 * 4)
    same = torch.tensor([[1.0, 0.0], [1.0, 0.0], [1.0, 0.0]])
    assert L.uniformity_loss(same).item() == pytest.approx(0.0, abs=1e-6)
    square = torch.tensor([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]])
    # pairs: 8 at distance^2 2, 4 at distance^2 4
    expect = math.log((8 * math.exp(-4) + 4 * math.exp(-8)) / 12)
    assert L.uniformity_loss(square).item() == pytest.approx(expect, rel=1e-5)


def test_uniformity_equals_its_definition_in_value_and_gradient():
    """The one-product form against the definition written out (squared pairwise distances,
    the off-diagonal pairs only), on random unit encodings, in float64."""
    g = torch.Generator().manual_seed(0)
    for b in (2, 7, 64):
        e = torch.nn.functional.normalize(torch.randn(b, 16, generator=g, dtype=torch.float64), dim=-1)
        e.requires_grad_()
        sq = (e[:, None, :] - e[None, :, :]).pow(2).sum(-1)
        ref = torch.logsumexp(-2.0 * sq[~torch.eye(b, dtype=torch.bool)], dim=0) - math.log(b * (b - 1))
        (g_ref,) = torch.autograd.grad(ref, e)
        out = L.uniformity_loss(e)
        (g_out,) = torch.autograd.grad(out, e)
        assert out.item() == pytest.approx(ref.item(), abs=1e-12)
        assert torch.allclose(g_out, g_ref, atol=1e-12)
    assert L.uniformity_loss(torch.ones(1, 4)).item() == 0.0


def test_ternary_loss_weights_demo_agent_and_mismatched_pairs():
    zero = torch.zeros(6)
    out = L.ternary_disc_loss(zero, zero, zero)
    assert out["loss"].item() == pytest.approx(math.log(2))
    big = torch.full((6,), 30.0)
    perfect = L.ternary_disc_loss(big, -big, -big)
    assert perfect["loss"].item() == pytest.approx(0.0, abs=1e-6)
    # A discriminator that accepts mismatched pairs pays exactly a quarter of their BCE.
    fooled = L.ternary_disc_loss(big, -big, torch.zeros(6))
    assert fooled["loss"].item() == pytest.approx(0.25 * math.log(2), rel=1e-5)
    assert fooled["mismatch"].item() == pytest.approx(math.log(2), rel=1e-5)


def test_ternary_without_mismatched_pairs_is_the_binary_loss():
    pos, neg = torch.tensor([1.0, 2.0]), torch.tensor([-0.5, 0.3])
    tern = L.ternary_disc_loss(pos, neg, torch.zeros(0))
    assert tern["loss"].item() == pytest.approx(L.binary_disc_loss(pos, neg)["loss"].item())
    expect = 0.5 * (L.bce(pos, 1.0) + L.bce(neg, 0.0))
    assert L.binary_disc_loss(pos, neg)["loss"].item() == pytest.approx(expect.item())


def test_disc_reward_floor_and_scale():
    r = L.disc_reward(torch.tensor([0.0, 100.0, -100.0]), scale=2.0)
    assert r[0].item() == pytest.approx(2 * math.log(2))
    assert r[1].item() == pytest.approx(-2 * math.log(1e-4))  # clamped
    assert r[2].item() == pytest.approx(0.0, abs=1e-6)


def test_window_match_distance_is_zero_on_a_candidate_and_picks_the_nearest():
    gen = torch.Generator().manual_seed(0)
    cands = torch.randn(2, 5, 3, 4, generator=gen)  # 2 sources, 5 candidate windows of 3 frames
    agent = torch.stack([cands[0, 2], cands[1, 4], cands[1, 0] + 0.1])
    inverse = torch.tensor([0, 1, 1])
    d = L.window_match_distance(agent, cands, inverse)
    assert d[0] == pytest.approx(0.0, abs=1e-5) and d[1] == pytest.approx(0.0, abs=1e-5)
    assert d[2] == pytest.approx(0.01, rel=1e-3)  # 0.1 on every feature of its nearest candidate
    # Matched against the other source's windows only, it is far.
    assert float(L.window_match_distance(agent[:1], cands, torch.tensor([1]))) > 0.1


def test_feature_weights_average_one_and_split_between_pose_and_velocity():
    vel = torch.zeros(10, dtype=torch.bool)
    vel[:2] = True
    w = L.feature_weights(vel, 0.5)
    assert float(w.mean()) == pytest.approx(1.0)
    assert float(w[vel].sum()) == pytest.approx(float(w[~vel].sum()))
    assert L.tracking_reward(torch.tensor([0.0]), 2.0).item() == 1.0
