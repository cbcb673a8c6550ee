"""The neural controllers of §3.2 (Figure 2) and §4.3 (Figure 9, Equation 1).

A network is built from a flat list of parameters (decoded from a genome by ga.py), is
reset to zero activations at the start of every trial, and is stepped once per physics
step: sensors in [0, 1] -> 9 motor outputs in [0, 1].

Plain Python lists and `sum(map(mul, weights, inputs))`, not NumPy: at 15 x 9 or 20 x 4 x 9
the per-call overhead of NumPy costs more than the arithmetic (benchmark.py measures both).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from operator import mul

WEIGHT_RANGE = (-10.0, 10.0)   # weights and biases (§3.2; A4: the text reads "between 10.0 and")
TAU_RANGE = (0.0, 1.0)         # time constants of the leaky internal neurons (§4.3, Eq. 1)


def logistic(a: float) -> float:
    """§3.2: neurons are updated with the logistic function."""
    if a < -60.0:               # exp(60) is still finite; past it the output is 0 to 1e-26
        return 0.0
    return 1.0 / (1.0 + math.exp(-a))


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
        params = [float(p) for p in params]
        if len(params) != arch.n_params:
            raise ValueError(f"{arch} needs {arch.n_params} parameters, got {len(params)}")
        self.arch = arch
        blocks, k = {}, 0
        for name, n, _ in arch.layout():
            blocks[name] = params[k:k + n]
            k += n
        i, h, o = arch.n_inputs, arch.n_hidden, arch.n_outputs
        # Row j of each matrix holds the weights into neuron j.
        rows = lambda flat, n_from: [flat[j * n_from:(j + 1) * n_from] for j in range(len(flat) // n_from)]
        if h == 0:
            self.w_out = rows(blocks["w_out"], i)
        else:
            self.w_in = rows(blocks["w_in"], i)
            self.w_rec = rows(blocks["w_rec"], h)
            self.b_hid = blocks["b_hid"]
            self.tau = blocks["tau"]
            self.w_out = rows(blocks["w_out"], h)
        self.b_out = blocks["b_out"]
        self.w_direct = rows(blocks["w_direct"], i) if arch.direct else None
        self.hidden = [0.0] * h

    def reset(self):
        """§4.3 (SPEC): all activations are 0 at the start of every trial."""
        self.hidden = [0.0] * self.arch.n_hidden

    def step(self, sensors):
        if len(sensors) != self.arch.n_inputs:
            raise ValueError(f"expected {self.arch.n_inputs} sensor values, got {len(sensors)}")
        if self.arch.n_hidden == 0:                                  # §3.2, Figure 2
            return [logistic(b + sum(map(mul, row, sensors)))
                    for row, b in zip(self.w_out, self.b_out)]
        prev = self.hidden                                           # §4.3, Equation 1:
        hidden = []                                                  # A_j = b_j + sum_i w_ij O_i
        for row, rec, b, tau in zip(self.w_in, self.w_rec, self.b_hid, self.tau):
            a = b + sum(map(mul, row, sensors)) + sum(map(mul, rec, prev))
            hidden.append(tau * prev[len(hidden)] + (1.0 - tau) * logistic(a))  # O_j leaky
        self.hidden = hidden
        outputs = []
        for j, (row, b) in enumerate(zip(self.w_out, self.b_out)):
            a = b + sum(map(mul, row, hidden))
            if self.w_direct is not None:
                a += sum(map(mul, self.w_direct[j], sensors))
            outputs.append(logistic(a))
        return outputs

    __call__ = step
