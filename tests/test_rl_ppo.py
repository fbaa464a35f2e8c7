"""PPO's loss functions on hand-built tensors (anyskill_cli.rl.ppo)."""

from __future__ import annotations

import math

import pytest
import torch

from anyskill_cli.rl import ppo as L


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


def test_rollout_threads_gives_torch_one_thread_on_the_cpu_and_restores_the_count():
    from anyskill_cli.rl.threads import rollout_threads

    before = torch.get_num_threads()
    torch.set_num_threads(2)
    try:
        with rollout_threads(torch.device("cpu")):
            assert torch.get_num_threads() == 1
        assert torch.get_num_threads() == 2
        with pytest.raises(RuntimeError), rollout_threads(torch.device("cpu")):
            raise RuntimeError("a rollout that fails")
        assert torch.get_num_threads() == 2
        with rollout_threads(torch.device("meta")):  # another device: the CPU's threads are left alone
            assert torch.get_num_threads() == 2
    finally:
        torch.set_num_threads(before)
