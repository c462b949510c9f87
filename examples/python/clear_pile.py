#!/usr/bin/env python3
"""Clear a pile: load a scene, print its support graph, plan with safe bimanual steps.

    PYTHONPATH=build/python python3 examples/python/clear_pile.py examples/scenes/fig1_coffee_filters.json

Options: --strategy a0|a10n|a10s|eq (default eq, as plan --scene), --robot URDF, --domain PDDL.
"""
import argparse
import pathlib
import sys

import pileplan

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene")
    ap.add_argument("--strategy", default="eq")
    ap.add_argument("--robot", default=str(ROOT / "examples/robots/armar3_upper_body.urdf"))
    ap.add_argument("--domain", default=str(ROOT / "domains/pile.pddl"))
    args = ap.parse_args()

    try:
        scene = pileplan.load_scene(args.scene)
        graph = pileplan.support_graph(scene, strategy=args.strategy)
        print(f"{len(scene)} objects, {len(graph)} support edges ({args.strategy}):")
        for e in graph.edges:
            extra = f"  (r_s = {e.support_ratio:.2f})" if e.support_ratio is not None else ""
            print(f"  {e.source} -> {e.target}  {e.label}{extra}")

        plan = pileplan.plan_scene(args.domain, scene, pileplan.Robot(args.robot),
                                   clear=True, graph=graph)
    except pileplan.Error as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    if not plan.solved:
        print(f"no plan: {plan.status} {plan.message}", file=sys.stderr)
        return 1
    print(f"plan: {len(plan.steps)} steps, cost {plan.cost}")
    for i, step in enumerate(plan.steps, 1):
        if step.safe:
            print(f"  {i:2}. {step.ipc}   safe bimanual step: {step.acting_hand} hand acts, "
                  f"{step.securing_hand} hand secures {step.secured} "
                  f"(it may rest on {step.supporter})")
        else:
            print(f"  {i:2}. {step.ipc}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
