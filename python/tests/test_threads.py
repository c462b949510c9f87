"""Long calls release the GIL: Python code runs while a plan is searched in another thread."""
import threading
import time

import pileplan
from conftest import BLOCKS

DOMAIN = BLOCKS / "domain.pddl"
# Optimal search on a 9-block problem: long enough (a second or more) to watch.
PROBLEM = BLOCKS / "probBLOCKS-9-0.pddl"


def test_the_gil_is_released_while_planning():
    result = {}

    def work():
        result["plan"] = pileplan.plan(str(DOMAIN), str(PROBLEM), search="astar-lmcut",
                                       time_limit=60)

    t = threading.Thread(target=work)
    ticks = 0
    t.start()
    start = time.perf_counter()
    # While the search runs, this thread keeps running Python. A held GIL would stop it for
    # the whole search: a C++ call never gives the GIL up on its own.
    while t.is_alive():
        ticks += 1
        time.sleep(0.001)
    elapsed = time.perf_counter() - start
    t.join()
    assert result["plan"].solved
    assert elapsed > 0.05, "the search was too short to tell"
    assert ticks >= elapsed / 0.001 * 0.3
