import numpy as np
import pytest

import pileplan
from conftest import ROOT

CLOUD = ROOT / "tests" / "data" / "pointclouds" / "mosd" / "learn17.pcd"


def test_perceive_a_recorded_cloud():
    scene = pileplan.perceive(str(CLOUD))
    ids = [o.id for o in scene.objects]
    assert ids[-1] == "table" and scene["table"].is_static
    assert len(ids) >= 2
    assert scene.camera_pose.shape == (4, 4)
    # The perceived scene goes on into the support analysis.
    g = pileplan.support_graph(scene)
    assert any(e.source == "table" for e in g.edges)


def test_load_cloud_gives_views_of_the_file():
    points, colours = pileplan.load_cloud(str(CLOUD))
    assert points.shape == (480, 640, 3) and points.dtype == np.float32
    assert colours.shape == (480, 640, 3) and colours.dtype == np.uint8
    assert not points.flags.owndata and not colours.flags.owndata
    assert np.isnan(points[..., 2]).any() and np.nanmin(points[..., 2]) > 0  # camera frame


def test_perceive_numpy_gives_the_scene_of_the_file():
    from_file = pileplan.perceive(str(CLOUD), debug=True)
    points, colours = pileplan.load_cloud(str(CLOUD))
    # Organised H×W×3 with NaN pixels: the same cloud, the same scene.
    assert pileplan.perceive(points, colours).to_json() == from_file.scene.to_json()
    assert pileplan.perceive(points).to_json() == from_file.scene.to_json()
    # Unorganised N×3 (the finite points): a scene with the table and the objects on it.
    flat = points.reshape(-1, 3)
    flat = flat[np.isfinite(flat).all(axis=1)]
    scene = pileplan.perceive(flat)
    assert "table" in scene and len(scene) >= 2
    # Debug data: the segments, the table's inliers, the cloud in the world frame.
    p = from_file
    assert p.points.shape == (480 * 640, 3) and not p.points.flags.owndata
    assert len(p.segments) >= len(p.scene.objects) - 1
    assert set(p.segments[0]) >= {"id", "fitted", "indices"}
    assert p.table_inliers.size > 1000
    inliers = p.points[p.table_inliers]
    assert np.abs(inliers[:, 2]).max() < 0.02  # the table top is z = 0 in the world frame


def test_perceive_errors():
    with pytest.raises(pileplan.Error) as e:
        pileplan.perceive(np.zeros((10, 2)))
    assert e.value.field == "cloud"
    with pytest.raises(pileplan.Error) as e:
        pileplan.perceive(np.full((10, 3), np.nan))
    assert e.value.field == "cloud"
    with pytest.raises(pileplan.Error) as e:
        pileplan.perceive(str(ROOT / "no_such.pcd"))
    assert "no_such.pcd" in str(e.value)
