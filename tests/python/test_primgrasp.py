"""The primgrasp Python module against the command: the same JSON for the same input (a scene
file, a numpy cloud made from a bundled PCD), one-line errors as ValueError / OSError /
TypeError, numpy poses, and the same results from two threads at once as one after the other."""
import json
import os
import subprocess
import threading

import numpy as np
import pytest

import primgrasp

SOURCE = os.environ.get("PRIMGRASP_SOURCE_DIR",
                        os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("PRIMGRASP_CLI", "primgrasp")
BOTTLE_SCENE = os.path.join(SOURCE, "examples", "scenes", "bottle.json")
CAN_SCENE = os.path.join(SOURCE, "examples", "scenes", "can.json")
BOTTLE_CLOUD = os.path.join(SOURCE, "examples", "clouds", "bottle.pcd")


def without_timing(document):
    """The result JSON without its wall-clock times (the only fields that differ by run) and
    the input file it names (a plan from an array or a Scene has none)."""
    document = json.loads(document) if isinstance(document, str) else document
    document.pop("timing_ms", None)
    document.pop("input", None)
    return document


def cli_json(*args):
    run = subprocess.run([CLI, *args], capture_output=True, text=True, check=True)
    return run.stdout


def test_plan_of_a_scene_file_equals_the_cli_json():
    result = primgrasp.plan(BOTTLE_SCENE, method="both")
    assert without_timing(result.to_json()) == without_timing(
        cli_json("plan", BOTTLE_SCENE, "--json", "--method", "both"))


def test_plan_of_a_numpy_cloud_equals_the_cli_json_of_its_pcd():
    cloud = primgrasp.load_cloud(BOTTLE_CLOUD)
    assert cloud.shape == (240, 320, 3) and cloud.dtype == np.float32
    assert np.isnan(cloud).any()  # the organized cloud keeps its invalid pixels
    result = primgrasp.plan(cloud, top_k=3)
    assert result.frame == "camera"
    assert without_timing(result.to_json()) == without_timing(
        cli_json("plan", BOTTLE_CLOUD, "--json", "--top-k", "3"))
    assert result.objects and result.objects[0].grasps


def test_float64_and_unorganized_clouds_are_accepted():
    cloud = primgrasp.load_cloud(BOTTLE_CLOUD).astype(np.float64)
    organized = primgrasp.extract(cloud)
    points = cloud.reshape(-1, 3)
    unorganized = primgrasp.extract(points)
    assert organized.table is not None and unorganized.table is not None
    assert len(organized.objects) >= 1 and len(unorganized.objects) >= 1
    # The same table plane either way, within 5 mm and 1 deg (RANSAC on the same points).
    assert abs(organized.table.offset - unorganized.table.offset) < 5e-3
    assert np.dot(organized.table.normal, unorganized.table.normal) > np.cos(np.radians(1))


def test_grasp_poses_are_numpy_and_tool_frames_follow_the_palm():
    hand = primgrasp.Hand.barrett()
    result = primgrasp.plan(BOTTLE_SCENE, hand=hand, top_k=3)
    grasp = result.objects[0].grasps[0]
    assert grasp.id == "bottle/1" and grasp.rank == 1
    assert isinstance(grasp.pose, np.ndarray) and grasp.pose.shape == (4, 4)
    np.testing.assert_allclose(grasp.tcp_pose, grasp.pose @ hand.T_palm_tcp, atol=1e-12)
    np.testing.assert_allclose(grasp.flange_pose, grasp.pose @ hand.T_palm_flange, atol=1e-12)
    np.testing.assert_allclose(grasp.approach, grasp.pose[:3, 2], atol=1e-12)
    assert grasp.force_closure and grasp.epsilon > 0
    assert set(grasp.joints) == set(hand.joints)


def test_moveit_json_has_one_grasp_message_per_grasp():
    result = primgrasp.plan(BOTTLE_SCENE, top_k=2)
    messages = json.loads(result.to_moveit())
    assert [m["id"] for m in messages] == ["bottle/1", "bottle/2"]
    assert messages[0]["grasp_pose"]["header"]["frame_id"] == "table"
    assert messages[0]["allowed_touch_objects"] == ["bottle", "table"]


def test_keywords_are_the_request_fields():
    fast = primgrasp.plan(BOTTLE_SCENE, top_k=2, density=1, grasp={"max_backoffs": 0,
                                                                     "compute_volume": False})
    assert len(fast.objects[0].grasps) <= 2
    assert all(g.volume == 0 for g in fast.objects[0].grasps)
    with pytest.raises(TypeError, match="plan\\(\\): unknown keyword 'topk'"):
        primgrasp.plan(BOTTLE_SCENE, topk=2)
    with pytest.raises(TypeError, match="unknown parameter 'plane_distanc'"):
        primgrasp.extract(BOTTLE_CLOUD, plane_distanc=0.01)


def test_bad_input_raises_with_the_one_line_cpp_message():
    with pytest.raises(ValueError) as shape:
        primgrasp.plan(np.zeros((10, 2)))
    assert str(shape.value) == (
        "cloud: expected an (N,3) or (H,W,3) array of floats, got shape (10, 2) of dtype float64")
    with pytest.raises(OSError) as missing:
        primgrasp.plan("no/such/scene.json")
    assert str(missing.value) == "no/such/scene.json: no such file"
    with pytest.raises(ValueError) as top_k:
        primgrasp.plan(BOTTLE_SCENE, top_k=0)
    assert str(top_k.value) == "PlanRequest.top_k: must be >= 1, got 0"
    with pytest.raises(ValueError) as density:
        primgrasp.extract(BOTTLE_CLOUD, plane_distance=-1.0)
    assert "plane_distance" in str(density.value)
    for error in (shape.value, missing.value, top_k.value, density.value):
        assert "\n" not in str(error)


def test_two_threads_at_once_give_the_results_of_one_after_the_other():
    inputs = [BOTTLE_SCENE, CAN_SCENE]
    sequential = [without_timing(primgrasp.plan(f, method="both").to_json()) for f in inputs]
    parallel = [None, None]

    def run(i):
        parallel[i] = without_timing(primgrasp.plan(inputs[i], method="both").to_json())

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert parallel == sequential


def test_scene_and_input_objects_plan_like_their_files():
    scene = primgrasp.Scene.load(BOTTLE_SCENE)
    assert scene.frame == "table" and scene.objects == ["bottle"] and scene.has_table
    from_scene = primgrasp.plan(scene, top_k=2)
    from_input = primgrasp.plan(primgrasp.load_input(BOTTLE_SCENE), top_k=2)
    assert without_timing(from_scene.to_json()) == without_timing(from_input.to_json())


def test_table_clearance_keyword_plans_as_the_cli_option_and_keeps_the_contacts_above_it():
    case = os.path.join(SOURCE, "examples", "scenes", "spectacle_case.json")
    raised = primgrasp.plan(case, table_clearance=0.01)
    assert without_timing(raised.to_json()) == without_timing(
        cli_json("plan", case, "--json", "--table-clearance", "10"))
    grasps = raised.objects[0].grasps
    assert grasps
    # Fingers 10 mm clear of the table (z = 0 in the scene's frame) touch it no lower.
    assert min(c.position[2] for g in grasps for c in g.contacts) >= 0.01 - 1e-9
    assert min(c.position[2] for g in primgrasp.plan(case).objects[0].grasps
               for c in g.contacts) < 0.01
    with pytest.raises(ValueError, match="PlanRequest.table_clearance: must be finite and >= 0"):
        primgrasp.plan(case, table_clearance=-0.001)


def test_robustness_size_sigma_keyword_is_the_spread_the_json_reports():
    robust = primgrasp.plan(BOTTLE_SCENE, top_k=3,
                            robustness={"samples": 4, "size_sigma": 0.002})
    spread = json.loads(robust.to_json())["objects"][0]["robust_spread"]
    assert spread["size_sigma"] == 0.002
    with pytest.raises(ValueError, match="PlanRequest.robustness.size_sigma: must be finite"):
        primgrasp.plan(BOTTLE_SCENE, robustness={"size_sigma": -1.0})


def test_robustness_keyword_adds_the_robust_scores_to_every_grasp():
    nominal = primgrasp.plan(BOTTLE_SCENE, top_k=3)
    assert all(g.p_force_closure is None for g in nominal.objects[0].grasps)
    robust = primgrasp.plan(BOTTLE_SCENE, top_k=3,
                            robustness={"samples": 4, "position_sigma": [0.002] * 3})
    grasps = robust.objects[0].grasps
    assert grasps
    for g in grasps:
        assert 0.0 <= g.p_force_closure <= 1.0
        assert 0.0 <= g.epsilon_q25
    # The shortlist ranks first (RobustnessRequest::max_failed), each part in the nominal order.
    listed = [g.robust_shortlisted for g in grasps]
    assert listed == sorted(listed, reverse=True)
    assert listed[0]
    with pytest.raises(ValueError, match="PlanRequest.robustness.samples: must be within"):
        primgrasp.plan(BOTTLE_SCENE, robustness={"samples": 0})
    with pytest.raises(ValueError, match="PlanRequest.robustness.stop_error: must be within"):
        primgrasp.plan(BOTTLE_SCENE, robustness={"stop_error": 0.5})
