"""Shared paths of the pytest suite: the same data as the C++ tests, in the source tree."""
import os
import pathlib
import shutil

import pytest

ROOT = pathlib.Path(os.environ.get("PILEPLAN_SOURCE_DIR",
                                   pathlib.Path(__file__).resolve().parents[2]))
SCENES = ROOT / "examples" / "scenes"
FIG1 = SCENES / "fig1_coffee_filters.json"
ROBOT = ROOT / "examples" / "robots" / "armar3_upper_body.urdf"
DOMAIN = ROOT / "domains" / "pile.pddl"
BLOCKS = ROOT / "tests" / "data" / "pddl" / "ipc" / "blocks"


def pileplan_binary():
    """The CLI built beside the module (CTest passes its path), for same-output checks."""
    p = os.environ.get("PILEPLAN_BINARY")
    if p and os.path.exists(p):
        return p
    return shutil.which("pileplan")


@pytest.fixture(scope="session")
def cli():
    p = pileplan_binary()
    if p is None:
        pytest.skip("the pileplan program is not built")
    return p


@pytest.fixture(scope="session")
def robot():
    import pileplan
    return pileplan.Robot(str(ROBOT))
