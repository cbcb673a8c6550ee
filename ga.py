"""The genome and the genetic algorithm of §3.2.

A genome is a row of bits, 8 per parameter. Each generation every individual is evaluated,
the 20 best each make 5 mutated copies (no crossover, no elitism unless asked), and those
100 copies are the next generation. Every random choice comes from a
`numpy.random.Generator` derived from (run seed, generation), so a run is the same with
any number of workers and when resumed from any generation.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import partial

import numpy as np

BITS = 8                                   # bits per parameter (§3.2)
_PLACES = 2 ** np.arange(BITS - 1, -1, -1)  # most significant bit first
_TOP = 2 ** BITS - 1                        # 255


@dataclass(frozen=True)
class GA:
    """§3.2's genetic algorithm."""
    population: int = 100       # individuals per generation (§3.2)
    parents: int = 20           # the best 20 reproduce (§3.2)
    mutation: float = 0.02      # each bit is replaced by a random bit with this probability (§3.2)
    elitism: bool = False       # keep the parents unmutated among the children (not in §3.2)

    def __post_init__(self):
        if self.parents < 1 or self.population < self.parents:
            raise ValueError(f"population ({self.population}) must be at least the number of "
                             f"parents ({self.parents}), and parents at least 1")
        if self.population % self.parents:
            raise ValueError(f"population ({self.population}) must be a multiple of parents "
                             f"({self.parents}) so that each parent has the same number of children")
        if not 0.0 <= self.mutation <= 1.0:
            raise ValueError(f"mutation rate must be a probability in [0, 1], got {self.mutation}")

    @property
    def children(self) -> int:
        return self.population // self.parents          # 5 in §3.2


def check_ranges(ranges):
    for low, high in ranges:
        if not low < high:
            raise ValueError(f"a gene range needs low < high, got ({low}, {high})")


def decode(bits, ranges) -> np.ndarray:
    """8-bit genes -> parameters: gene g in 0..255 maps linearly onto [low, high]."""
    bits = np.asarray(bits)
    if bits.shape != (len(ranges) * BITS,):
        raise ValueError(f"genome has {bits.size} bits; {len(ranges)} parameters need "
                         f"{len(ranges) * BITS}")
    check_ranges(ranges)
    genes = bits.reshape(-1, BITS) @ _PLACES
    low, high = np.asarray(ranges, dtype=float).T
    return low + genes / _TOP * (high - low)


def encode(values, ranges) -> np.ndarray:
    """The inverse of decode, to the nearest point of the 8-bit grid."""
    check_ranges(ranges)
    low, high = np.asarray(ranges, dtype=float).T
    genes = np.rint((np.clip(values, low, high) - low) / (high - low) * _TOP).astype(int)
    return ((genes[:, None] >> np.arange(BITS - 1, -1, -1)) & 1).astype(np.uint8).ravel()


def random_population(rng: np.random.Generator, size: int, n_bits: int) -> np.ndarray:
    """§3.2: random initial genomes."""
    return rng.integers(0, 2, size=(size, n_bits), dtype=np.uint8)


def mutate(genomes, rng: np.random.Generator, rate: float) -> np.ndarray:
    """§3.2: each bit is replaced, with probability `rate`, by a random bit (so about
    rate/2 of the bits actually flip)."""
    genomes = np.asarray(genomes, dtype=np.uint8)
    replace = rng.random(genomes.shape) < rate
    new_bits = rng.integers(0, 2, size=genomes.shape, dtype=np.uint8)
    return np.where(replace, new_bits, genomes)


def select(fitnesses, n_parents: int) -> np.ndarray:
    """Truncation selection (§3.2): indices of the n best, best first; ties go to the
    lower index, so the choice never depends on chance."""
    order = np.argsort(-np.asarray(fitnesses, dtype=float), kind="stable")
    return order[:n_parents]


def reproduce(population, parents, ga: GA, rng: np.random.Generator) -> np.ndarray:
    """Each parent gives `ga.children` mutated copies, parent by parent (§3.2). With
    elitism, each parent's first copy is left unmutated."""
    copies = np.repeat(np.asarray(population)[parents], ga.children, axis=0)
    children = mutate(copies, rng, ga.mutation)
    if ga.elitism:
        children[::ga.children] = copies[::ga.children]
    return children


def generation_rng(seed: int, generation: int) -> np.random.Generator:
    """The GA's random stream for one generation, derived from the run's seed only."""
    return np.random.default_rng([seed, generation, 0])


def evaluate_one(evaluate, generation: int, item):
    """evaluate(genome, generation=g, individual=k) for one (k, genome) of the population
    (module-level, so that a process pool can send it to its workers)."""
    individual, genome = item
    return evaluate(genome, generation=generation, individual=individual)


def evolve(evaluate, n_bits: int, generations: int, seed: int, ga: GA = GA(),
           map=map, start=None, on_generation=None):
    """The generation loop of §3.2, in plain sight.

    evaluate(genome, generation=g, individual=k) returns the fitness of the population's k-th
    genome, or a tuple whose first item is the fitness (the rest, such as the number of
    grasps, is passed on). It is run through
    `map`: plain `map`, or a process pool's `map` for several cores (then `evaluate` must
    be picklable: a module-level function or a partial of one). `start` = (generation,
    population) resumes a run. After every generation `on_generation(generation,
    population, results, next_population)` is called, so a caller can log and checkpoint.
    Returns the last population evaluated and its results.
    """
    if start is None:
        generation = 0
        population = random_population(np.random.default_rng([seed, 0, 1]), ga.population, n_bits)
    else:
        generation, population = start
        population = np.asarray(population, dtype=np.uint8)
        if population.shape != (ga.population, n_bits):
            raise ValueError(f"population to resume has shape {population.shape}, expected "
                             f"{(ga.population, n_bits)}")
    evaluated, results = population, None
    while generation < generations:
        results = list(map(partial(evaluate_one, evaluate, generation),         # evaluate
                           enumerate(population)))
        fitnesses = [r[0] if isinstance(r, tuple) else r for r in results]
        parents = select(fitnesses, ga.parents)                                  # the 20 best
        children = reproduce(population, parents, ga, generation_rng(seed, generation))  # 5 each
        if on_generation is not None:
            on_generation(generation, population, results, children)
        evaluated, population, generation = population, children, generation + 1
    return evaluated, results
