import numpy as np
import pytest

import pileplan


def test_robot_reads_the_urdf_and_config(robot):
    assert robot.name
    assert robot.base_frame in robot.links
    assert len(robot.ik_variables("yaw")) == 15
    assert len(robot.ik_variables("full")) == 17
    assert repr(robot) == f"<Robot {robot.name} from {robot.urdf}>"
    assert robot.config_path.endswith("armar3_upper_body.json")


def test_fk_then_ik_reaches_the_poses(robot):
    names = robot.ik_variables("yaw")
    q = np.zeros(len(names))
    q[3] = 0.3  # the left shoulder away from rest
    poses = robot.fk(q)
    assert poses["left"].shape == (4, 4) and poses["right"].shape == (4, 4)
    r = robot.ik(poses["left"], poses["right"])
    assert r.feasible and bool(r)
    assert r.left_residual[0] < 1e-3 and r.right_residual[0] < 1e-3
    again = robot.fk(r.joints)
    np.testing.assert_allclose(again["left"][:3, 3], poses["left"][:3, 3], atol=2e-3)
    assert r.joint_names == names and r.joint_values.shape == (15,)


def test_ik_targets_in_every_form(robot):
    poses = robot.fk({})
    left, right = poses["left"], poses["right"]
    # (position, quaternion w x y z) of the same pose.
    from math import sqrt
    R = left[:3, :3]
    w = sqrt(max(0.0, 1 + R[0, 0] + R[1, 1] + R[2, 2])) / 2
    quat = (w, (R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w),
            (R[1, 0] - R[0, 1]) / (4 * w))
    assert robot.ik((left[:3, 3], quat), right).feasible
    assert robot.ik(left[:3, 3], {"position": right[:3, 3], "axis": [0, 0, 1]},
                    hip="full").joint_values.shape == (17,)
    # Out of reach: infeasible, not an exception.
    far = np.eye(4)
    far[:3, 3] = [5, 0, 1]
    assert not robot.ik(far, right, max_restarts=2).feasible


def test_bad_targets_and_files_raise_errors(robot, tmp_path):
    with pytest.raises(pileplan.Error) as e:
        robot.ik(np.ones((3, 3)), robot.fk({})["right"])
    assert e.value.field == "left"
    with pytest.raises(pileplan.Error) as e:
        robot.ik(([0, 0, 1], (2, 0, 0, 0)), robot.fk({})["right"])
    assert e.value.field == "left.quaternion"
    with pytest.raises(pileplan.Error) as e:
        robot.fk({"no_such_joint": 1})
    with pytest.raises(pileplan.Error) as e:
        robot.ik(robot.fk({})["left"], robot.fk({})["right"], hip="knee")
    bad = tmp_path / "r.urdf"
    bad.write_text("<robot name='x'><link name='a'/>")
    with pytest.raises(pileplan.Error) as e:
        pileplan.Robot(str(bad))
    assert str(tmp_path) in str(e.value)
