"""The Lagrange multiplier kappa of the tau-CMDP (Sec. 6.4), one per member, for every Lagrangian agent.

``gradient`` is the text's update: kappa = exp(log kappa), the loss kappa (Q_s(z0, a0) - l_STL) over a
mini-batch of initial states descended by Adam in log kappa ((6.11)/(6.17)), the critic term detached.
``pid`` is beyond the dissertation: the PID Lagrangian of Stooke, Achiam and Abbeel (2020, "Responsive
Safety in Reinforcement Learning by PID Lagrangian Methods", Algorithm 2) with the violation
Delta = l_STL - Q_s(z0, a0) (the STL value short of its threshold):

    I <- max(0, I + Delta),  kappa = max(0, K_P Delta + K_I I + K_D max(0, Delta - Delta_prev)),

where I starts at kappa0 / K_I (so kappa starts at kappa0) and Delta_prev is the previous update's
violation. kappa = 0 is kept as log kappa = log(1e-8) (exp: 1e-8), the agents read exp(log kappa).
"""

from __future__ import annotations

import math

import torch

from .optim import BatchedAdam

KAPPA_FLOOR = 1e-8


class Multiplier:
    """kappa for K members: ``log_kappa`` [K] (what the agents read and checkpoints keep) and its update."""

    def __init__(self, K: int, lag, device: str):
        self.lag = lag
        kappa0 = lag.kappa0 if lag else 1.0
        self.log_kappa = torch.full((K,), math.log(kappa0), device=device, requires_grad=True)
        self.opt = BatchedAdam([self.log_kappa], lag.kappa_lr if lag else 0.0)
        pid = bool(lag) and lag.multiplier == "pid"
        self.integral = torch.full((K,), kappa0 / lag.kappa_ki if pid else 0.0, device=device)
        self.previous = torch.zeros(K, device=device)

    def attach(self, agent) -> tuple[str, ...]:
        """Give ``agent`` the tensors a checkpoint keeps (updated in place here) and their names."""
        agent.log_kappa, agent.kappa_opt = self.log_kappa, self.opt
        if self.lag and self.lag.multiplier == "pid":
            agent.kappa_integral, agent.kappa_previous = self.integral, self.previous
            return "log_kappa", "kappa_integral", "kappa_previous"
        return ("log_kappa",)

    def update(self, q_s: torch.Tensor) -> torch.Tensor:
        """One update from the members' mean Q_s over the initial-state batch [K] (detached); returns the loss
        (gradient) or the violation Delta (pid) per member."""
        lag = self.lag
        if lag.multiplier == "pid":
            delta = lag.l_stl - q_s
            self.integral.copy_((self.integral + delta).clamp(min=0.0))
            kappa = (
                lag.kappa_kp * delta
                + lag.kappa_ki * self.integral
                + lag.kappa_kd * (delta - self.previous).clamp(min=0.0)
            ).clamp(min=KAPPA_FLOOR)
            self.previous.copy_(delta)
            with torch.no_grad():
                self.log_kappa.copy_(kappa.log())
            return delta
        loss = self.log_kappa.exp() * (q_s - lag.l_stl)
        self.opt.zero_grad()
        loss.sum().backward()
        self.opt.step()
        return loss.detach()
