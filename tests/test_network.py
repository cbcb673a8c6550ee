"""network.py against an independent computation and §3.2/§4.3's numbers."""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import network
from network import Architecture, Network, PERCEPTRON, RECURRENT

unit = st.floats(0.0, 1.0)
weight = st.floats(-10.0, 10.0)


def params_for(arch, seed):
    rng = np.random.default_rng(seed)
    return [rng.uniform(lo, hi) for lo, hi in arch.ranges()]


def test_parameter_counts_of_the_paper():
    assert PERCEPTRON.n_params == 144          # §3.2: 15 x 9 weights + 9 biases
    assert RECURRENT.n_params == 149           # §4.3: 80 + 16 + 4 + 4 + 36 + 9
    assert Architecture(20, 4, direct=True).n_params == 149 + 180
    assert sum(1 for r in RECURRENT.ranges() if r == network.TAU_RANGE) == 4


def sigmoid(a):
    return 1.0 / (1.0 + math.exp(-a))


@given(st.integers(0, 2**32 - 1), st.lists(unit, min_size=15, max_size=15))
def test_perceptron_is_the_weighted_sum_and_logistic(seed, sensors):
    """Against plain loops: motor j = logistic(b_j + sum_i w_ji s_i), weights row by row."""
    p = params_for(PERCEPTRON, seed)
    expected = [sigmoid(p[135 + j] + sum(p[15 * j + i] * sensors[i] for i in range(15)))
                for j in range(9)]
    assert Network(PERCEPTRON, p).step(sensors) == pytest.approx(expected, rel=1e-12, abs=1e-12)


def recurrent_by_loops(p, sensor_seq):
    """An independent, loop-by-loop Equation 1 with SPEC's update order."""
    o = [0.0] * 4
    outs = []
    for s in sensor_seq:
        a = [p[96 + j] + sum(p[20 * j + i] * s[i] for i in range(20))
             + sum(p[80 + 4 * j + k] * o[k] for k in range(4)) for j in range(4)]
        o = [p[100 + j] * o[j] + (1 - p[100 + j]) * sigmoid(a[j]) for j in range(4)]
        outs.append([sigmoid(p[140 + m] + sum(p[104 + 4 * m + j] * o[j] for j in range(4)))
                     for m in range(9)])
    return outs


@settings(max_examples=30)
@given(st.integers(0, 2**32 - 1), st.lists(st.lists(unit, min_size=20, max_size=20), min_size=1, max_size=5))
def test_recurrent_against_loops(seed, sensor_seq):
    p = params_for(RECURRENT, seed)
    net = Network(RECURRENT, p)
    got = [net.step(s) for s in sensor_seq]
    for g, e in zip(got, recurrent_by_loops(p, sensor_seq)):
        assert g == pytest.approx(e, rel=1e-9, abs=1e-12)


def test_reset_zeroes_the_internal_state():
    p = params_for(RECURRENT, 3)
    net = Network(RECURRENT, p)
    first = net.step([0.5] * 20)
    net.step([1.0] * 20)
    net.reset()
    assert list(net.hidden) == [0.0] * 4
    assert net.step([0.5] * 20) == first


def hidden_only(tau, bias):
    """A §4.3 net whose internal neurons see only their bias and time constant."""
    p = [0.0] * RECURRENT.n_params
    p[96:100] = [bias] * 4
    p[100:104] = [tau] * 4
    return Network(RECURRENT, p)


@given(weight)
def test_tau_zero_is_a_plain_logistic_unit(bias):
    net = hidden_only(0.0, bias)
    net.step([0.3] * 20)
    assert list(net.hidden) == pytest.approx([1 / (1 + math.exp(-bias))] * 4)


@given(weight, st.integers(1, 20))
def test_tau_one_holds_its_state(bias, steps):
    net = hidden_only(1.0, bias)
    for _ in range(steps):
        net.step([0.7] * 20)
    assert list(net.hidden) == [0.0] * 4    # starts at 0 and never moves


@given(st.integers(0, 2**32 - 1), st.lists(unit, min_size=20, max_size=20))
def test_outputs_always_in_unit_interval(seed, sensors):
    for arch, n in ((PERCEPTRON, 15), (RECURRENT, 20), (Architecture(20, 4, direct=True), 20)):
        out = Network(arch, params_for(arch, seed)).step(sensors[:n])
        assert len(out) == 9 and all(0.0 <= v <= 1.0 for v in out)


def test_extreme_inputs_do_not_overflow():
    net = Network(PERCEPTRON, [-10.0] * 144)
    assert net.step([1.0] * 15) == pytest.approx([0.0] * 9, abs=1e-60)


def test_wrong_sizes_are_refused_with_a_clear_message():
    with pytest.raises(ValueError, match="needs 144 parameters, got 143"):
        Network(PERCEPTRON, [0.0] * 143)
    with pytest.raises(ValueError, match="expected 15 sensor values, got 20"):
        Network(PERCEPTRON, [0.0] * 144).step([0.0] * 20)
