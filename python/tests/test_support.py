import json
import subprocess

import pytest

import pileplan
from conftest import FIG1, ROOT, SCENES


def test_support_graph_of_fig1_has_the_uncertain_edge():
    g = pileplan.support_graph(pileplan.load_scene(str(FIG1)))
    e = g.edge("filters", "container")
    assert e is not None and e.label == "uncertain"
    assert e.support_ratio == pytest.approx(0.4, abs=1e-3)
    assert tuple(pileplan.Edge.__iter__(e)) == ("filters", "container", "uncertain")
    assert g.edge("container", "filters").label == "certain"
    assert g.supporters("filters") == ["container", "box_2"]  # in scene order
    assert "filters" in g.supported("container")
    assert g.predecessors("filters") == g.supporters("filters")
    assert g.successors("table") == g.supported("table")
    assert len(g) == len(g.edges) == 8
    assert g.vertices[0] == "table"
    with pytest.raises(KeyError):
        g.supporters("nothing")
    # Without UD the uncertain edge is gone.
    assert pileplan.support_graph(str(FIG1), ud=False).edge("filters", "container") is None


@pytest.mark.parametrize("strategy", ["a10n", "a0", "a10s", "eq"])
def test_to_json_is_the_cli_output(cli, strategy):
    g = pileplan.support_graph(str(FIG1), strategy=strategy)
    out = subprocess.run([cli, "support", str(FIG1), "--strategy", strategy, "--format", "json"],
                         check=True, capture_output=True, text=True).stdout
    assert g.to_json() == out
    assert pileplan.SupportGraph.from_json(g.to_json()).edges == g.edges
    assert g.to_dict()["parameters"]["strategy"] == strategy


def test_parameters_reach_the_analysis():
    scene = pileplan.load_scene(str(FIG1))
    # r_s of the filters is 0.4: a lower threshold keeps UD from flagging it.
    g = pileplan.support_graph(scene, min_support_ratio=0.3)
    assert g.edge("filters", "container") is None
    assert pileplan.support_graph(scene, min_support_ratio=0.5).edge("filters", "container")


def test_bad_arguments_raise_errors_naming_them():
    scene = pileplan.load_scene(str(FIG1))
    with pytest.raises(pileplan.Error) as e:
        pileplan.support_graph(scene, strategy="a42")
    assert e.value.field == "strategy"
    with pytest.raises(pileplan.Error) as e:
        pileplan.support_graph(scene, marginn=0.1)
    assert e.value.field == "marginn"
    with pytest.raises(pileplan.Error) as e:
        pileplan.support_graph(scene, margin=-1)
    assert e.value.field is not None and "margin" in e.value.field


def test_dot_and_text():
    g = pileplan.support_graph(str(FIG1))
    assert g.to_dot().startswith("digraph")
    assert "filters -> container  uncertain" in g.to_text()


def test_evaluate_matches_the_cli(cli):
    truth = SCENES / "fig1_coffee_filters.truth.json"
    g = pileplan.support_graph(str(FIG1), strategy="a0", ud=False)
    ev = pileplan.evaluate(g, str(truth))
    out = json.loads(subprocess.run(
        [cli, "eval", str(FIG1), str(truth), "--strategy", "a0", "--no-ud",
         "--format", "json"], check=True, capture_output=True, text=True).stdout)
    assert ev.precision == pytest.approx(out["precision"])
    assert ev.recall == pytest.approx(out["recall"])
    assert [list(p) for p in ev.missed] == out["missed"]
    assert [list(p) for p in ev.false_positives] == out["false_positives"]
    # The truth as pairs or as a graph gives the same numbers.
    pairs = pileplan.load_truth(str(truth)).support
    assert pileplan.evaluate(g, pairs).recall == ev.recall
    perfect = pileplan.evaluate(g, g)
    assert perfect.precision == 1.0


def test_evaluate_names_an_unknown_object():
    g = pileplan.support_graph(str(FIG1))
    with pytest.raises(pileplan.Error) as e:
        pileplan.evaluate(g, [("table", "box_1"), ("table", "ghost")])
    assert e.value.field == "support[1][1]"


def test_eq_names_what_cannot_rest():
    scene = pileplan.Scene.from_dict({"objects": [
        {"id": "table", "shape": "box", "extents": [1, 1, 0.04], "position": [0, 0, 0.7],
         "static": True},
        {"id": "floating", "shape": "box", "extents": [0.1, 0.1, 0.1],
         "position": [0, 0, 1.2]}]})
    g = pileplan.support_graph(scene, strategy="eq")
    assert g.unstable == ["floating"]
    assert json.loads(g.to_json())["unstable"] == ["floating"]
    assert pileplan.support_graph(scene).unstable == []


def test_eq_tilt_and_what_a_safe_lift_would_still_drop():
    # A big ball leaning on a box's side rests only just: with gravity tilted (the default
    # 2 degrees) the box holds it up, level it does not.
    scene = pileplan.Scene.from_dict({"objects": [
        {"id": "table", "shape": "box", "extents": [1.2, 0.8, 0.04], "position": [0, 0, 0.7],
         "static": True},
        {"id": "box", "shape": "box", "extents": [0.1, 0.1, 0.1], "position": [0, 0, 0.77]},
        {"id": "ball", "shape": "sphere", "radius": 0.1, "position": [0.15, 0, 0.82]}]})
    tilted = pileplan.support_graph(scene, strategy="eq")
    assert tilted.edge("box", "ball").label == "uncertain"
    assert "gravity tilted 2 deg" in tilted.edge("box", "ball").reason
    assert pileplan.support_graph(scene, strategy="eq", tilt=0).edge("box", "ball") is None
    with pytest.raises(pileplan.Error) as e:
        pileplan.support_graph(scene, strategy="eq", tilt=30)
    assert e.value.field == "tilt_deg"
    held = pileplan.support_graph(str(ROOT / "tests" / "data" / "scenes" / "held_and_lifted.json"),
                                  strategy="eq", eq_margin=0.01)
    doc = json.loads(held.to_json())
    assert [(h["from"], h["to"]) for h in doc["held_falls"]] == [("box_6", "box_8")]
    assert held.edge("box_6", "box_8") is None
    # box_9 rests only at a friction above 0.3: tested where it rests, both leans are support.
    rests = str(ROOT / "tests" / "data" / "scenes" / "rests_at_higher_friction.json")
    assert pileplan.support_graph(rests, strategy="eq").edge("box_6", "box_9") is not None
    assert pileplan.support_graph(rests, strategy="eq",
                                  rest_friction_steps=0).edge("box_6", "box_9") is None
    # With the default eq margin (2 mm) box_6 and cyl_2 do not touch: box_6 holds box_8 up.
    assert held_default_edge(ROOT) == "uncertain"

    # What rests on the table only through others: beside the graph, and planned with.
    across = pileplan.support_graph(str(ROOT / "tests" / "data" / "scenes" /
                                        "block_across_three.json"), strategy="eq")
    assert across.supporters("top") == []
    assert [(e.source, e.target, e.label) for e in across.grounded] == [("table", "top", "certain")]
    assert "through a, b, c" in across.grounded[0].reason
    again = pileplan.SupportGraph.from_json(across.to_json())
    assert [(e.source, e.target) for e in again.grounded] == [("table", "top")]


def held_default_edge(root):
    g = pileplan.support_graph(str(root / "tests" / "data" / "scenes" / "held_and_lifted.json"),
                               strategy="eq")
    assert g.edge("box_6", "cyl_2") is None
    return g.edge("box_6", "box_8").label


def test_load_support_graph(tmp_path):
    g = pileplan.support_graph(str(FIG1))
    p = tmp_path / "g.json"
    p.write_text(g.to_json())
    assert pileplan.load_support_graph(str(p)).edges == g.edges
    p.write_text('{"objects": ["a"], "edges": [{"from": "a", "to": "b", "label": "certain"}]}')
    with pytest.raises(pileplan.Error) as e:
        pileplan.load_support_graph(str(p))
    assert e.value.file == str(p) and e.value.field.startswith("edges[0]")
