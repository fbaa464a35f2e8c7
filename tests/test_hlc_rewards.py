"""The high-level policy's reward variants and early-termination rules on hand-built tensors."""

from __future__ import annotations

import math

import pytest
import torch
from torch.nn.functional import normalize

from anyskill_cli.hlc import rewards as R


def _unit(*rows):
    return normalize(torch.tensor(rows, dtype=torch.float32), dim=-1)


def test_similarity_is_the_cosine_per_frame_and_env():
    feats = torch.stack([_unit([1, 0], [0, 1]), _unit([1, 1], [1, 0])])  # (F=2, N=2, D=2)
    text = _unit([1, 0], [0, 1])
    sim = R.similarity(feats, text)
    assert sim.shape == (2, 2)
    torch.testing.assert_close(sim, torch.tensor([[1.0, 1.0], [math.sqrt(0.5), 0.0]]))


def test_latent_terms_reward_being_on_an_encoded_window():
    bank = _unit([1, 0, 0], [0, 1, 0])
    z = _unit([1, 0, 0], [0, 0, 1])
    torch.testing.assert_close(R.latent_match(z, bank), torch.tensor([1.0, 0.5]))  # (cos + 1) / 2
    d = R.latent_distance_reward(z, bank)
    assert d[0].item() == pytest.approx(1.0) and d[1].item() == pytest.approx(math.exp(-4 * math.sqrt(2)), rel=1e-5)


def test_vlmrm_is_the_cosine_at_alpha_0_and_ignores_the_orthogonal_part_at_alpha_1():
    g, b = _unit([1, 0, 0]), _unit([0, 1, 0])
    s = _unit([1, 1, 1])[None]  # (F=1, N=1, D)
    assert R.vlmrm(s, g, b, 0.0).item() == pytest.approx(float((s[0] * g).sum()), rel=1e-6)
    # alpha 1: only the component along g - b counts; moving s along z (orthogonal to g - b) changes nothing.
    s2 = _unit([1, 1, -1])[None]
    assert R.vlmrm(s, g, b, 1.0).item() == pytest.approx(R.vlmrm(s2, g, b, 1.0).item(), rel=1e-6)
    assert R.vlmrm(g[None], g, b, 1.0).item() == pytest.approx(1.0)


def test_clip_s_avgpool_and_velocity():
    torch.testing.assert_close(R.clip_s(torch.tensor([-0.2, 0.3]), 2.5), torch.tensor([0.0, 0.75]))
    hist = torch.stack([_unit([1, 0]), _unit([0, 1])])  # two frames, one env
    assert R.avgpool_similarity(hist, _unit([1, 1])).item() == pytest.approx(1.0)  # the mean points at (1, 1)
    v = torch.tensor([[1.0, 0.0], [0.0, 1.0]])
    h = torch.tensor([[1.0, 0.0], [1.0, 0.0]])
    r = R.velocity_reward(v, h, 1.0)
    assert r[0].item() == pytest.approx(1.0) and r[1].item() == pytest.approx(math.exp(-0.25))


def test_early_termination_rules():
    assert R.head_down(torch.tensor([0.1, 0.2]), 0.15).tolist() == [True, False]
    count = torch.zeros(3, dtype=torch.long)
    prev = torch.tensor([0.5, 0.5, 0.5])
    fresh = torch.tensor([False, False, True])
    count = R.count_decreases(prev, torch.tensor([0.4, 0.6, 0.1]), count, fresh)
    assert count.tolist() == [1, 0, 0]  # a decrease counts; a rise resets; a fresh episode has no previous value
    seq = [0.9 - 0.01 * i for i in range(10)]
    c = torch.zeros(1, dtype=torch.long)
    for a, b in zip(seq, seq[1:]):
        c = R.count_decreases(torch.tensor([a]), torch.tensor([b]), c, torch.tensor([False]))
    assert c.item() == 9
    assert R.decrease_stop(torch.tensor([8, 8, 7]), 8, 0.8, torch.tensor([0.5, 0.9, 0.0])).tolist() == [True, False, False]


@pytest.mark.parametrize("variant", ["cosine", "published", "avgpool"])
def test_similarity_offset_shifts_the_image_term_and_nothing_else(variant):
    from anyskill_cli.hlc.config import TrainHLCConfig
    from anyskill_cli.hlc.trainer import HLCTrainer

    g = torch.Generator().manual_seed(0)
    feats = normalize(torch.randn(1, 4, 8, generator=g), dim=-1)  # (frames, envs, D)
    z = normalize(torch.randn(4, 6, generator=g), dim=-1)

    def reward(offset):
        t = HLCTrainer.__new__(HLCTrainer)  # only the reward's own state
        t.cfg = TrainHLCConfig(reward=variant, similarity_offset=offset, avgpool_frames=1)
        t.text_feat = normalize(torch.randn(1, 8, generator=torch.Generator().manual_seed(1)), dim=-1)
        t.text_id = torch.zeros(4, dtype=torch.long)
        t.hist, t.hist_n = torch.zeros(1, 4, 8), torch.zeros(4, dtype=torch.long)
        t.bank = normalize(torch.randn(5, 6, generator=torch.Generator().manual_seed(2)), dim=-1)
        return t._reward(feats, z, None)

    (r0, t0, s0), (r1, t1, s1) = reward(0.0), reward(1.0)
    w = 0.4 if variant == "published" else 0.8  # the published term is 0.5 * 0.8 * similarity
    assert torch.allclose(t1["clip"] - t0["clip"], torch.full((4,), w)) and torch.allclose(r1 - r0, torch.full((4,), w))
    assert torch.equal(t1["latent"], t0["latent"]) and torch.equal(s1, s0)  # the termination rule sees the raw similarity
