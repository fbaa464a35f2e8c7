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


def test_ppo_clipping_and_masking():
    adv = torch.tensor([1.0, 1.0, -1.0, 1.0])
    old = torch.zeros(4)
    logp = torch.log(torch.tensor([1.5, 0.5, 0.5, 1.0]))
    loss, frac = L.ppo_actor_loss(logp, old, adv, clip=0.2)
    # ratio 1.5, A>0 -> clipped to 1.2; ratio 0.5, A>0 -> 0.5; ratio 0.5, A<0 -> min(-0.5, -0.8) = -0.8; 1.0
    assert loss.item() == pytest.approx(-(1.2 + 0.5 - 0.8 + 1.0) / 4)
    assert frac.item() == pytest.approx(3 / 4)
    # Deterministic samples (mask False) do not enter the actor loss.
    mask = torch.tensor([True, False, False, True])
    loss_m, _ = L.ppo_actor_loss(logp, old, adv, 0.2, mask)
    assert loss_m.item() == pytest.approx(-(1.2 + 1.0) / 2)
    g = torch.zeros(4, requires_grad=True)
    L.ppo_actor_loss(g, old, adv, 0.2, mask)[0].backward()
    assert g.grad[1].item() == 0.0 and g.grad[2].item() == 0.0 and g.grad[0].item() != 0.0


def test_value_loss_clipping():
    v, old, target = torch.tensor([2.0]), torch.tensor([0.0]), torch.tensor([0.0])
    assert L.value_loss(v, old, target, None).item() == pytest.approx(4.0)
    assert L.value_loss(v, old, target, 0.2).item() == pytest.approx(4.0)  # max(unclipped, clipped)
    v2, target2 = torch.tensor([0.1]), torch.tensor([1.0])
    assert L.value_loss(v2, old, target2, 0.05).item() == pytest.approx(0.95**2)


def test_bound_loss_only_outside_the_box():
    mean = torch.tensor([[0.5, -0.9, 1.5, -3.0]])
    assert L.bound_loss(mean).item() == pytest.approx(0.25 + 4.0)


def test_gae_bootstraps_timeouts_and_not_terminations():
    gamma, lam = 0.9, 0.5
    rewards = torch.ones(3, 2)
    values = torch.full((3, 2), 0.5)
    # env 0 times out at t=1 (bootstrap from V(final_obs) = 2); env 1 falls at t=1 (its 3.0 is ignored).
    next_values = torch.tensor([[0.5, 0.5], [2.0, 3.0], [0.7, 0.7]])
    done = torch.tensor([[False, False], [True, True], [False, False]])
    terminated = torch.tensor([[False, False], [False, True], [False, False]])
    adv, ret = L.gae(rewards, values, next_values, terminated, done, gamma, lam)
    d = {(0, 0): 1 + 0.9 * 0.5 - 0.5, (1, 0): 1 + 0.9 * 2.0 - 0.5, (2, 0): 1 + 0.9 * 0.7 - 0.5,
         (1, 1): 1 - 0.5}
    expect = torch.tensor([
        [d[0, 0] + gamma * lam * d[1, 0], d[0, 0] + gamma * lam * d[1, 1]],
        [d[1, 0], d[1, 1]],  # the recursion stops at the episode boundary
        [d[2, 0], d[2, 0]],
    ])
    assert torch.allclose(adv, expect)
    assert torch.allclose(ret, adv + values)


def test_gae_without_dones_is_the_textbook_recursion():
    r = torch.tensor([[1.0], [2.0]])
    v = torch.tensor([[0.0], [0.0]])
    nv = torch.tensor([[0.0], [10.0]])
    f = torch.zeros(2, 1, dtype=torch.bool)
    adv, _ = L.gae(r, v, nv, f, f, 0.5, 1.0)
    assert adv[1, 0].item() == pytest.approx(2 + 0.5 * 10)
    assert adv[0, 0].item() == pytest.approx(1 + 0.5 * adv[1, 0].item())


def test_exploration_probabilities_and_mask():
    p = L.exploration_probs(5, 10.0)
    assert p[0].item() == pytest.approx(1 - math.exp(-10), rel=1e-6)
    assert p[-1].item() == pytest.approx(0.0, abs=1e-7)  # the last env always acts with the mean
    assert p[2].item() == pytest.approx(1 - math.exp(-5), rel=1e-6)
    assert torch.all(p[:-1] > p[1:])
    gen = torch.Generator().manual_seed(0)
    masks = torch.stack([L.exploration_mask(p, gen) for _ in range(2000)]).float().mean(0)
    assert torch.allclose(masks, p, atol=0.03)
    assert masks[-1].item() == 0.0
    assert L.exploration_probs(1).tolist() == [1.0]


def test_normalize_advantages():
    a = L.normalize_advantages(torch.tensor([1.0, 2.0, 3.0, 4.0]))
    assert a.mean().abs().item() < 1e-6 and a.std().item() == pytest.approx(1.0, rel=1e-5)


def test_adaptive_lr_and_fixed_std_gaussian_kl():
    assert L.adaptive_lr(1e-4, 0.05, 0.01, 1e-6, 1e-3) == pytest.approx(1e-4 / 1.5)  # too big a step
    assert L.adaptive_lr(1e-4, 0.001, 0.01, 1e-6, 1e-3) == pytest.approx(1.5e-4)  # too small
    assert L.adaptive_lr(1e-4, 0.01, 0.01, 1e-6, 1e-3) == 1e-4  # in band
    assert L.adaptive_lr(1e-6, 1.0, 0.01, 1e-6, 1e-3) == 1e-6 and L.adaptive_lr(1e-3, 0.0, 0.01, 1e-6, 1e-3) == 1e-3
    old = torch.zeros(2, 3)
    new = torch.tensor([[0.1, 0.0, 0.0], [0.0, 0.2, 0.0]])
    std = torch.full((3,), 0.1)
    # KL of N(0, s) to N(d, s) per dim is d^2 / (2 s^2): rows 0.5 and 2.0, mean 1.25.
    assert float(L.gaussian_kl_fixed_std(old, new, std)) == pytest.approx(1.25)
