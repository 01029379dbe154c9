"""The Q-network's maths against known answers: backprop against finite differences, Huber's
derivative, Adam's first step, He-uniform bounds, and a seed's numbers independent of its batch."""

import numpy as np
import pytest

from uavmaneuver.agents.qnetwork import (
    Adam,
    backward,
    forward,
    he_uniform,
    huber,
    huber_grad,
    layer_sizes,
    layers,
    n_parameters,
    td_loss_grad,
    td_targets,
)

SIZES = layer_sizes(5, 4, (7, 6))


def _batch(n_seeds=3, batch=9, seed=0):
    rng = np.random.default_rng(seed)
    flat = rng.normal(0, 0.7, (n_seeds, n_parameters(SIZES)))
    x = rng.normal(0, 1, (n_seeds, batch, SIZES[0]))
    actions = rng.integers(0, SIZES[-1], (n_seeds, batch))
    targets = rng.normal(0, 2, (n_seeds, batch))  # spread: errors on both sides of the Huber threshold
    return flat, x, actions, targets


def test_layout_covers_every_parameter_once():
    flat = np.arange(2 * n_parameters(SIZES), dtype=float).reshape(2, -1)
    seen = np.concatenate([np.concatenate([w.reshape(2, -1), b], axis=1) for w, b in layers(flat, SIZES)], axis=1)
    np.testing.assert_array_equal(seen, flat)


def test_forward_matches_a_plain_loop():
    flat, x, _, _ = _batch()
    q, _ = forward(flat, SIZES, x)
    for s in range(len(flat)):
        h = x[s]
        params = layers(flat[s:s + 1], SIZES)
        for j, (w, b) in enumerate(params):
            h = h @ w[0] + b[0]
            h = np.maximum(h, 0) if j < len(params) - 1 else h
        np.testing.assert_allclose(q[s], h, rtol=1e-12)


def test_backprop_equals_finite_differences():
    flat, x, actions, targets = _batch()
    _, grad = td_loss_grad(flat, SIZES, x, actions, targets)
    h, numeric = 1e-6, np.empty_like(flat)
    for p in range(flat.shape[1]):
        up, down = flat.copy(), flat.copy()
        up[:, p] += h
        down[:, p] -= h
        numeric[:, p] = (td_loss_grad(up, SIZES, x, actions, targets)[0]
                         - td_loss_grad(down, SIZES, x, actions, targets)[0]) / (2 * h)
    np.testing.assert_allclose(grad, numeric, rtol=1e-5, atol=1e-8)


def test_huber_and_its_derivative():
    d = np.array([-3.0, -1.0, -0.25, 0.0, 0.5, 1.0, 2.5])
    np.testing.assert_allclose(huber(d), [2.5, 0.5, 0.03125, 0.0, 0.125, 0.5, 2.0])
    np.testing.assert_allclose(huber_grad(d), [-1.0, -1.0, -0.25, 0.0, 0.5, 1.0, 1.0])
    e = np.array([-2.2, -0.4, 0.3, 1.7])
    numeric = (huber(e + 1e-6) - huber(e - 1e-6)) / 2e-6
    np.testing.assert_allclose(huber_grad(e), numeric, rtol=1e-6)
    np.testing.assert_allclose(huber_grad(np.array([-5.0, 0.2, 5.0]), delta=2.0), [-2.0, 0.2, 2.0])


def test_adam_first_and_second_steps_equal_the_formula():
    rng = np.random.default_rng(1)
    theta, g1, g2 = rng.normal(size=(2, 6)), rng.normal(size=(2, 6)), rng.normal(size=(2, 6))
    adam, p = Adam(theta.shape, step=1e-3, beta1=0.9, beta2=0.999, epsilon=1e-8), theta.copy()
    adam.update(p, g1)
    # first step: m_hat = g, v_hat = g^2, so each parameter moves by lr g / (|g| + eps)
    np.testing.assert_allclose(p, theta - 1e-3 * g1 / (np.abs(g1) + 1e-8), rtol=0, atol=1e-15)
    before = p.copy()
    adam.update(p, g2)
    m, v = 0.09 * g1 + 0.1 * g2, 0.999 * 0.001 * g1**2 + 0.001 * g2**2
    expected = before - 1e-3 * (m / (1 - 0.9**2)) / (np.sqrt(v / (1 - 0.999**2)) + 1e-8)
    np.testing.assert_allclose(p, expected, rtol=1e-12)


def test_td_target_is_scaled_reward_plus_discounted_max():
    flat, x, _, _ = _batch()
    rewards = np.arange(flat.shape[0] * x.shape[1], dtype=float).reshape(flat.shape[0], -1)
    q, _ = forward(flat, SIZES, x)
    np.testing.assert_allclose(td_targets(flat, SIZES, rewards, x, 0.9, 10.0), rewards / 10 + 0.9 * q.max(axis=2))


def test_he_uniform_bounds_zero_biases_and_per_seed_streams():
    sizes = layer_sizes(10, 27, (64, 64))
    flat = he_uniform([np.random.default_rng(s) for s in (3, 4)], sizes)
    for w, b in layers(flat, sizes):
        limit = np.sqrt(6 / w.shape[1])
        assert np.all(np.abs(w) <= limit) and np.abs(w).max() > 0.9 * limit
        assert not b.any()
    alone = he_uniform([np.random.default_rng(4)], sizes)
    np.testing.assert_array_equal(alone[0], flat[1])
    assert not np.array_equal(flat[0], flat[1])


@pytest.mark.parametrize("pick", [[0], [2], [1, 2]])
def test_a_seeds_gradient_does_not_depend_on_its_batch(pick):
    flat, x, actions, targets = _batch(n_seeds=4, batch=32)
    loss, grad = td_loss_grad(flat, SIZES, x, actions, targets)
    sub_loss, sub_grad = td_loss_grad(flat[pick], SIZES, x[pick], actions[pick], targets[pick])
    np.testing.assert_array_equal(sub_grad, grad[pick])
    np.testing.assert_array_equal(sub_loss, loss[pick])


def test_backward_of_zero_output_gradient_is_zero():
    flat, x, _, _ = _batch()
    q, cache = forward(flat, SIZES, x)
    assert not backward(flat, SIZES, cache, np.zeros_like(q)).any()
