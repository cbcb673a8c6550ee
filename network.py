"""The neural controllers of §3.2 (Figure 2) and §4.3 (Figure 9, Equation 1).

A network is built from a flat list of parameters (decoded from a genome by ga.py), is
reset to zero activations at the start of every trial, and is stepped once per physics
step: sensors in [0, 1] -> 9 motor outputs in [0, 1].

NumPy matrices: one step of the 15 -> 9 network takes ~4 us against ~13 us with plain
Python lists (`python benchmark.py` measures both; numpy 2.4, Python 3.11).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

WEIGHT_RANGE = (-10.0, 10.0)   # weights and biases (§3.2; A4: the text reads "between 10.0 and")
TAU_RANGE = (0.0, 1.0)         # time constants of the leaky internal neurons (§4.3, Eq. 1)


def logistic(a) -> list:
    """§3.2: neurons are updated with the logistic function. Net inputs are bounded by the
    weight range (|a| <= 10 x (inputs + 1) < 700).

    math.exp (the C library's), not np.exp: on CPUs with AVX-512, NumPy's exp is a SIMD
    version whose last bit differs from the C library's in about 1 value in 20, and the
    trials that follow diverge, so a run resumed on such a machine would not continue the
    numbers it started with. Elsewhere np.exp is the C library's, so the runs made before
    this change are unchanged (RESULTS.md, "Same numbers on any machine")."""
    return [_logistic(x) for x in a.tolist()]


def _logistic(x: float) -> float:
    try:
        return 1.0 / (1.0 + math.exp(-x))
    except OverflowError:       # exp(-x) > 1.8e308, out of the weight range: 0, as with NumPy
        return 0.0


@dataclass(frozen=True)
class Architecture:
    """Sizes of a controller. §3.2: 15 -> 9. §4.3: 20 -> 4 leaky recurrent -> 9."""
    n_inputs: int
    n_hidden: int
    n_outputs: int = 9
    direct: bool = False        # sensor -> motor links besides the hidden layer (not in §4.3's
                                # text; an option, off by default)

    def layout(self):
        """(name, count, range) of each parameter block, in genome order."""
        i, h, o = self.n_inputs, self.n_hidden, self.n_outputs
        if h == 0:
            return [("w_out", i * o, WEIGHT_RANGE), ("b_out", o, WEIGHT_RANGE)]
        blocks = [("w_in", i * h, WEIGHT_RANGE),      # sensors -> internal neurons
                  ("w_rec", h * h, WEIGHT_RANGE),     # internal -> internal, previous step
                  ("b_hid", h, WEIGHT_RANGE),
                  ("tau", h, TAU_RANGE),               # Eq. 1, genetically encoded
                  ("w_out", h * o, WEIGHT_RANGE),     # internal -> motors
                  ("b_out", o, WEIGHT_RANGE)]
        if self.direct:
            blocks.append(("w_direct", i * o, WEIGHT_RANGE))
        return blocks

    @property
    def n_params(self) -> int:
        return sum(n for _, n, _ in self.layout())

    def ranges(self):
        """The (low, high) range of every parameter, in genome order (for ga.decode)."""
        return [r for _, n, r in self.layout() for _ in range(n)]


PERCEPTRON = Architecture(n_inputs=15, n_hidden=0)   # §3.2: 135 weights + 9 biases = 144
RECURRENT = Architecture(n_inputs=20, n_hidden=4)    # §4.3: 80+16+4+4+36+9 = 149


class Network:
    """A controller: `reset()` at the start of a trial, then `step(sensors)` each step."""

    def __init__(self, arch: Architecture, params):
        params = np.asarray(params, dtype=float).ravel()
        if params.size != arch.n_params:
            raise ValueError(f"{arch} needs {arch.n_params} parameters, got {params.size}")
        self.arch = arch
        blocks, k = {}, 0
        for name, n, _ in arch.layout():
            blocks[name] = params[k:k + n]
            k += n
        i, h, o = arch.n_inputs, arch.n_hidden, arch.n_outputs
        # Row j of each matrix holds the weights into neuron j.
        if h == 0:
            self.w_out = blocks["w_out"].reshape(o, i)
        else:
            # Sensors -> internal and internal -> internal side by side, applied at once to
            # [sensors, O(t-1)].
            self.w_hid = np.hstack([blocks["w_in"].reshape(h, i), blocks["w_rec"].reshape(h, h)])
            self.b_hid = blocks["b_hid"]
            self.tau = blocks["tau"]
            self.keep = 1.0 - self.tau          # (1 - tau_j) of Eq. 1, computed once
            self.w_out = blocks["w_out"].reshape(o, h)
        self.b_out = blocks["b_out"]
        self.w_direct = blocks["w_direct"].reshape(o, i) if arch.direct else None
        self.hidden = np.zeros(h)

    def reset(self):
        """§4.3 (SPEC): all activations are 0 at the start of every trial."""
        self.hidden = np.zeros(self.arch.n_hidden)

    def step(self, sensors) -> list:
        s = np.asarray(sensors, dtype=float)
        if s.shape != (self.arch.n_inputs,):
            raise ValueError(f"expected {self.arch.n_inputs} sensor values, got {s.size}")
        if self.arch.n_hidden == 0:                                  # §3.2, Figure 2
            return logistic(self.w_out @ s + self.b_out)
        # §4.3, Equation 1: A_j = b_j + sum_i w_ij O_i over the sensors and the internal
        # neurons' previous outputs; O_j = tau_j O_j(t-1) + (1 - tau_j) logistic(A_j).
        a = self.b_hid + self.w_hid @ np.concatenate((s, self.hidden))
        self.hidden = self.tau * self.hidden + self.keep * np.array(logistic(a))
        a = self.b_out + self.w_out @ self.hidden                    # then the motors
        if self.w_direct is not None:
            a = a + self.w_direct @ s
        return logistic(a)

    __call__ = step
