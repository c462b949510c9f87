import numpy as np
import pytest

import pileplan
from conftest import FIG1


def trace(step_at=None, n=400, rate=100.0):
    t = np.arange(n) / rate
    f = np.full(n, 1.0)
    if step_at is not None:
        f[int(step_at * rate):] += 2.0  # an object of 0.2 kg lands in the hand
    return t, f


def test_detect_fall_sees_a_step_and_not_a_flat_trace():
    t, f = trace(step_at=2.0)
    v = pileplan.detect_fall(t, f)
    assert v.fell and bool(v)
    assert v.time == pytest.approx(2.0, abs=0.1)
    assert v.sample == pytest.approx(200, abs=10)
    t, f = trace()
    quiet = pileplan.detect_fall(t, f)
    assert not quiet.fell and quiet.time is None and quiet.sample is None
    # A higher threshold than the step hides it.
    t, f = trace(step_at=2.0)
    assert not pileplan.detect_fall(t, f, threshold=5.0).fell


def test_filtered_trace_is_numpy_without_a_copy():
    t, f = trace(step_at=1.0)
    v = pileplan.detect_fall(list(t), list(f))
    assert isinstance(v.filtered, np.ndarray) and v.filtered.shape == (400,)
    assert not v.filtered.flags.owndata  # a view of the C++ vector, kept alive by a capsule
    assert v.filtered.max() == pytest.approx(v.max_filtered)


def test_detect_fall_argument_errors():
    t, f = trace()
    with pytest.raises(pileplan.Error) as e:
        pileplan.detect_fall(t, f[:-1])
    assert e.value.field == "forces"
    t2 = t.copy()
    t2[5] = t2[4]
    with pytest.raises(pileplan.Error) as e:
        pileplan.detect_fall(t2, f)
    assert e.value.field == "times[5]"
    with pytest.raises(pileplan.Error):
        pileplan.detect_fall(t, f, short_window=0)


def test_correct_confirms_or_refutes_the_uncertain_edge():
    g = pileplan.support_graph(str(FIG1))
    t, f = trace(step_at=2.0)
    fell = pileplan.correct(g, pileplan.detect_fall(t, f), target="filters",
                            secured="container", securing_hand="left")
    assert fell.corrected_initial.edge("filters", "container").label == "certain"
    assert fell.resulting.has_edge("left", "container")
    kept = pileplan.correct(g, False, target="filters", secured="container",
                            securing_hand="left")
    assert kept.corrected_initial.edge("filters", "container") is None
    resulting, corrected = kept
    assert corrected.edges == kept.corrected_initial.edges
    with pytest.raises(pileplan.Error):
        pileplan.correct(g, True, target="table", secured="box_1", securing_hand="left")
