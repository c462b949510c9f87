#!/usr/bin/env python3
"""What a Python call adds over the C++ call, and whether two planning threads run at once.

    PYTHONPATH=build/python python3 python/benchmarks/call_overhead.py

1. support_graph on a 1 000-object scene (a 10 x 10 grid of columns of ten boxes on a table):
   the Python call against the same analysis timed inside C++ (pileplan._pileplan's
   _support_graph_seconds), best of several rounds each.
2. plan on a tiny PDDL task (text, one step): the same comparison (_plan_seconds).
3. Two threads planning a 9-block problem at once against one thread alone.
"""
import pathlib
import threading
import time

import pileplan
from pileplan import _pileplan

ROOT = pathlib.Path(__file__).resolve().parents[2]


def grid_scene(columns=10, height=10, size=0.05):
    objects = [{"id": "table", "shape": "box", "extents": [2.0, 2.0, 0.04],
                "position": [0.0, 0.0, -0.02], "static": True}]
    for i in range(columns):
        for j in range(columns):
            for k in range(height):
                objects.append({"id": f"b_{i}_{j}_{k}", "shape": "box",
                                "extents": [size, size, size],
                                "position": [(i - columns / 2) * 0.08, (j - columns / 2) * 0.08,
                                             size / 2 + k * size]})
    return pileplan.Scene.from_dict({"objects": objects})


def best(f, rounds, per_round):
    times = []
    for _ in range(rounds):
        t = time.perf_counter()
        for _ in range(per_round):
            f()
        times.append((time.perf_counter() - t) / per_round)
    return min(times)


def main():
    scene = grid_scene()
    print(f"support_graph, {len(scene) - 1} objects (a10n + UD):")
    pileplan.support_graph(scene)  # warm up
    py = best(lambda: pileplan.support_graph(scene), 7, 3)
    cpp = min(_pileplan._support_graph_seconds(scene, "a10n", True, 3) for _ in range(7))
    print(f"  Python {py * 1e3:.2f} ms, C++ {cpp * 1e3:.2f} ms, "
          f"overhead {(py - cpp) / cpp * 100:+.1f} % ({(py - cpp) * 1e6:+.0f} us)")

    domain = """(define (domain switch) (:predicates (on) (off))
      (:action turn-on :parameters () :precondition (off) :effect (and (on) (not (off)))))"""
    problem = "(define (problem p) (:domain switch) (:init (off)) (:goal (on)))"
    print("plan, a one-step PDDL task given as text:")
    py = best(lambda: pileplan.plan(domain, problem), 7, 200)
    cpp = min(_pileplan._plan_seconds(domain, problem, _pileplan.DEFAULT_SEARCH, 200)
              for _ in range(7))
    print(f"  Python {py * 1e6:.1f} us, C++ {cpp * 1e6:.1f} us, overhead {(py - cpp) * 1e6:+.1f} us")

    d = str(ROOT / "tests/data/pddl/ipc/blocks/domain.pddl")
    p = str(ROOT / "tests/data/pddl/ipc/blocks/probBLOCKS-9-0.pddl")
    run = lambda: pileplan.plan(d, p, search="astar-lmcut")
    t = time.perf_counter()
    run()
    one = time.perf_counter() - t
    threads = [threading.Thread(target=run) for _ in range(2)]
    t = time.perf_counter()
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    two = time.perf_counter() - t
    print(f"plan, blocks 9-0 with astar-lmcut: one thread {one:.2f} s, two threads at once "
          f"{two:.2f} s ({two / one:.2f} x)")


if __name__ == "__main__":
    main()
