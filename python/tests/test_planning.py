import json
import subprocess

import pytest

import pileplan
from conftest import BLOCKS, DOMAIN, FIG1, ROBOT, ROOT

BLOCKS_DOMAIN = BLOCKS / "domain.pddl"
PROBLEM = BLOCKS / "probBLOCKS-4-0.pddl"

TINY_DOMAIN = """(define (domain switch)
  (:predicates (on) (off))
  (:action turn-on :parameters () :precondition (off) :effect (and (on) (not (off)))))"""
TINY_PROBLEM = "(define (problem p) (:domain switch) (:init (off)) (:goal (on)))"


def test_plan_blocks_from_files():
    p = pileplan.plan(str(BLOCKS_DOMAIN), str(PROBLEM))
    assert p.solved and p.status == "solved"
    assert p.steps and all(s.startswith("(") for s in p.steps)
    assert p.cost == len(p.steps)
    assert p.stats["status"] == "solved" and p.stats["expanded"] > 0
    assert p.to_ipc().splitlines()[0] == p.steps[0]
    assert pileplan.validate(str(BLOCKS_DOMAIN), str(PROBLEM), p).valid


def test_plan_from_pddl_text_and_search_options():
    p = pileplan.plan(TINY_DOMAIN, TINY_PROBLEM)
    assert p.steps == ["(turn-on)"]
    a = pileplan.plan(str(BLOCKS_DOMAIN), str(PROBLEM), search="astar-lmcut", time_limit=30)
    assert a.solved and a.optimal and a.search.startswith("astar-lmcut")
    assert a.cost <= pileplan.plan(str(BLOCKS_DOMAIN), str(PROBLEM)).cost


def test_plan_outcomes_are_statuses_not_exceptions():
    unsolvable = TINY_PROBLEM.replace("(:init (off))", "(:init)")
    p = pileplan.plan(TINY_DOMAIN, unsolvable)
    assert p.status == "unsolvable" and not p.solved and p.steps == []


def test_pddl_errors_carry_file_line_and_column(tmp_path):
    bad = tmp_path / "bad.pddl"
    bad.write_text("(define (domain d)\n  (:predicates (p))\n  (:action a :parameters (\n")
    with pytest.raises(pileplan.Error) as e:
        pileplan.plan(str(bad), str(PROBLEM))
    assert e.value.file == str(bad)
    assert isinstance(e.value.line, int) and e.value.line >= 3
    assert isinstance(e.value.column, int)
    with pytest.raises(pileplan.Error) as e:
        pileplan.plan(TINY_DOMAIN, "(define (problem p) (:domain switch) (:init (offf)) (:goal (on)))")
    assert e.value.file == "<problem>" and e.value.line == 1
    with pytest.raises(pileplan.Error) as e:
        pileplan.plan(TINY_DOMAIN, TINY_PROBLEM, search="nonsense")
    with pytest.raises(pileplan.Error) as e:
        pileplan.plan(TINY_DOMAIN, TINY_PROBLEM, time_limit=-1)
    assert e.value.field == "time_limit"


def test_validate_reports_the_failing_step():
    v = pileplan.validate(TINY_DOMAIN, TINY_PROBLEM, ["(turn-on)", "(turn-on)"])
    assert not v.valid and v.failed_step == 2 and "precondition" in v.message
    assert pileplan.validate(TINY_DOMAIN, TINY_PROBLEM, "(turn-on)\n").valid
    assert not pileplan.validate(TINY_DOMAIN, TINY_PROBLEM, [])


def test_plan_scene_of_fig1_has_the_safe_step(robot):
    p = pileplan.plan_scene(str(DOMAIN), str(FIG1), robot, clear=True)
    assert p.solved
    safe = [s for s in p.steps if s.safe]
    assert len(safe) == 1
    s = safe[0]
    assert s.action == "lift" and s.arguments[0] == "filters" and s.secured == "container"
    assert s.acting_hand != s.securing_hand
    assert s.details["ik"]["feasible"] is True
    assert len(s.details["ik"]["joint_values"]) == len(s.details["ik"]["joint_names"]) == 17
    assert p.stats["safe_variants"] >= 1
    assert p.stats["memory_limit_mb"] > 0  # half of the machine's memory unless told
    # A goal instead of clearing.
    g = pileplan.plan_scene(str(DOMAIN), str(FIG1), robot, goal="(away cup)")
    assert g.solved and g.steps[-1].ipc.startswith("(put-away")


def test_plan_scene_json_is_the_cli_output(cli, tmp_path):
    p = pileplan.plan_scene(str(DOMAIN), str(FIG1), str(ROBOT), clear=True)
    out = tmp_path / "plan.json"
    subprocess.run([cli, "plan", "--domain", str(DOMAIN), "--scene", str(FIG1), "--robot",
                    str(ROBOT), "--clear", "--format", "json", "--plan-file", str(out)],
                   check=True, capture_output=True)
    assert p.to_json() == out.read_text()
    assert json.loads(p.to_json())["steps"][0]["action"] == p.steps[0].action


def test_plan_scene_ik_threads_give_the_same_plan(robot):
    one = pileplan.plan_scene(str(DOMAIN), str(FIG1), robot, clear=True, ik_threads=1)
    two = pileplan.plan_scene(str(DOMAIN), str(FIG1), robot, clear=True, ik_threads=2)
    assert one.solved and one.to_json() == two.to_json()
    assert one.stats["ik_solves"] == two.stats["ik_solves"] > 0
    with pytest.raises(pileplan.Error) as e:
        pileplan.plan_scene(str(DOMAIN), str(FIG1), robot, clear=True, ik_threads=-1)
    assert "ik_threads" in str(e.value)


def test_plan_scene_clears_without_pushes_unless_told(robot):
    # As the CLI (SafePlanCli.AClearingPlanDoesWithoutPushes): this pile's only clearing plan
    # pushes box_8 while securing box_9.
    pile = ROOT / "tests" / "data" / "scenes" / "mutual_pair_in_a_pile.json"
    without = pileplan.plan_scene(str(DOMAIN), str(pile), robot, clear=True)
    assert not without.solved
    with_pushes = pileplan.plan_scene(str(DOMAIN), str(pile), robot, clear=True,
                                      clear_with_pushes=True)
    assert with_pushes.solved
    assert any(s.action == "push" for s in with_pushes.steps)


def test_plan_scene_walks_around_the_table_when_told(robot):
    # As the CLI (SafePlanCli.AWalkingRobotTakesTheFarBoxFromAnotherSideOfTheTable): the box
    # at the far edge of a deep table is out of reach from the origin.
    scene = ROOT / "tests" / "data" / "scenes" / "box_at_the_far_edge.json"
    stays = pileplan.plan_scene(str(DOMAIN), str(scene), robot, clear=True)
    assert not stays.solved
    walks = pileplan.plan_scene(str(DOMAIN), str(scene), robot, clear=True, walk_around=True)
    assert walks.solved
    far = [s for s in walks.steps if "far_box" in s.arguments]
    assert len(far) == 2
    for s in far:
        stand = s.details["stand"]
        assert stand["index"] >= 1
        x, y = stand["base"][0], stand["base"][1]
        assert abs(y) > 0.6 or x > 2.0  # beyond one of the table's other edges


def test_plan_scene_names_what_can_never_be_lifted(robot):
    scene = {"objects": [
        {"id": "table", "shape": "box", "extents": [1.2, 0.8, 0.04], "position": [0.8, 0, 0.78],
         "static": True},
        {"id": "floating", "shape": "box", "extents": [0.05, 0.05, 0.05],
         "position": [0.6, 0, 1.2]}]}
    p = pileplan.plan_scene(str(DOMAIN), scene, robot)
    assert p.status == "unsolvable" and "floating" in p.message and p.steps == []


def test_plan_scene_argument_errors(robot):
    with pytest.raises(pileplan.Error):
        pileplan.plan_scene(str(DOMAIN), str(FIG1), robot, clear=True, goal="(away cup)")
    with pytest.raises(pileplan.Error) as e:
        pileplan.plan_scene(str(DOMAIN), str(FIG1), robot, goal="(away nothing)")
    assert "nothing" in str(e.value)
    with pytest.raises(pileplan.Error) as e:
        pileplan.plan_scene(str(DOMAIN), str(FIG1), robot, hip="knee")


def test_plan_scene_clearance_options_as_the_cli(robot):
    # A wall between the robot and a small box: with the pile's clearance and plain steps
    # checked (the default), the wall goes first; collision=False is the paper's check, and so
    # are pile_clearance=False with check_reach=False here (the wall is not in the table's way).
    scene = {"objects": [
        {"id": "table", "shape": "box", "extents": [0.8, 1.2, 0.04], "position": [0.8, 0, 0.78],
         "static": True},
        {"id": "low", "shape": "box", "extents": [0.06, 0.06, 0.06], "position": [0.62, -0.2, 0.83]},
        {"id": "wall", "shape": "box", "extents": [0.04, 0.6, 0.4], "position": [0.52, -0.2, 1.0]}]}
    strict = pileplan.plan_scene(str(DOMAIN), scene, robot, goal="(away low)")
    assert strict.solved
    assert [s.action for s in strict.steps] == ["lift", "put-away", "lift", "put-away"]
    assert strict.steps[0].arguments[0] == "wall" and strict.steps[2].arguments[0] == "low"
    assert strict.steps[2].details["needs_away"] == ["wall"]
    paper = pileplan.plan_scene(str(DOMAIN), scene, robot, goal="(away low)", collision=False)
    assert len(paper.steps) == 2
    loose = pileplan.plan_scene(str(DOMAIN), scene, robot, goal="(away low)",
                                pile_clearance=False, check_reach=False)
    assert len(loose.steps) == 2
    with pytest.raises(pileplan.Error) as e:
        pileplan.plan_scene(str(DOMAIN), scene, robot, goal="(away low)", min_clearance=-1)
    assert "min_clearance" in str(e.value)


def test_plan_scene_places_the_robot_from_the_scene(robot):
    # The table at the origin, where the robot stands by default: refused; the scene's
    # robot_pose, or robot_pose=, places the robot in front of it; collision=False plans as the
    # paper (no link shapes to place).
    table = {"id": "table", "shape": "box", "extents": [0.8, 1.2, 0.04],
             "position": [0, 0, 0.78], "static": True}
    can = {"id": "can", "shape": "cylinder", "radius": 0.03, "height": 0.1,
           "position": [-0.2, 0, 0.85]}
    inside = {"objects": [table, can]}
    with pytest.raises(pileplan.Error) as e:
        pileplan.plan_scene(str(DOMAIN), inside, robot)
    assert 'overlaps the static object "table"' in str(e.value)
    placed = dict(inside, robot_pose={"position": [-0.8, 0, 0],
                                      "orientation": {"w": 1, "x": 0, "y": 0, "z": 0}})
    assert pileplan.plan_scene(str(DOMAIN), placed, robot).solved
    assert pileplan.plan_scene(str(DOMAIN), inside, robot, robot_pose=(-0.8, 0, 0, 0)).solved
    assert pileplan.plan_scene(str(DOMAIN), inside, robot, collision=False).solved


def test_plan_scene_stands_the_robot_at_a_perceived_table(robot):
    # A perceived scene: the table's top at z = 0, the pile at the origin, the camera at -x.
    scene = str(ROOT / "tests" / "data" / "scenes" / "perceived_learn17.json")
    with pytest.raises(pileplan.Error) as e:
        pileplan.plan_scene(str(DOMAIN), scene, robot)
    assert 'is on top of "table"' in str(e.value)
    p = pileplan.plan_scene(str(DOMAIN), scene, robot, robot_pose="table")
    assert p.solved, p.message
    x, y, z, yaw = p.stats["robot_placed_at"]
    assert x < -0.65 and z == pytest.approx(-0.8) and abs(yaw) < 0.1  # facing +x, the pile
    with pytest.raises(pileplan.Error):
        pileplan.plan_scene(str(DOMAIN), scene, robot, robot_pose="floor")


def test_plan_scene_with_an_eq_graph_plans_with_the_edges_beside_it(robot):
    # The block across three has no supporter in eq's graph; its `grounded` edge gives it one.
    scene = str(ROOT / "tests" / "data" / "scenes" / "block_across_three.json")
    graph = pileplan.support_graph(scene, strategy="eq")
    assert graph.supporters("top") == []
    p = pileplan.plan_scene(str(DOMAIN), scene, robot, clear=True, graph=graph)
    assert p.solved and p.steps[0].arguments[0] == "top"
