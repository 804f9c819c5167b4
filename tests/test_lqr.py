"""The classical baseline: plant (3.14), reward (3.2), DARE and its gain."""

import math

import numpy as np
import pytest
import scipy.linalg

from ctlrl.agents.lqr import lqr_gain, solve_dare
from ctlrl.systems import xi_pendulum as plant


def test_step_matches_hand_computation():
    x = np.array([[0.3, -0.2]])
    xi = np.array([[0.4, 16.0]])
    nx = plant.step(x, np.array([0.5]), xi)
    d = 2**-4
    assert nx[0, 0] == pytest.approx(0.3 + d * -0.2)
    assert nx[0, 1] == pytest.approx(-0.2 + d * (9.81 * math.sin(0.3) - 0.4 * -0.2 + 16.0 * 0.5))


def test_angle_wraps_and_reward_is_3_2():
    x = plant.step(np.array([[math.pi - 0.01, 1.0]]), np.array([0.0]), np.array([[0.0, 5.0]]))
    assert -math.pi < x[0, 0] < 0  # crossed pi, wrapped to the negative side
    assert plant.reward(np.array([[1.0, 2.0]]), np.array([0.5]))[0] == pytest.approx(-(1 + 0.1 * 4) - 10 * 0.25)


def test_batched_step_equals_one_at_a_time():
    rng = np.random.default_rng(1)
    x, a = rng.normal(size=(7, 2)), rng.uniform(-1, 1, 7)
    xi = np.column_stack([rng.uniform(0, 1, 7), rng.uniform(5, 50, 7)])
    batched = plant.step(x, a, xi)
    single = np.vstack([plant.step(x[i : i + 1], a[i : i + 1], xi[i : i + 1]) for i in range(7)])
    np.testing.assert_array_equal(batched, single)


def test_dare_matches_scipy_and_stabilises_the_linearised_plant():
    xi = np.array([[0.05, 5.5], [0.5, 27.5], [0.95, 49.5]])
    A, B = plant.linearised(xi)
    Q, R = plant.R1, np.array([[plant.R2]])
    P = solve_dare(A, B, Q, R)
    K = lqr_gain(A, B, Q, R)
    for i in range(len(xi)):
        np.testing.assert_allclose(P[i], scipy.linalg.solve_discrete_are(A[i], B[i], Q, R), rtol=1e-8)
        assert np.max(np.abs(np.linalg.eigvals(A[i] - B[i] @ K[i]))) < 1.0
