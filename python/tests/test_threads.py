"""Runs release the GIL: two Python threads give the results of sequential runs."""

import threading

import numpy as np

import drumline


def test_two_threads_equal_sequential_runs(string_case):
    cases = [drumline.load(string_case, set={"model.elements": n}) for n in (6, 8)]
    methods = ["cvode", "ida"]
    sequential = [drumline.run(c, method=m) for c, m in zip(cases, methods)]
    got = [None, None]

    def work(i):
        got[i] = drumline.run(cases[i], method=methods[i])

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(sequential, got):
        assert np.array_equal(a.probes.to_numpy().view(np.uint64), b.probes.to_numpy().view(np.uint64))
        assert np.array_equal(a.shape_table.to_numpy().view(np.uint64), b.shape_table.to_numpy().view(np.uint64))
        assert a.summary["steps"] == b.summary["steps"]


def test_another_thread_runs_while_a_run_is_going(string_case):
    # A long run (1 s of a 0.05 s period on 32 elements) on one thread; the main thread
    # keeps executing Python meanwhile (it could not if the run held the GIL).
    long_case = drumline.load(string_case, set={"solver.t_end": 1.0, "model.elements": 32})
    done = threading.Event()
    t = threading.Thread(target=lambda: (drumline.run(long_case, method="rk45"), done.set()))
    t.start()
    ticks = 0
    while not done.is_set():
        ticks += 1
        done.wait(0.001)
    t.join()
    assert ticks > 1


def test_a_sweep_gives_the_same_table_on_any_number_of_threads(string_case):
    # `threads=` (docs/python.md) sets how many runs go at once, not what they give.
    grid = {"model.elements": [4, 6, 8]}
    one = drumline.sweep(string_case, grid=grid, method="rk45", threads=1)
    three = drumline.sweep(string_case, grid=grid, method="rk45", threads=3)
    same = [c for c in one.columns if c != "wall_seconds"]
    assert list(one["run"]) == [1, 2, 3]
    assert one[same].equals(three[same])
