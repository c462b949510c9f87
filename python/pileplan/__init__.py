"""pileplan: support relations and safe bimanual manipulation planning for piles.

Scenes in, support graphs and plans out, with the same library as the ``pileplan`` program:

    import pileplan
    scene = pileplan.load_scene("examples/scenes/fig1_coffee_filters.json")
    graph = pileplan.support_graph(scene)                   # α10N with UD, as the CLI
    for e in graph.edges:
        print(e.source, "->", e.target, e.label)
    robot = pileplan.Robot("examples/robots/armar3.urdf")
    plan = pileplan.plan_scene("domains/pile.pddl", scene, robot, clear=True)

Errors in input raise :class:`pileplan.Error` (with ``file``, ``line``, ``column`` and
``field`` where the C++ error has them). Long calls (analysis, search, IK, perception,
simulation) release the GIL. Poses are numpy 4×4 matrices; quaternions are (w, x, y, z) as in
the scene files. See docs/python.md.
"""

from __future__ import annotations

import json as _json
import os as _os
from typing import Any, Iterable, Mapping, Optional, Sequence, Tuple, Union

from . import _pileplan
from ._pileplan import (
    Edge,
    Error,
    Evaluation,
    FallVerdict,
    GroundTruth,
    IkResult,
    Object,
    Perception,
    Plan,
    Robot,
    Scene,
    ScenePlan,
    SceneStep,
    SupportGraph,
    Validation,
    detect_fall,
    generate_pile,
    load_cloud,
    load_scene,
    load_support_graph,
    load_truth,
    removal_truth,
)

__all__ = [
    "Correction", "Edge", "Error", "Evaluation", "FallVerdict", "GroundTruth", "IkResult",
    "Object", "Perception", "Plan", "Robot", "Scene", "ScenePlan", "SceneStep", "SupportGraph",
    "Validation", "correct", "detect_fall", "evaluate", "generate_pile", "load_scene",
    "load_cloud", "load_support_graph", "load_truth", "perceive", "plan", "plan_scene", "removal_truth",
    "run_closed_loop", "support_graph", "validate",
]

# The classes print as pileplan.X (in reprs and tracebacks), not pileplan._pileplan.X.
for _name in __all__:
    _obj = getattr(_pileplan, _name, None)
    if isinstance(_obj, type):
        _obj.__module__ = __name__

PathOrText = Union[str, "_os.PathLike[str]"]


def _text_or_path(value: PathOrText) -> str:
    return _os.fspath(value)


# --- scenes -----------------------------------------------------------------------------------

def _scene_from_dict(d: Mapping[str, Any], source: str = "<dict>") -> Scene:
    """A scene from the dict of a scene file (``{"objects": [...]}``); errors name the field."""
    return Scene.from_json(_json.dumps(d), source)


def _scene_to_dict(self: Scene) -> dict:
    """The scene as the dict of its scene file."""
    return _json.loads(self.to_json())


Scene.from_dict = staticmethod(_scene_from_dict)  # type: ignore[attr-defined]
Scene.to_dict = _scene_to_dict  # type: ignore[attr-defined]


def _scene(scene: Union[Scene, PathOrText, Mapping[str, Any]]) -> Scene:
    if isinstance(scene, Scene):
        return scene
    if isinstance(scene, Mapping):
        return _scene_from_dict(scene)
    return load_scene(_os.fspath(scene))


# --- support ----------------------------------------------------------------------------------

def support_graph(scene: Union[Scene, PathOrText, Mapping[str, Any]], strategy: str = "a10n",
                  ud: bool = True, **params: float) -> SupportGraph:
    """The support graph of a scene, as ``pileplan support``.

    strategy: ``"a0"``, ``"a10n"`` (default), ``"a10s"`` or ``"eq"`` (static equilibrium).
    ud: uncertainty detection (the paper's UD; not used by eq).
    params: ``alpha_max`` [deg], ``margin`` [m] (δc of a0/a10n/a10s), ``min_support_ratio``,
    ``polygon_sides``, and for eq ``eq_margin`` [m], ``rest_friction_steps``, ``friction_low``, ``friction_high``,
    ``mass_perturbation``, ``tilt`` [deg], ``density`` [kg/m³];
    defaults as the CLI's.
    """
    return _pileplan._support_graph(_scene(scene), strategy, ud, **params)


def _support_graph_to_dict(self: SupportGraph) -> dict:
    return _json.loads(self.to_json())


SupportGraph.to_dict = _support_graph_to_dict  # type: ignore[attr-defined]


def _truth(truth: Union[GroundTruth, SupportGraph, PathOrText, Iterable[Sequence[str]]]) -> GroundTruth:
    if isinstance(truth, GroundTruth):
        return truth
    if isinstance(truth, SupportGraph):
        return GroundTruth([(e.source, e.target) for e in truth.edges], "")
    if isinstance(truth, (str, _os.PathLike)):
        return load_truth(_os.fspath(truth))
    return GroundTruth([(str(a), str(b)) for a, b in truth], "")


def evaluate(hypothesis: SupportGraph,
             truth: Union[GroundTruth, SupportGraph, PathOrText, Iterable[Sequence[str]]]
             ) -> Evaluation:
    """Precision and recall of a hypothesis against ground truth (the paper's eq. 6).

    truth: a GroundTruth, a truth file's path, a SupportGraph or (supporter, supported) pairs.
    The truth is transitively reduced (over clusters of mutual support) before the comparison;
    ``missed`` and ``false_positives`` list the edges that differ.
    """
    return _pileplan._evaluate(hypothesis, _truth(truth))


# --- planning ---------------------------------------------------------------------------------

def plan(domain: PathOrText, problem: PathOrText, search: str = _pileplan.DEFAULT_SEARCH,
         time_limit: Optional[float] = None, memory_limit: Optional[int] = None) -> Plan:
    """A plan for a PDDL domain and problem (paths, or PDDL text), as ``pileplan plan``.

    Search outcomes are not exceptions: check ``plan.status`` (``"solved"``, ``"unsolvable"``,
    ``"time-limit"``, ...). time_limit in seconds, memory_limit in MB.
    """
    return _pileplan._plan(_text_or_path(domain), _text_or_path(problem), search, time_limit,
                           memory_limit)


def validate(domain: PathOrText, problem: PathOrText,
             plan: Union[Plan, Sequence[str], PathOrText]) -> Validation:
    """Checks a plan against the lifted PDDL semantics (as ``pileplan validate``).

    plan: a Plan, a list of steps such as ``"(pick-up b)"``, IPC plan text or a plan file.
    """
    if isinstance(plan, Plan):
        text, source = plan.to_ipc(), "<plan>"
    elif isinstance(plan, (list, tuple)):
        text, source = "\n".join(plan) + "\n", "<plan>"
    else:
        p = _os.fspath(plan)
        if p.lstrip()[:1] in ("(", ";") or p.strip() == "":
            text, source = p, "<plan>"
        else:
            with open(p, encoding="utf-8") as f:
                text, source = f.read(), p
    return _pileplan._validate(_text_or_path(domain), _text_or_path(problem), text, source)


def _robot(robot: Union[Robot, PathOrText]) -> Robot:
    return robot if isinstance(robot, Robot) else Robot(_os.fspath(robot))


def plan_scene(domain: PathOrText, scene: Union[Scene, PathOrText, Mapping[str, Any]],
               robot: Union[Robot, PathOrText], clear: Optional[bool] = None,
               goal: Optional[str] = None, problem: Optional[PathOrText] = None,
               graph: Optional[SupportGraph] = None, strategy: str = "eq", ud: bool = True,
               search: str = _pileplan.DEFAULT_SEARCH, time_limit: Optional[float] = None,
               memory_limit: Optional[int] = None,
               robot_pose: Union[Sequence[float], str, None] = None, hip: str = "full",
               collision: bool = True, min_clearance: float = 0.01,
               pile_clearance: bool = True, check_reach: bool = True, ik_threads: int = 0,
               clear_with_pushes: bool = False, walk_around: bool = False,
               **support: float) -> ScenePlan:
    """A plan for a pile scene with a robot, as ``pileplan plan --scene``.

    clear=True (the default when no goal is given) puts every movable object away; goal is a
    PDDL goal over scene ids such as ``"(away box_4)"``; problem (path or text) adds objects,
    facts and goals. graph: plan with this support graph instead of analysing the scene.
    Steps that might make an object fall are safe bimanual steps (``step.safe``), each
    checked by bimanual IK. robot_pose: the robot base in the scene (x, y, z, yaw), or
    ``"table"`` to stand it at the scene's table (the CLI's --place-robot: at the edge facing
    the camera, else the origin; ``stats["robot_placed_at"]`` says where); by default the
    scene's robot_pose, else the origin. min_clearance [m] between the links and from the
    scene's objects; pile_clearance=False: from the table only; check_reach=False: plain lifts
    and pushes not checked by IK; collision=False: the paper's check, IK for reach only and
    plain steps unchecked (the CLI's --min-clearance, --no-pile-clearance, --no-reach-check,
    --no-collision). Steps are checked when a plan uses them (docs/safe-plans.md), a plan's
    unchecked steps on ik_threads threads (0: one per core; the plan does not depend on it).
    memory_limit [MB]: by default half of the machine's memory (as the CLI), 0 for none.
    A clearing plan does without pushes unless clear_with_pushes (the CLI's
    --clear-with-pushes). walk_around=True (the CLI's --walk-around): a step the robot cannot
    take from its base may be taken from another side of the table; the step's
    ``details["stand"]`` says where (index and base x, y, z, yaw). strategy: the support analysis, static equilibrium by default (as the CLI's plan --scene;
    support_graph's default is the paper's a10n). support: the keyword arguments of
    :func:`support_graph`.
    """
    if goal is not None and clear:
        raise Error("plan_scene: give clear=True or a goal, not both")
    if clear is None:
        clear = goal is None and problem is None
    if not clear and goal is None and problem is None:
        raise Error("plan_scene: needs clear=True, a goal or a problem with a goal")
    place = isinstance(robot_pose, str)
    if place and robot_pose != "table":
        raise Error(f"plan_scene: robot_pose: expected (x, y, z, yaw) or \"table\", "
                    f"not {robot_pose!r}")
    return _pileplan._plan_scene(
        _text_or_path(domain), _scene(scene), _robot(robot), goal or "", bool(clear),
        _text_or_path(problem) if problem is not None else "", graph, strategy, ud, search,
        time_limit, memory_limit,
        list(robot_pose) if robot_pose is not None and not place else None, hip,
        bool(collision), float(min_clearance), bool(pile_clearance), bool(check_reach), place,
        int(ik_threads), bool(clear_with_pushes), bool(walk_around), **support)


# --- perception -------------------------------------------------------------------------------

def perceive(cloud: Any, colours: Any = None, debug: bool = False):
    """A scene from a point cloud, as ``pileplan perceive``.

    cloud: a PCD/PLY path, or a numpy array N×3 (unorganised) or H×W×3 (organised, NaN for
    invalid pixels), in metres in the camera frame; colours: uint8 of the same shape.
    Returns the Scene, or with debug=True a Perception (scene, table plane, segments, times).
    """
    if isinstance(cloud, _os.PathLike):
        cloud = _os.fspath(cloud)
    return _pileplan._perceive(cloud, colours, debug)


# --- monitoring -------------------------------------------------------------------------------

class Correction(Tuple[SupportGraph, SupportGraph]):
    """(resulting, corrected_initial): G_new and G_corr of Algorithm 1."""

    @property
    def resulting(self) -> SupportGraph:
        return self[0]

    @property
    def corrected_initial(self) -> SupportGraph:
        return self[1]


def correct(graph: SupportGraph, verdict: Union[FallVerdict, bool], target: str, secured: str,
            securing_hand: str) -> Correction:
    """The support graph after a safe step (Algorithm 1): the step acted on `target` while
    `securing_hand` secured `secured`; `verdict` says whether it fell into the hand.

    A fall confirms (target, secured), now certain, and the hand holds it in ``resulting``; no
    fall removes the edge.
    """
    fell = verdict.fell if isinstance(verdict, FallVerdict) else bool(verdict)
    return Correction(_pileplan._correct(graph, target, secured, securing_hand, fell))


# --- simulation -------------------------------------------------------------------------------

def run_closed_loop(domain: PathOrText, scene: Union[Scene, PathOrText, Mapping[str, Any]],
                    robot: Union[Robot, PathOrText], goal: Optional[str] = None,
                    strategy: str = "eq", ud: bool = True,
                    search: str = _pileplan.DEFAULT_SEARCH,
                    max_replans: int = _pileplan.DEFAULT_MAX_REPLANS,
                    time_limit: Optional[float] = None,
                    robot_pose: Sequence[float] = (0.0, 0.0, 0.0, 0.0), hip: str = "full",
                    explain_falls: bool = False, clear_with_pushes: bool = False,
                    walk_around: bool = False, **support: float) -> dict:
    """Plan, execute in the physics simulation, replan, as ``pileplan sim run``.

    Clears the pile unless a goal is given; strategy eq by default, as the CLI. Returns the report of ``sim run --format json``
    (outcome, steps, unintended_falls, cleared, ...) as a dict; with ``explain_falls`` each
    step's ``falls_explained`` says what the removal truth and the planning graph said of each
    fall (as ``sim run --explain-falls``). Clearing plans do without pushes unless
    clear_with_pushes (``--clear-with-pushes``). walk_around=True (``--walk-around``): the robot
    may take a step from another side of the table; such a step's ``stand`` in the report says
    where (x, y, z, yaw).
    """
    return _json.loads(_pileplan._run_closed_loop(
        _text_or_path(domain), _scene(scene), _robot(robot), goal or "", strategy, ud, search,
        max_replans, time_limit, list(robot_pose), hip, explain_falls, bool(clear_with_pushes),
        bool(walk_around), **support))
