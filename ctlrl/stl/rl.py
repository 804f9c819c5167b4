"""The STL pieces an RL environment needs: tau, the STL rewards, flags and their updates.

For a task Phi = G[0,Te] phi or F[0,Te] phi (Def. 5.1), tau = hrz(phi) + 1 and the agent sees
windows x^tau of the last tau states. ``STLMonitor`` keeps those windows for a batch of
environments and gives, every step and without a Python loop over the batch, the per-window
robustness, the STL reward (5.15)/(5.16) and the transformed flags (5.19) with their one-step
updates (5.20)-(5.23).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .formula import _COMPARE, And, Formula, Not, Or, Predicate, STLError, Temporal


# -- task structure ---------------------------------------------------------------------------
@dataclass(frozen=True)
class SubFormula:
    """phi_i = G[ts,te] varphi_i or F[ts,te] varphi_i with varphi_i free of temporal operators."""

    op: str
    ts: int
    te: int
    body: Formula

    @property
    def formula(self) -> Temporal:
        return Temporal(self.op, self.ts, self.te, self.body)


@dataclass(frozen=True)
class Task:
    """Phi = outer[0, Te] inner, with tau = hrz(inner) + 1 (Def. 5.1)."""

    phi: Temporal
    inner: Formula
    outer: str
    Te: int
    tau: int
    subformulae: tuple[SubFormula, ...]

    @property
    def extra_past_states(self) -> int:
        """te_max - te_min: how many past states a pre-processed state must keep besides the
        latest for the flags to stay Markov when some sub-formula ends before tau - 1 (Table 5.1)."""
        te = [s.te for s in self.subformulae]
        return max(te) - min(te)

    @property
    def T(self) -> int:
        """Last time index of a trajectory that decides Phi: T = Te + tau - 1 (states 0..T)."""
        return self.Te + self.tau - 1


def task(phi: Formula) -> Task:
    """Split Phi into its parts; it must have the shape of (5.1)."""
    if not (isinstance(phi, Temporal) and phi.a == 0):
        raise STLError(f"a task must be G[0,Te] phi or F[0,Te] phi (5.1), got {phi}")
    subs = []

    def collect(node):
        if isinstance(node, (And, Or)):
            collect(node.left)
            collect(node.right)
        elif isinstance(node, Temporal) and not node.child.is_temporal:
            subs.append(SubFormula(node.op, node.a, node.b, node.child))
        else:
            raise STLError(
                f"the inner formula must combine sub-formulae G[ts,te] / F[ts,te] of non-temporal "
                f"formulae with & and | (5.1); {node} does not fit"
            )

    collect(phi.child)
    return Task(phi, phi.child, phi.op, phi.b, phi.child.horizon + 1, tuple(subs))


# -- rewards --------------------------------------------------------------------------------------
def indicator(rho):
    """1(rho) of (5.9): 1 where rho >= 0, else 0."""
    return (np.asarray(rho) >= 0).astype(float)


def stl_reward(rho, outer: str, beta: float):
    """R_STL of (5.15)/(5.16): -exp(-beta 1(rho)) for Phi = G[0,Te].., exp(beta 1(rho)) for F[0,Te].."""
    one = indicator(rho)
    return -np.exp(-beta * one) if outer == "G" else np.exp(beta * one)


def normalised_stl_reward(rho, beta: float):
    """exp(beta 1(rho)) / exp(beta): the STL reward of the Phi2 experiment (Ch. 6), in (0, 1]."""
    return np.exp(beta * (indicator(rho) - 1.0))


def lse_min(y, beta: float, axis: int = -1):
    """-(1/beta) log sum exp(-beta y): the smooth minimum (5.11), computed stably."""
    y = np.asarray(y, dtype=float)
    m = y.min(axis=axis, keepdims=True)
    return np.squeeze(m, axis) - np.log(np.exp(-beta * (y - m)).sum(axis=axis)) / beta


def lse_max(y, beta: float, axis: int = -1):
    """(1/beta) log sum exp(beta y): the smooth maximum (5.12)."""
    return -lse_min(-np.asarray(y, dtype=float), beta, axis)


def task_robustness(window_rho, outer: str, axis: int = -1):
    """rho(x_{0:T}, Phi) from the per-window robustness rho(x^tau_t, phi), t = tau-1..T (5.7)."""
    window_rho = np.asarray(window_rho)
    return window_rho.min(axis=axis) if outer == "G" else window_rho.max(axis=axis)


# -- flags ------------------------------------------------------------------------------------------
def flag_values(sub: SubFormula, sat: np.ndarray) -> np.ndarray:
    """f^i of (5.17) (G) or (5.18) (F) from the window's satisfaction of varphi_i.

    ``sat`` [..., tau] holds x^tau[l] |= varphi_i for l = 0..tau-1; the result is in
    (0, 1] or -inf (max of the empty set).
    """
    seg = sat[..., sub.ts : sub.te + 1]
    width = sub.te - sub.ts + 1
    if sub.op == "F":  # the latest l in [ts, te] with x[l] |= varphi: (l - ts + 1) / width
        hit = seg.any(axis=-1)
        last = width - 1 - np.argmax(seg[..., ::-1], axis=-1)
        return np.where(hit, (last + 1) / width, -np.inf)
    # G: the longest run of satisfaction ending at te: (te - l + 1) / width for the earliest such l
    run = np.argmin(np.concatenate([seg[..., ::-1], np.zeros(seg.shape[:-1] + (1,), bool)], axis=-1), axis=-1)
    return np.where(run > 0, run / width, -np.inf)


def transform_flags(f):
    """(5.19): f - 1/2, or -1/2 where f = -inf."""
    f = np.asarray(f, dtype=float)
    return np.where(np.isneginf(f), -0.5, f - 0.5)


def update_flags(fhat, entering_sat, subs) -> np.ndarray:
    """One step of (5.20)-(5.23) for every sub-formula: fhat [..., M], entering_sat [..., M].

    ``entering_sat[..., i]`` is whether the state that enters phi_i's window [ts, te] after the
    shift satisfies varphi_i: the new state x' when te = tau - 1 (5.20)/(5.21), else
    x^tau[te + 1] (5.22)/(5.23). The step is 1/(te - ts + 1) in both cases; the text's
    1/(tau - t_e^i) in (5.20) is OCR for 1/(tau - t_s^i), which is the same number.
    """
    step = np.array([1.0 / (s.te - s.ts + 1) for s in subs])
    is_g = np.array([s.op == "G" for s in subs])
    g_next = np.where(entering_sat, np.minimum(fhat + step, 0.5), -0.5)
    f_next = np.where(entering_sat, 0.5, np.maximum(fhat - step, -0.5))
    return np.where(is_g, g_next, f_next)


# -- the batched monitor ---------------------------------------------------------------------------
def _state_fn(node: Formula, index: dict, boolean: bool):
    """Compile a non-temporal formula into f(margins [B, P] of one state) -> [B] (one numpy op a node)."""
    if isinstance(node, Predicate):
        i, op = index[node], node.op
        if boolean:
            cmp = _COMPARE[op]
            return lambda m: cmp(m[:, i], 0.0)
        return (lambda m: -m[:, i]) if node.upper else (lambda m: m[:, i])
    if isinstance(node, Not):
        f = _state_fn(node.child, index, boolean)
        return (lambda m: ~f(m)) if boolean else (lambda m: -f(m))
    if isinstance(node, (And, Or)):
        fl, fr = _state_fn(node.left, index, boolean), _state_fn(node.right, index, boolean)
        comb = np.minimum if isinstance(node, And) else np.maximum
        return lambda m: comb(fl(m), fr(m))
    raise STLError(f"{node} is temporal; expected a formula over one state")


def _combine_fn(node: Formula, subs: tuple[SubFormula, ...]):
    """Compile the inner formula's &/| over its sub-formulae into f(values [B, M]) -> [B]."""
    if isinstance(node, Temporal):
        j = [s.formula for s in subs].index(node)
        return lambda v: v[:, j]
    fl, fr = _combine_fn(node.left, subs), _combine_fn(node.right, subs)
    comb = np.minimum if isinstance(node, And) else np.maximum
    return lambda v: comb(fl(v), fr(v))


def _closed(node: Formula) -> bool:
    """No negation and no strict comparison: then x |= node exactly when its robustness >= 0."""
    return all(not isinstance(n, Not) and not (isinstance(n, Predicate) and n.op in ("<", ">")) for n in node.walk())


class STLMonitor:
    """The last tau states of B environments, with the STL reward and the flags kept incrementally.

    Every pushed state is reduced at once to the robustness and the satisfaction of each
    sub-formula body varphi_i ([B, M]); these are kept for the last tau states in buffers
    [B, M, 2 tau] (each state written at i and i + tau, so the window, oldest first, is always
    the contiguous slice [i+1, i+1+tau) of the last axis: no copy per step, and the window
    reductions run along contiguous memory). ``reset`` fills the window with x0 (the Remark of
    Sec. 5.3: x_{<0} = x_0).

    Per step the cost is a handful of numpy calls: bodies that are conjunctions of predicates are
    one product and one ``minimum.reduceat``, sub-formulae with the same interval and operator are
    reduced together, the window's robustness is kept until the next push or reset, the
    satisfaction of closed bodies is read off the robustness (no second buffer), and when every
    sub-formula ends at tau - 1 the state entering its window is the pushed one (no gather).
    """

    def __init__(self, phi: Formula, batch: int, beta: float = 100.0):
        self.task = task(phi)
        self.tau, self.beta, self.batch = self.task.tau, float(beta), batch
        subs = self.task.subformulae
        preds = phi.predicates()
        index = {p: i for i, p in enumerate(preds)}
        self._coef = np.array([p.coef for p in preds]).T
        self._const = np.array([p.const for p in preds])
        rob_fns = [_state_fn(s.body, index, False) for s in subs]
        sat_fns = [None if _closed(s.body) else _state_fn(s.body, index, True) for s in subs]
        self._bodies = list(zip(rob_fns, sat_fns))
        self._all_closed = all(g is None for g in sat_fns)
        self._box = None  # every body a conjunction of predicates: rob = min over its predicates' robustness
        if all(isinstance(n, (And, Predicate)) for s in subs for n in s.body.walk()):
            cols = [[index[p] for p in s.body.predicates()] for s in subs]
            flat_cols = [c for group in cols for c in group]
            signs = np.array([-1.0 if preds[c].upper else 1.0 for c in flat_cols])
            offsets = np.cumsum([0] + [len(group) for group in cols[:-1]])
            self._box = (self._coef[:, flat_cols] * signs, self._const[flat_cols] * signs, offsets)
        self._combine = _combine_fn(self.task.inner, subs)
        groups: dict = {}
        for j, s in enumerate(subs):
            groups.setdefault((s.ts, s.te + 1, np.minimum if s.op == "G" else np.maximum), []).append(j)
        self._groups = [
            (a, b, red, slice(None) if cols == list(range(len(subs))) else np.array(cols))
            for (a, b, red), cols in groups.items()
        ]
        self._te = np.array([s.te for s in subs])
        self._cols = np.arange(len(subs))
        self._newest = bool(np.all(self._te == self.tau - 1))
        self._step = np.array([1.0 / (s.te - s.ts + 1) for s in subs])
        self._is_g = np.array([s.op == "G" for s in subs])
        self._ops = "G" if self._is_g.all() else "F" if not self._is_g.any() else "GF"
        self._signed_step = np.where(self._is_g, self._step, -self._step)
        self._rewards = stl_reward(np.array([-1.0, 1.0]), self.task.outer, self.beta)  # (unsat, sat)
        self.rob = np.zeros((batch, len(subs), 2 * self.tau))
        self.sat = None if self._all_closed else np.zeros((batch, len(subs), 2 * self.tau), dtype=bool)
        self.i = self.tau - 1
        self.fhat = np.zeros((batch, len(subs)))
        self._rho = None

    def _body_values(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        x = np.asarray(x, dtype=float)
        m = None if self._box is not None and self._all_closed else x @ self._coef + self._const
        if self._box is not None:
            coef, const, offsets = self._box
            rob = np.minimum.reduceat(x @ coef + const, offsets, axis=1)
        else:
            rob = np.stack([f(m) for f, _ in self._bodies], -1)
        if self._all_closed:
            return rob, rob >= 0
        sat = np.stack([rob[:, j] >= 0 if g is None else g(m) for j, (_, g) in enumerate(self._bodies)], -1)
        return rob, sat

    def _window(self, buf: np.ndarray) -> np.ndarray:
        return buf[:, :, self.i + 1 : self.i + 1 + self.tau]

    def _window_sat(self) -> np.ndarray:
        return self._window(self.rob) >= 0 if self.sat is None else self._window(self.sat)

    def reset(self, x0: np.ndarray, mask: np.ndarray | None = None) -> np.ndarray:
        """Fill the window of every environment (or those where ``mask``) with x0 [B, n]; returns fhat."""
        sel = slice(None) if mask is None else np.asarray(mask, bool)
        rob, sat = self._body_values(x0)
        self.rob[sel] = rob[sel][:, :, None]
        if self.sat is not None:
            self.sat[sel] = sat[sel][:, :, None]
        window = self._window_sat()[sel]
        f = np.stack([flag_values(s, window[:, j]) for j, s in enumerate(self.task.subformulae)], -1)
        self.fhat[sel] = transform_flags(f)
        self._rho = None
        return self.fhat

    def robustness(self) -> np.ndarray:
        """rho(x^tau, phi) of the current window for every environment: [B] (do not write to it)."""
        if self._rho is None:
            lo = self.i + 1
            if len(self._groups) == 1:
                a, b, red, _ = self._groups[0]
                values = red.reduce(self.rob[:, :, lo + a : lo + b], axis=-1)
            else:
                values = np.empty(self.fhat.shape)
                for a, b, red, cols in self._groups:
                    values[:, cols] = red.reduce(self.rob[:, cols, lo + a : lo + b], axis=-1)
            self._rho = self._combine(values)
        return self._rho

    def reward(self) -> np.ndarray:
        """R_STL (5.16) of the current window: [B]."""
        return np.where(self.robustness() >= 0, self._rewards[1], self._rewards[0])

    def push(self, x: np.ndarray) -> np.ndarray:
        """Shift every window by one state x [B, n] (Def. 5.1's transition); returns the new fhat."""
        rob, sat = self._body_values(x)
        self.i = (self.i + 1) % self.tau
        self.rob[:, :, self.i] = rob
        self.rob[:, :, self.i + self.tau] = rob
        if self.sat is not None:
            self.sat[:, :, self.i] = sat
            self.sat[:, :, self.i + self.tau] = sat
        self._rho = None
        # the state entering phi_i's window [ts, te] is the new window's index te: (5.20)-(5.23)
        if self._newest:
            entering = sat
        elif self.sat is None:
            entering = self.rob[:, self._cols, self.i + 1 + self._te] >= 0
        else:
            entering = self.sat[:, self._cols, self.i + 1 + self._te]
        if self._ops == "F":  # (5.21)/(5.23)
            self.fhat = np.where(entering, 0.5, np.maximum(self.fhat - self._step, -0.5))
        elif self._ops == "G":  # (5.20)/(5.22)
            self.fhat = np.where(entering, np.minimum(self.fhat + self._step, 0.5), -0.5)
        else:  # G steps up while satisfied, F down while not; otherwise each restarts at entering - 1/2
            moved = np.minimum(np.maximum(self.fhat + self._signed_step, -0.5), 0.5)
            self.fhat = np.where(entering == self._is_g, moved, entering - 0.5)
        return self.fhat

    def step(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The reward of the window before the step (Algorithm 4), then push x: (reward, fhat)."""
        r = self.reward()
        return r, self.push(x)
