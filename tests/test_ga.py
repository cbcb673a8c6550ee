"""ga.py: decoding, mutation, selection, the generation loop (§3.2)."""
import multiprocessing

import numpy as np
import pytest
from hypothesis import given, strategies as st

import ga

ranges_st = st.lists(st.tuples(st.floats(-100, 100), st.floats(0.01, 100)).map(
    lambda t: (t[0], t[0] + t[1])), min_size=1, max_size=10)


@given(ranges_st, st.data())
def test_decode_maps_into_range_and_encode_inverts(ranges, data):
    bits = np.array(data.draw(st.lists(st.integers(0, 1), min_size=8 * len(ranges),
                                       max_size=8 * len(ranges))), dtype=np.uint8)
    values = ga.decode(bits, ranges)
    for v, (lo, hi) in zip(values, ranges):
        assert lo <= v <= hi
    assert np.array_equal(ga.encode(values, ranges), bits)


def test_decode_is_monotone_and_reaches_both_ends():
    genes = [np.array([(g >> k) & 1 for k in range(7, -1, -1)], dtype=np.uint8) for g in range(256)]
    values = [ga.decode(bits, [(-10.0, 10.0)])[0] for bits in genes]
    assert values[0] == -10.0 and values[-1] == 10.0             # A4: weights in [-10, 10]
    assert all(a < b for a, b in zip(values, values[1:]))
    assert ga.decode(genes[255], [(0.0, 1.0)])[0] == 1.0         # tau range (§4.3)


@given(st.integers(0, 2**32 - 1), st.integers(1, 400))
def test_mutation_rate_zero_changes_nothing_and_length_is_kept(seed, n):
    rng = np.random.default_rng(seed)
    g = ga.random_population(rng, 3, n)
    assert np.array_equal(ga.mutate(g, rng, 0.0), g)
    assert ga.mutate(g, rng, 0.5).shape == g.shape


def test_about_half_the_replaced_bits_flip():
    rng = np.random.default_rng(7)
    g = ga.random_population(rng, 500, 1152)
    flipped = np.mean(ga.mutate(g, rng, 0.02) != g)
    assert flipped == pytest.approx(0.01, abs=0.0006)           # rate/2 (§3.2: 2% replaced)


@given(st.lists(st.integers(0, 5), min_size=100, max_size=100))
def test_selection_picks_the_best_and_breaks_ties_by_index(fitnesses):
    parents = ga.select(fitnesses, 20)
    chosen = [fitnesses[i] for i in parents]
    assert min(chosen) >= max(f for i, f in enumerate(fitnesses) if i not in set(parents))
    for a, b in zip(parents, parents[1:]):                      # best first, ties by index
        assert fitnesses[a] > fitnesses[b] or (fitnesses[a] == fitnesses[b] and a < b)


def test_each_parent_has_exactly_five_children_descended_from_it():
    rng = np.random.default_rng(0)
    pop = ga.random_population(rng, 100, 64)
    parents = ga.select(rng.random(100), 20)
    children = ga.reproduce(pop, parents, ga.GA(mutation=0.0), rng)
    assert children.shape == pop.shape
    for k, p in enumerate(parents):
        for child in children[5 * k:5 * k + 5]:
            assert np.array_equal(child, pop[p])
    elite = ga.reproduce(pop, parents, ga.GA(mutation=0.5, elitism=True), rng)
    assert all(np.array_equal(elite[5 * k], pop[p]) for k, p in enumerate(parents))


def ones(genome, generation, individual=0):
    """A cheap stand-in fitness: the number of 1 bits."""
    return int(np.sum(genome))


def run(map_fn, seed=3, generations=15):
    best = []
    ga.evolve(ones, 144, generations, seed, map=map_fn,
              on_generation=lambda g, pop, res, nxt: best.append(max(res)))
    return best


def test_a_run_improves_and_is_identical_serial_and_with_two_processes():
    serial = run(map)
    with multiprocessing.get_context("spawn").Pool(2) as pool:
        parallel = run(pool.map)
    assert serial == parallel
    assert serial[-1] > serial[0] + 10
    assert run(map, seed=4) != serial


def test_resuming_gives_the_same_run():
    whole, saved = [], {}

    def keep(g, pop, res, nxt):
        whole.append(max(res))
        saved[g] = nxt
    ga.evolve(ones, 64, 6, 9, on_generation=keep)
    tail = []
    ga.evolve(ones, 64, 6, 9, start=(3, saved[2]), on_generation=lambda g, p, r, n: tail.append(max(r)))
    assert tail == whole[3:]


def test_bad_input_is_refused_clearly():
    with pytest.raises(ValueError, match="genome has 16 bits; 3 parameters need 24"):
        ga.decode(np.zeros(16, np.uint8), [(-10, 10)] * 3)
    with pytest.raises(ValueError, match="low < high"):
        ga.decode(np.zeros(8, np.uint8), [(1.0, 1.0)])
    with pytest.raises(ValueError, match="at least the number of parents"):
        ga.GA(population=10, parents=20)
    with pytest.raises(ValueError, match="multiple of parents"):
        ga.GA(population=101, parents=20)
    with pytest.raises(ValueError, match="shape"):
        ga.evolve(ones, 64, 2, 0, start=(0, np.zeros((5, 64), np.uint8)))
