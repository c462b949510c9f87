#!/usr/bin/env python3
"""Problems of tests/data/pddl/generated/keys-grid: an N x N grid, D locked doors of C colours
(one key per colour, placed at random), goals: K keys and the robot at random places.
Usage: gen_keys_grid.py N DOORS COLOURS GOAL_KEYS SEED > problem.pddl (same seed, same file)."""
import random
import sys

n, doors, colours, goal_keys, seed = map(int, sys.argv[1:6])
rng = random.Random(seed)
places = [f"p{x}-{y}" for x in range(n) for y in range(n)]
edges = []
for x in range(n):
    for y in range(n):
        if x + 1 < n:
            edges.append((f"p{x}-{y}", f"p{x+1}-{y}"))
        if y + 1 < n:
            edges.append((f"p{x}-{y}", f"p{x}-{y+1}"))
locked = rng.sample(edges, min(doors, len(edges)))
cols = [f"c{i}" for i in range(colours)]
keys = [f"k{i}" for i in range(colours)]
init = ["(hand-free)", f"(at-robot {places[0]})"]
for a, b in edges:
    init += [f"(conn {a} {b})", f"(conn {b} {a})"]
for i, (a, b) in enumerate(locked):
    c = cols[i % colours]
    init += [f"(locked {a} {b})", f"(locked {b} {a})",
             f"(lock-colour {a} {b} {c})", f"(lock-colour {b} {a} {c})"]
for k, c in zip(keys, cols):
    init += [f"(key-colour {k} {c})", f"(at {k} {rng.choice(places)})"]
goal = [f"(at {k} {rng.choice(places)})" for k in rng.sample(keys, min(goal_keys, len(keys)))]
goal.append(f"(at-robot {rng.choice(places)})")
print(f"(define (problem keys-{n}-{doors}-{colours}-{goal_keys}-{seed}) (:domain keys-grid)")
print("  (:objects " + " ".join(places) + " - place " + " ".join(keys) + " - key " +
      " ".join(cols) + " - colour)")
print("  (:init " + "\n         ".join(init) + ")")
print("  (:goal (and " + " ".join(goal) + ")))")
