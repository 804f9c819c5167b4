"""The Chapter 3 stage-2 learner (Algorithm 1): Q(x, a | w) = sum_j w_j Q_j*(x, a), batched over systems.

G real systems learn their own weights w [G, N] online over the same N pre-trained NAF networks
(a NAF whose members are the N virtual systems). The greedy action is (3.7)
a = (sum_j w_j P_j)^-1 sum_j w_j P_j mu_j, by one batched linear solve; the TD step (3.8)-(3.10)
with the log barrier (3.11)-(3.16) halves its rate until every w_j > 0, then w is normalised.
"""

from __future__ import annotations

import numpy as np
import torch

from .naf import NAF


class LinearQ:
    def __init__(
        self,
        basis: NAF,
        systems: int,
        alpha: float = 5e-5,
        gamma: float = 0.99,
        eta: float = 1e-7,
        eps_w: float = 1e-9,
        w0: np.ndarray | None = None,
        max_halvings: int = 60,
    ):
        self.basis, self.G, self.N = basis, systems, basis.K
        self.alpha, self.gamma, self.eta, self.eps_w, self.max_halvings = alpha, gamma, eta, eps_w, max_halvings
        self.w = (
            torch.full((systems, self.N), 1.0 / self.N, dtype=torch.float64)
            if w0 is None
            else torch.as_tensor(w0, dtype=torch.float64).expand(systems, self.N).clone()
        )
        self._cached = None  # (obs, heads) of the last state asked for
        self.fallbacks = np.zeros(systems, dtype=np.int64)  # greedy solves that fell back to sum_j w_j mu_j
        self.kept = np.zeros(systems, dtype=np.int64)  # TD steps with no positive, finite step: w kept

    @torch.no_grad()
    def _heads(self, obs: np.ndarray):
        """V [G, N], mu [G, N, m], P [G, N, m, m] of every basis function at each system's state.

        The basis networks are fixed, so the heads at a state are computed once: a step asks for
        them at x (greedy action, Q(x, a)) and at x' (target), and the next step's x is this x'.
        """
        obs = np.asarray(obs)
        if self._cached is not None and np.array_equal(self._cached[0], obs):
            return self._cached[1]
        x = self.basis.tensor(obs)[None].expand(self.N, -1, -1).contiguous()  # [N, G, obs]
        v, mu, P = self.basis.heads(x)
        heads = v.T.double(), mu.transpose(0, 1).double(), P.transpose(0, 1).double()
        self._cached = (obs.copy(), heads)
        return heads

    @torch.no_grad()
    def greedy(self, obs: np.ndarray) -> np.ndarray:
        """(3.7) for every system: [G, m]."""
        _, mu, P = self._heads(obs)
        return self._greedy(mu, P).numpy()

    def _greedy(self, mu, P):
        wP = (self.w[:, :, None, None] * P).sum(1)  # [G, m, m]
        rhs = (self.w[:, :, None, None] * P @ mu.unsqueeze(-1)).sum(1)  # [G, m, 1]
        a, info = torch.linalg.solve_ex(wP, rhs)
        bad = (info != 0) | ~torch.isfinite(a).all(dim=-1).all(dim=-1)
        if bad.any():  # a P_j that under- or overflowed (a diverged basis network): fall back to sum_j w_j mu_j
            a[bad] = (self.w[bad][:, :, None] * mu[bad]).sum(1).unsqueeze(-1)  # not in the text: counted, stored
            self.fallbacks += bad.numpy()
        return a[..., 0]

    @staticmethod
    def _basis_q(v, mu, P, a):
        d = (a[:, None, :] - mu).unsqueeze(-1)  # [G, N, m, 1]
        return v - 0.5 * (d.transpose(-1, -2) @ P @ d)[..., 0, 0]  # Q_j*(x, a): [G, N]

    def q_values(self, obs: np.ndarray, a: np.ndarray) -> np.ndarray:
        """Q_j*(x, a) for every system and basis function: [G, N]."""
        v, mu, P = self._heads(obs)
        return self._basis_q(v, mu, P, torch.as_tensor(a, dtype=torch.float64)).numpy()

    @torch.no_grad()
    def update(self, obs, action, reward, next_obs) -> np.ndarray:
        """One step of lines 11-19 of Algorithm 1 for every system; returns the TD errors delta [G]."""
        qx = torch.as_tensor(self.q_values(obs, action))  # [G, N]
        v2, mu2, P2 = self._heads(next_obs)
        a2 = self._greedy(mu2, P2)
        q_next = (self.w * self._basis_q(v2, mu2, P2, a2)).sum(1)
        delta = torch.as_tensor(reward, dtype=torch.float64) + self.gamma * q_next - (self.w * qx).sum(1)
        grad = -delta[:, None] * qx - self.eta / (self.w + self.eps_w)  # dL/dw + eta dB/dw, (3.10), (3.16)
        step = torch.full((self.G, 1), self.alpha, dtype=torch.float64)
        new = self.w - step * grad
        for _ in range(self.max_halvings):  # lines 12-18: halve until all > 0
            bad = (new <= 0).any(1) | ~torch.isfinite(new).all(1)  # a non-finite step is no step
            if not bad.any():
                break
            step[bad] *= 0.5
            new = torch.where(bad[:, None], self.w - step * grad, new)
        else:
            bad = (new <= 0).any(1) | ~torch.isfinite(new).all(1)
            new = torch.where(bad[:, None], self.w, new)  # none found: keep w (counted)
            self.kept += bad.numpy()
        self.w = new / new.sum(1, keepdim=True)  # line 19
        return delta.numpy()
