"""The authors' published Chapter 3 networks as stage-1 source: checked, converted, and equal to theirs."""

import shutil

import numpy as np
import pytest
import torch
import torch.nn.functional as F

from ctlrl.agents.naf import NAF
from ctlrl.algorithms.chapter3 import AUTHORS_FILES
from ctlrl.algorithms.train import NAFAlgorithm
from ctlrl.jobs.chapter3 import AUTHORS_DIR, published_network


def _their_forward(state: dict, x: torch.Tensor):
    """Their NAF_Network.forward (CDQL_with_Sim, Control_Policy_Plot/network.py) for one action: mu, V, P."""
    h = x
    for i in range(1, 5):
        h = F.relu(F.linear(h, state[f"linear{i}.weight"], state[f"linear{i}.bias"]))
    v = F.linear(h, state["V.weight"], state["V.bias"])[:, 0]
    mu = torch.tanh(F.linear(h, state["mu.weight"], state["mu.bias"]))[:, 0]
    L = torch.exp(F.linear(h, state["L.weight"], state["L.bias"]))[:, 0]  # 1 x 1: only the exponentiated diagonal
    return mu, v, L * L


@pytest.mark.parametrize("file", AUTHORS_FILES)
def test_a_converted_network_computes_what_the_authors_network_computes(file):
    theirs = torch.load(AUTHORS_DIR / file, weights_only=True)
    net = NAF([0], 3, 1, NAFAlgorithm.hyperparams(hidden=[128] * 4))
    net.net.load_state_dict(published_network(file))
    g = torch.Generator().manual_seed(0)
    states = torch.stack([torch.rand(256, generator=g) * 2 * np.pi - np.pi, torch.rand(256, generator=g) * 16 - 8], 1)
    obs = torch.stack([torch.sin(states[:, 0]), torch.cos(states[:, 0]), states[:, 1]], 1)
    v, mu, P = net.heads(obs[None])
    mu_t, v_t, p_t = _their_forward(theirs, obs)
    torch.testing.assert_close(mu[0, :, 0], mu_t, rtol=1e-5, atol=1e-6)
    torch.testing.assert_close(v[0], v_t, rtol=1e-5, atol=1e-4)
    torch.testing.assert_close(P[0, :, 0, 0], p_t, rtol=1e-5, atol=1e-6)


def test_a_file_that_is_not_the_authors_is_refused(tmp_path):
    for f in AUTHORS_DIR.iterdir():
        shutil.copy(f, tmp_path / f.name)
    data = bytearray((tmp_path / "weight_3.pth").read_bytes())
    data[-10] ^= 1
    (tmp_path / "weight_3.pth").write_bytes(bytes(data))
    with pytest.raises(ValueError, match=r"weight_3\.pth: SHA-256 .* does not match SHA256SUMS"):
        published_network("weight_3.pth", tmp_path)
    assert published_network("weight_2.pth", tmp_path)["layers.4.weight"].shape == (1, 128, 3)
