"""The controller's networks: the first layer on concatenated inputs (`networks.mlp_on_parts`)
gives the plain layer's outputs and gradients, without the input gradient of the parts that
need none."""

import pytest
import torch
from torch.utils._python_dispatch import TorchDispatchMode

from anyskill_cli.llc import networks as N


class ProductShapes(TorchDispatchMode):
    """The shape of every matrix product's result."""

    def __init__(self):
        super().__init__()
        self.shapes: list[tuple[int, ...]] = []
        self.inputs: list[tuple[tuple[int, ...], ...]] = []  # the two matrices' shapes

    def __torch_dispatch__(self, func, types, args=(), kwargs=None):
        out = func(*args, **(kwargs or {}))
        if func.__name__.startswith(("mm", "addmm")):
            self.shapes.append(tuple(out.shape))
            self.inputs.append(tuple(tuple(a.shape) for a in args if isinstance(a, torch.Tensor) and a.dim() == 2))
        return out


def build(seed: int):
    torch.manual_seed(seed)
    return {"actor": N.Actor(40, 8, [16], 6, [32, 24], 5, -2.0), "critic": N.Critic(40, 8, [32, 24]),
            "discriminator": N.Discriminator(7, 3, 8, [16], 6, [32, 24])}


def inputs(kind: str, seed: int):
    g = torch.Generator().manual_seed(seed)
    z = torch.nn.functional.normalize(torch.randn(12, 8, generator=g), dim=-1).requires_grad_(True)
    x = torch.randn(12, 3, 7, generator=g) if kind == "discriminator" else torch.randn(12, 40, generator=g)
    return x, z


@pytest.mark.parametrize("kind", ["actor", "critic", "discriminator"])
def test_outputs_and_gradients_equal_the_plain_layers(kind, monkeypatch):
    runs = []
    for split in (True, False):
        net = build(0)[kind]
        x, z = inputs(kind, 1)
        if not split:  # the plain layer: autograd's own backward through cat
            monkeypatch.setattr(N, "mlp_on_parts", lambda seq, parts: seq(torch.cat(parts, dim=-1)))
        out = net(x, z)
        loss = out.square().sum()
        params = [p for p in net.parameters()]
        grads = torch.autograd.grad(loss, params + [z])
        runs.append((out.detach(), grads))
        monkeypatch.undo()
    (out_a, g_a), (out_b, g_b) = runs
    assert torch.equal(out_a, out_b)  # the same addmm forward
    for a, b in zip(g_a, g_b):
        torch.testing.assert_close(a, b, rtol=1e-5, atol=1e-6)


def test_the_first_layer_skips_the_input_gradient_of_the_observations():
    actor = build(0)["actor"]
    x, z = inputs("actor", 1)
    with ProductShapes() as mode:
        actor(x, z).sum().backward()
    # 40 observation + 6 style columns: the plain backward would form a (12, 46) input gradient
    assert (12, 46) not in mode.shapes and (12, 6) in mode.shapes
    assert (32, 46) in mode.shapes  # the weight gradient: one product with the concatenated input
    assert actor.net[0].weight.grad is not None and z.grad is not None


def test_plain_path_when_every_input_needs_a_gradient_so_the_gradient_penalty_still_works():
    disc = build(0)["discriminator"]
    x, z = inputs("discriminator", 1)
    x.requires_grad_(True)
    (gx,) = torch.autograd.grad(disc(x, z).sum(), x, create_graph=True)
    gx.pow(2).sum().backward()  # twice differentiable: the penalty's gradient reaches the weights
    assert disc.trunk[0].weight.grad.abs().sum() > 0


def test_plain_path_without_autograd_and_under_autocast():
    actor = build(0)["actor"]
    x, z = inputs("actor", 1)
    with torch.no_grad():
        plain = actor.net(torch.cat([x, actor.style(z)], dim=-1))
        assert torch.equal(actor(x, z), plain)
    with torch.autocast("cpu", dtype=torch.bfloat16):
        out = actor(x, z)
    assert out.dtype == torch.bfloat16  # autocast's own cast inside the plain layer


def test_mismatched_pairs_share_the_windows_first_layer_and_match_two_plain_passes():
    disc = build(0)["discriminator"]
    x, z = inputs("discriminator", 1)
    x.requires_grad_(True)
    rows = torch.tensor([0, 3, 4, 4, 9])
    z_rows = torch.nn.functional.normalize(torch.randn(5, 8, generator=torch.Generator().manual_seed(2)), dim=-1)
    params = list(disc.parameters())
    results = []
    for shared in (True, False):
        if shared:
            pos, mis = disc.with_pairs(x, z, rows, z_rows)
        else:
            pos, mis = disc(x, z), disc(x.detach()[rows], z_rows)
        (gx,) = torch.autograd.grad(pos.sum(), x, create_graph=True)  # the gradient penalty's input gradient
        loss = pos.square().mean() + mis.sigmoid().mean() + gx.pow(2).sum()
        results.append((pos.detach(), mis.detach(), gx.detach(), torch.autograd.grad(loss, params + [z])))
    for a, b in zip(results[0][:3], results[1][:3]):
        torch.testing.assert_close(a, b, rtol=1e-5, atol=1e-6)
    for a, b in zip(results[0][3], results[1][3]):
        torch.testing.assert_close(a, b, rtol=1e-4, atol=1e-6)
    with ProductShapes() as mode:
        disc.with_pairs(x.detach(), z, rows, z_rows)
    width = 3 * 7 + 6  # window columns and style
    assert [m for m in mode.inputs if m[0][1] == width] == [((12, width), (width, 32))]  # the windows once


def test_no_mismatched_pairs():
    disc = build(0)["discriminator"]
    x, z = inputs("discriminator", 1)
    pos, mis = disc.with_pairs(x, z, torch.zeros(0, dtype=torch.long), z[:0])
    assert mis.shape == (0,) and torch.allclose(pos, disc(x, z))


def test_the_weight_and_style_gradients_leave_out_the_windows_input_gradient():
    """Beside a gradient penalty (windows that require a gradient), the loss's own backward to the
    parameters forms no input gradient of the wide [windows, style] input."""
    disc = build(0)["discriminator"]
    x, z = inputs("discriminator", 1)
    x.requires_grad_(True)
    rows = torch.tensor([1, 2])
    pos, mis = disc.with_pairs(x, z, rows, z[[5, 6]].detach())
    with ProductShapes() as mode:
        (pos.sum() + mis.sum()).backward(inputs=list(disc.parameters()) + [z])
    assert (12, 27) not in mode.shapes and (14, 6) in mode.shapes  # the style gradient of 12 + 2 rows, not the windows'
    assert disc.style.net[0].weight.grad.abs().sum() > 0 and z.grad.abs().sum() > 0


def test_a_penalty_on_the_first_k_windows_computes_on_k_rows_and_equals_the_plain_one():
    """`with_pairs(..., split=k)`: the same logits; a gradient penalty on the first k windows has
    the value and parameter gradients of the plain penalty on those k, and its products are on k
    rows (disc_grad_penalty_rows)."""
    disc = build(0)["discriminator"]
    x, z = inputs("discriminator", 1)
    rows = torch.tensor([0, 3, 4, 9])
    z_rows = torch.nn.functional.normalize(torch.randn(4, 8, generator=torch.Generator().manual_seed(2)), dim=-1)
    params = list(disc.parameters())
    k = 5
    results = []
    for split in (True, False):
        x_gp = x[:k].clone().requires_grad_(True)
        if split:
            pos, mis = disc.with_pairs(torch.cat([x_gp, x[k:]]), z, rows, z_rows, split=k)
        else:  # the plain passes, the penalty on the first k windows alone
            pos, mis = torch.cat([disc(x_gp, z[:k]), disc(x[k:], z[k:])]), disc(x[rows], z_rows)
        mode = ProductShapes()
        with mode:
            (gx,) = torch.autograd.grad(pos[:k].sum(), x_gp, create_graph=True)
        gp = gx.flatten(1).pow(2).sum(-1).mean()
        loss = pos.square().mean() + mis.sigmoid().mean() + gp
        results.append((pos.detach(), mis.detach(), gp.detach(), torch.autograd.grad(loss, params + [z])))
        if split:
            assert mode.shapes and all(s[0] in (k, 32, 24) for s in mode.shapes)  # k rows (or a weight's shape)
            assert not any(12 in s for s in mode.shapes)
    for a, b in zip(results[0][:3], results[1][:3]):
        torch.testing.assert_close(a, b, rtol=1e-5, atol=1e-6)
    for a, b in zip(results[0][3], results[1][3]):
        torch.testing.assert_close(a, b, rtol=1e-4, atol=1e-6)


def test_a_strided_discriminator_pairs_and_penalty_equal_plain_passes_on_the_frames_it_reads():
    """Stride 2 on 3-frame windows reads frames 0 and 2: `with_pairs` with a penalty split on whole
    windows gives the logits and penalty of plain passes on those frames alone."""
    torch.manual_seed(0)
    disc = N.Discriminator(7, 3, 8, [16], 6, [32, 24], stride=2)
    assert disc.trunk[0].in_features == 2 * 7 + 6
    x, z = inputs("discriminator", 1)
    rows, k = torch.tensor([0, 3, 4, 9]), 5
    z_rows = torch.nn.functional.normalize(torch.randn(4, 8, generator=torch.Generator().manual_seed(2)), dim=-1)
    x_gp = x[:k].clone().requires_grad_(True)
    pos, mis = disc.with_pairs(torch.cat([x_gp, x[k:]]), z, rows, z_rows, split=k)
    (gx,) = torch.autograd.grad(pos[:k].sum(), x_gp)
    read = x[:, [0, 2]]
    r_gp = read[:k].clone().requires_grad_(True)
    plain = torch.cat([disc(r_gp, z[:k]), disc(read[k:], z[k:])])
    (gr,) = torch.autograd.grad(plain[:k].sum(), r_gp)
    torch.testing.assert_close(pos, plain, rtol=1e-5, atol=1e-6)
    torch.testing.assert_close(mis, disc(read[rows], z_rows), rtol=1e-5, atol=1e-6)
    torch.testing.assert_close(gx[:, [0, 2]], gr, rtol=1e-5, atol=1e-6)
    assert torch.equal(gx[:, 1], torch.zeros_like(gx[:, 1]))  # the frame not read has no gradient
