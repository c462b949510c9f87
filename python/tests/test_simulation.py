import pytest

import pileplan
from conftest import DOMAIN, ROOT, SCENES


def test_generate_pile_is_seeded():
    a = pileplan.generate_pile("stack", objects=4, seed=3)
    b = pileplan.generate_pile("stack", objects=4, seed=3)
    assert a.to_json() == b.to_json()
    assert len([o for o in a.objects if not o.is_static]) == 4
    with pytest.raises(pileplan.Error) as e:
        pileplan.generate_pile("heap")
    assert e.value.field == "kind"


def test_removal_truth_and_eq_agree_on_a_stack():
    scene = pileplan.generate_pile("stack", objects=4, seed=3)
    truth = pileplan.removal_truth(scene)
    assert truth.support and all(len(p) == 2 for p in truth.support)
    ev = pileplan.evaluate(pileplan.support_graph(scene, strategy="eq"), truth)
    assert ev.recall == 1.0 and ev.precision == 1.0


def test_closed_loop_clears_a_small_pile(robot):
    report = pileplan.run_closed_loop(str(DOMAIN), str(SCENES / "fig3a_stack.json"), robot,
                                      strategy="eq")
    assert report["outcome"] == "goal-reached" and report["cleared"]
    assert report["unintended_falls"] == 0
    assert report["lifts"] >= 2


def test_closed_loop_clears_without_pushes_unless_told(robot):
    # The pile whose only clearing plan pushes box_8 while securing box_9 (sim run
    # --clear-with-pushes): without pushes there is no plan; with them the push is executed.
    pile = ROOT / "tests" / "data" / "scenes" / "mutual_pair_in_a_pile.json"
    without = pileplan.run_closed_loop(str(DOMAIN), str(pile), robot)
    assert without["outcome"] == "no-plan" and without["steps"] == []
    with_pushes = pileplan.run_closed_loop(str(DOMAIN), str(pile), robot, clear_with_pushes=True)
    assert any(s["action"] == "push" for s in with_pushes["steps"])


def test_closed_loop_walks_around_the_table_when_told(robot):
    scene = ROOT / "tests" / "data" / "scenes" / "box_at_the_far_edge.json"
    stays = pileplan.run_closed_loop(str(DOMAIN), str(scene), robot)
    assert stays["outcome"] == "no-plan"
    walks = pileplan.run_closed_loop(str(DOMAIN), str(scene), robot, walk_around=True)
    assert walks["cleared"] and walks["unintended_falls"] == 0
    lifts = {s["object"]: s["stand"] for s in walks["steps"] if s["action"] == "lift"}
    assert lifts["near_box"] is None and lifts["far_box"] is not None


def test_closed_loop_explains_a_fall(robot):
    # Fig. 1 without UD: the filters are lifted off the container they lean on, and it falls.
    report = pileplan.run_closed_loop(str(DOMAIN), str(SCENES / "fig1_coffee_filters.json"),
                                      robot, strategy="a10n", ud=False, explain_falls=True)
    explained = [e for s in report["steps"] for e in s["falls_explained"]]
    assert {"id": "container", "truth": "falls", "graph": "reversed"} in explained
    assert len(explained) == report["unintended_falls"]
