"""The contrastive loss on hand-built embeddings, the positives of a batch, and the image tower's shapes."""


import numpy as np
import pytest
import torch

from anyskill_cli.reward.humanoid_clip import batches
from anyskill_cli.reward.humanoid_clip.model import HumanoidClip, contrastive_loss, preprocess


def test_loss_is_clip_cross_entropy_without_positives():
    g = torch.Generator().manual_seed(0)
    img = torch.nn.functional.normalize(torch.randn(5, 8, generator=g), dim=1)
    txt = torch.nn.functional.normalize(torch.randn(5, 8, generator=g), dim=1)
    scale = torch.tensor(10.0)
    logits = scale * img @ txt.T
    want = 0.5 * (torch.nn.functional.cross_entropy(logits, torch.arange(5))
                  + torch.nn.functional.cross_entropy(logits.T, torch.arange(5)))
    assert torch.allclose(contrastive_loss(img, txt, scale), want, atol=1e-6)


def test_matched_pairs_score_low_and_swapped_pairs_high():
    e = torch.eye(4)
    assert contrastive_loss(e, e, torch.tensor(50.0)) < 1e-3
    assert contrastive_loss(e, e[[1, 0, 3, 2]], torch.tensor(50.0)) > 10


def test_a_true_caption_of_another_frame_is_not_a_negative():
    # Frame 0 stands with arms down, frame 1 stands with arms up; caption 0 says "standing" (true
    # of both), caption 1 says "arms up" (true of frame 1). Plain InfoNCE treats "standing" as a
    # negative for frame 1 and its gradient lowers frame 1's similarity to it; with the positives
    # marked, it does not.
    t = torch.tensor([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])

    def pull_of_standing_on_frame_1(pos):
        img = torch.nn.functional.normalize(torch.tensor([[1.0, 0.0, 0.2], [1.0, 1.0, 0.0]]), dim=1).requires_grad_()
        contrastive_loss(img, t, torch.tensor(10.0), pos).backward()
        return float(-(img.grad[1] @ t[0]))  # > 0: a descent step raises frame 1's similarity to "standing"

    pos = torch.tensor([[1, 0], [1, 1]], dtype=torch.bool)
    assert pull_of_standing_on_frame_1(None) < -0.5
    assert pull_of_standing_on_frame_1(pos) > 0.0


def test_positives_follow_the_families_a_caption_names():
    stand_up = batches.frame_code({"whole": "stand", "arms": "overhead", "legs": None, "torso": None}, None)
    stand_down = batches.frame_code({"whole": "stand", "arms": "down", "legs": None, "torso": None}, None)
    frames = np.stack([stand_up, stand_down])
    says_stand = batches.mentions("a person standing", {"whole": "stand", "arms": "overhead"}, None)
    says_up = batches.mentions("someone with both arms raised overhead", {"whole": "stand", "arms": "overhead"}, None)
    pos = batches.positives(frames, np.stack([says_stand, says_up]))
    assert pos.tolist() == [[True, True], [True, False]]


def test_image_tower_shapes_and_size():
    m = HumanoidClip().eval()
    x = preprocess(np.zeros((3, 112, 112, 3), np.uint8))
    assert x.shape == (3, 3, 112, 112)
    f = m.encode_image(x)
    assert f.shape == (3, 256) and torch.allclose(f.norm(dim=1), torch.ones(3), atol=1e-5)
    assert sum(p.numel() for p in m.parameters()) < 2_000_000
    assert preprocess(np.zeros((2, 224, 224, 3), np.uint8)).shape[-1] == 112  # other sizes are resized


def test_augment_keeps_shape_and_content():
    rng = np.random.default_rng(0)
    img = rng.integers(0, 255, (4, 32, 32, 3), dtype=np.uint8)
    out = batches.augment(img, rng, shift=2)
    assert out.shape == img.shape and out.dtype == np.uint8
    assert abs(float(out.mean()) - float(img.mean())) < 10


@pytest.mark.parametrize("step,expect", [(0, 0.01), (9, 0.1), (10, 0.1), (110, 0.0)])
def test_learning_rate_schedule(step, expect):
    from anyskill_cli.reward.humanoid_clip.train import TrainConfig, lr_at

    cfg = TrainConfig(data="x", steps=110, warmup=10, lr=0.1)
    assert lr_at(step, cfg) == pytest.approx(expect, abs=1e-9)


def test_graded_targets_rank_a_near_miss_above_a_far_one():
    # One text, three images it is not true of but the first: with `near`, the optimum puts the
    # near miss (weight 0.5) above the far one (weight 0.01); without, both are pushed down alike.
    txt = torch.tensor([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    near = torch.tensor([[0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [0.01, 0.0, 0.0]])  # (image, text)

    def fit(near):
        img = torch.nn.Parameter(torch.eye(3) + 0.1)
        opt = torch.optim.Adam([img], lr=0.05)
        for _ in range(300):
            unit = torch.nn.functional.normalize(img, dim=1)
            loss = contrastive_loss(unit, txt, torch.tensor(10.0), None, near)
            opt.zero_grad()
            loss.backward()
            opt.step()
        sim = torch.nn.functional.normalize(img, dim=1) @ txt.T
        return sim[1, 0].item(), sim[2, 0].item()

    near_miss, far_miss = fit(near)
    assert near_miss > far_miss + 0.05
    plain = fit(torch.zeros(3, 3))
    assert abs(plain[0] - plain[1]) < 0.02
    g = torch.Generator().manual_seed(0)
    img = torch.nn.functional.normalize(torch.randn(3, 3, generator=g), dim=1)
    assert torch.allclose(contrastive_loss(img, txt, torch.tensor(10.0), None, torch.zeros(3, 3)),
                          contrastive_loss(img, txt, torch.tensor(10.0)))


def test_pose_affinity_grades_the_way_to_a_pose_and_ignores_sides():
    from anyskill_cli.reward.humanoid_clip import geometry, poses

    q = np.stack([poses.blend(t, arms="overhead") for t in (0.0, 0.2, 0.6, 1.0)]
                 + [poses.blend(1.0, arms=("overhead", "down")), poses.blend(1.0, arms=("down", "overhead")),
                    poses.blend(1.0, legs="squat")])
    desc = geometry.pose_descriptors(q)
    arms = batches.named_code({"arms": "overhead"})
    category = batches.named_code({"category": "dance"})
    codes = np.stack([arms] * 6 + [category])
    near = batches.pose_affinity(desc, np.arange(len(q)), codes, sigma=0.15)
    way_up = near[:4, 3]  # each pose on the way up against the caption of the arms-overhead frame
    assert np.all(np.diff(way_up) > 0) and way_up[-1] == pytest.approx(1.0)
    assert near[4, 5] == pytest.approx(1.0)  # right arm up against left arm up: mirror images
    assert near[6, 0] == pytest.approx(1.0)  # an arms caption does not look at the legs
    assert np.all(near[:, 6] == 0.0)  # a category alone names no pose
    # Per family: the legs graded, the arms off (only the same arms count).
    codes[6] = batches.named_code({"legs": "squat"})
    per = batches.pose_affinity(desc, np.arange(len(q)), codes, {"arms": 0.0, "legs": 0.15})
    assert per[0, 3] == 0.0 and per[3, 3] == pytest.approx(1.0) and per[4, 5] == pytest.approx(1.0)
    assert 0.0 < per[0, 6] < 0.5 and per[6, 6] == pytest.approx(1.0)
