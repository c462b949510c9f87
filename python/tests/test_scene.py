import json

import numpy as np
import pytest

import pileplan
from conftest import FIG1


def test_load_scene_gives_objects_with_poses():
    scene = pileplan.load_scene(str(FIG1))
    ids = [o.id for o in scene.objects]
    assert ids[0] == "table" and "filters" in ids and "container" in ids
    table = scene["table"]
    assert table.is_static and table.shape == "box"
    doc = json.loads(FIG1.read_text())
    for o, d in zip(scene.objects, doc["objects"]):
        assert o.id == d["id"]
        pose = o.pose
        assert isinstance(pose, np.ndarray) and pose.shape == (4, 4)
        np.testing.assert_allclose(pose[:3, 3], d["position"])
        np.testing.assert_allclose(pose[3], [0, 0, 0, 1])
        # The rotation part is a rotation.
        np.testing.assert_allclose(pose[:3, :3] @ pose[:3, :3].T, np.eye(3), atol=1e-12)
    assert "filters" in scene and "nothing" not in scene
    assert len(scene) == len(doc["objects"])
    assert repr(scene).startswith("<Scene 7 objects: table")
    assert repr(scene["table"]).startswith("Object('table', box, extents=[")


def test_dict_round_trip_keeps_the_scene():
    scene = pileplan.load_scene(str(FIG1))
    d = scene.to_dict()
    again = pileplan.Scene.from_dict(d)
    assert again.to_json() == scene.to_json()
    d["objects"][1]["position"][2] += 0.5
    moved = pileplan.Scene.from_dict(d)
    assert moved.objects[1].position[2] == pytest.approx(scene.objects[1].position[2] + 0.5)


def test_bad_field_names_the_field():
    d = json.loads(FIG1.read_text())
    d["objects"][2]["extents"] = [0.1, -0.2, 0.1]
    with pytest.raises(pileplan.Error) as e:
        pileplan.Scene.from_dict(d)
    assert e.value.file == "<dict>"
    assert e.value.field.startswith("objects[2]")
    assert "extents" in e.value.field
    assert isinstance(e.value, Exception)


def test_bad_file_names_the_file_and_line(tmp_path):
    p = tmp_path / "broken.json"
    p.write_text('{"objects": [\n  {"id": "a",\n  oops}\n]}\n')
    with pytest.raises(pileplan.Error) as e:
        pileplan.load_scene(str(p))
    assert e.value.file == str(p)
    assert e.value.line == 3
    assert str(p) in str(e.value)
    with pytest.raises(pileplan.Error) as e:
        pileplan.load_scene(str(tmp_path / "missing.json"))
    assert "missing.json" in str(e.value)
