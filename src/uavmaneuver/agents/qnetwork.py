"""A small fully connected Q-network, its Huber temporal-difference loss and Adam, for S seeds at once.

The paper's closing conjecture is that a larger maneuver set needs a deep Q-network; the design
that tests it (:mod:`uavmaneuver.agents.dqn`) holds one network per seed and trains all of a
batch's networks together. Every array here carries the seeds on its leading axis: the
parameters of S networks are one flat (S, P) array (each layer's weights and biases are
views into it), inputs are (S, B, F), outputs (S, B, A) (every function keeps its inputs' dtype:
float64 in the tests, float32 in the learner), and every product is one batched
``np.matmul`` over that axis. Each seed's numbers go through the same operations in the same
order whatever the batch holds, so a seed's training does not depend on its batch (tested).

The hyperparameters are fixed by docs/preregistration.md ("The paper's extension"):
:class:`NetworkParams` holds them, and nothing reads them from a config. numpy only.
"""

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class NetworkParams:
    """The Q-network's registered settings (docs/preregistration.md, "The paper's extension").

    hidden : widths of the ReLU hidden layers; reward_scale : bps/Hz by which rewards are divided
    in the target; huber_delta : the Huber loss's threshold (in scaled reward units); step,
    beta1, beta2, adam_epsilon : Adam's; batch : transitions per minibatch; replay : the replay
    buffer's capacity, transitions; target_period : slots between copies of the online network
    into the target network; pretrain_episodes : episodes of the enhanced variant's pre-training.
    The discount is the tabular learners' ``learning.gamma``.
    """

    hidden: tuple = (64, 64)
    reward_scale: float = 10.0
    huber_delta: float = 1.0
    step: float = 1e-3
    beta1: float = 0.9
    beta2: float = 0.999
    adam_epsilon: float = 1e-8
    batch: int = 32
    replay: int = 10_000
    target_period: int = 250
    pretrain_episodes: int = 100


def layer_sizes(n_inputs, n_actions, hidden=(64, 64)):
    """Widths of every layer, inputs first: ``(F, *hidden, A)``."""
    return (int(n_inputs), *(int(h) for h in hidden), int(n_actions))


def n_parameters(sizes):
    """P: weights and biases of a network of `sizes`."""
    return sum(a * b + b for a, b in zip(sizes[:-1], sizes[1:]))


def layers(flat, sizes):
    """The (W, b) of every layer as views into `flat` (S, P): W (S, in, out), b (S, out).

    The layout is each layer's weights (row-major, inputs by outputs) then its biases, layer by
    layer; a gradient laid out alike (:func:`backward`) updates the parameters in one operation.
    """
    out, offset = [], 0
    for fan_in, fan_out in zip(sizes[:-1], sizes[1:]):
        w = flat[:, offset:offset + fan_in * fan_out].reshape(len(flat), fan_in, fan_out)
        offset += fan_in * fan_out
        out.append((w, flat[:, offset:offset + fan_out]))
        offset += fan_out
    return out


def he_uniform(rngs, sizes, dtype=np.float64):
    """Initial parameters (S, P) of S networks, of `dtype`: each weight uniform in
    ``+- sqrt(6 / fan_in)`` (He et al.'s uniform initialisation for ReLU layers; drawn in float64),
    every bias 0; seed s draws its weights from ``rngs[s]`` alone, layer by layer, in row-major order."""
    flat = np.zeros((len(rngs), n_parameters(sizes)), dtype=dtype)
    for s, rng in enumerate(rngs):
        for w, _ in layers(flat[s:s + 1], sizes):
            limit = np.sqrt(6.0 / w.shape[1])
            w[0] = rng.uniform(-limit, limit, size=w.shape[1:])
    return flat


def forward(flat, sizes, x):
    """Q-values (S, B, A) of inputs `x` (S, B, F) under parameters `flat` (S, P), and every
    layer's input (the cache :func:`backward` needs: `x`, then each hidden layer's ReLU output):
    ReLU hidden layers, a linear output layer."""
    cache, h = [x], x
    params = layers(flat, sizes)
    for j, (w, b) in enumerate(params):
        h = np.matmul(h, w)
        h += b[:, None, :]
        if j < len(params) - 1:
            np.maximum(h, 0.0, out=h)
            cache.append(h)
    return h, cache


def backward(flat, sizes, cache, dq):
    """Gradient (S, P) of a loss with respect to the parameters, given its gradient `dq` (S, B, A)
    with respect to the outputs of :func:`forward` (whose `cache` it takes), laid out as `flat`.
    A hidden unit passes the gradient where its ReLU output is positive (where its input was)."""
    grad = np.empty_like(flat)
    params, grads = layers(flat, sizes), layers(grad, sizes)
    dz = dq
    for j in range(len(params) - 1, -1, -1):
        gw, gb = grads[j]
        np.matmul(cache[j].transpose(0, 2, 1), dz, out=gw)
        gb[:] = dz.sum(axis=1)
        if j:
            dz = np.matmul(dz, params[j][0].transpose(0, 2, 1))
            dz *= cache[j] > 0
    return grad


def huber(d, delta=1.0):
    """The Huber loss of errors `d` (any shape): ``d^2 / 2`` within `delta`, linear beyond."""
    a = np.abs(d)
    return np.where(a <= delta, 0.5 * d * d, delta * (a - 0.5 * delta))


def huber_grad(d, delta=1.0):
    """Its derivative: `d` clipped to ``[-delta, delta]``."""
    return np.clip(d, -delta, delta)


def td_targets(target_flat, sizes, rewards, next_x, gamma, scale):
    """The registered target ``r / scale + gamma max_a' Q_target(x', a')``, shape (S, B), for
    rewards (S, B) in bps/Hz and next inputs (S, B, F)."""
    q_next, _ = forward(target_flat, sizes, next_x)
    return rewards / scale + gamma * q_next.max(axis=2)


def td_loss_grad(flat, sizes, x, actions, targets, delta=1.0):
    """Mean Huber loss (S,) of ``Q(x, a) - target`` over each seed's minibatch, and its gradient
    (S, P): inputs (S, B, F), actions (S, B) int, targets (S, B)."""
    q, cache = forward(flat, sizes, x)
    seeds, rows = np.arange(len(q))[:, None], np.arange(q.shape[1])[None, :]
    d = q[seeds, rows, actions] - targets
    dq = np.zeros_like(q)
    dq[seeds, rows, actions] = huber_grad(d, delta) / d.shape[1]
    return huber(d, delta).mean(axis=1), backward(flat, sizes, cache, dq)


class Adam:
    """Adam (Kingma and Ba) on parameters (S, P), every seed's with its own moments: per step t,
    ``m = b1 m + (1 - b1) g``, ``v = b2 v + (1 - b2) g^2`` and
    ``theta -= step * m_hat / (sqrt(v_hat) + eps)`` with ``m_hat = m / (1 - b1^t)``,
    ``v_hat = v / (1 - b2^t)``."""

    def __init__(self, shape, step=1e-3, beta1=0.9, beta2=0.999, epsilon=1e-8, dtype=np.float64):
        self.m, self.v, self.t = np.zeros(shape, dtype), np.zeros(shape, dtype), 0
        self.lr, self.beta1, self.beta2, self.epsilon = step, beta1, beta2, epsilon
        # Two work arrays the step computes in, in place: (S, P) temporaries allocated afresh at
        # every step cost six times the arithmetic (benchmarks/bench_dqn.py); same operations, same order.
        self._a, self._b = np.empty(shape, dtype), np.empty(shape, dtype)

    def update(self, flat, grad):
        """One step on `flat` (S, P), in place, with gradient `grad` (S, P)."""
        self.t += 1
        a, b = self._a, self._b
        self.m *= self.beta1
        self.m += np.multiply(1.0 - self.beta1, grad, out=a)
        self.v *= self.beta2
        np.multiply(1.0 - self.beta2, grad, out=a)
        a *= grad
        self.v += a
        np.divide(self.m, 1.0 - self.beta1 ** self.t, out=a)  # m_hat
        np.divide(self.v, 1.0 - self.beta2 ** self.t, out=b)  # v_hat
        np.sqrt(b, out=b)
        b += self.epsilon
        a *= self.lr
        a /= b
        flat -= a
