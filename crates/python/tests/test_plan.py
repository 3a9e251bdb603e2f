"""Plans, re-checked independently: every configuration and a fine
sampling of the straight line between consecutive ones."""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import hgpp
import oracle

PAPER_SCENES = ["scenes/large-obstacle.ron", "scenes/narrow-passage.ron"]


def samples_between(configs, step=np.radians(0.1)):
    """The linear interpolation of consecutive rows, at most `step` apart in every joint."""
    out = [configs[:1]]
    for a, b in zip(configs[:-1], configs[1:]):
        n = max(1, int(np.ceil(np.max(np.abs(b - a)) / step)))
        t = np.linspace(0, 1, n + 1)[1:, None]
        out.append(a + t * (b - a))
    return np.concatenate(out)


def assert_plan_is_free(scene, plan, start, goal):
    q = plan.configurations
    assert q.dtype == np.float64 and q.ndim == 2 and q.shape[1] == scene.dof and len(q) >= 2
    tips = oracle.joint_points(scene.base, scene.links, q)[:, -1]
    assert np.linalg.norm(tips[0] - start) < 1e-3
    assert np.linalg.norm(tips[-1] - goal) < 1e-2
    assert np.all(scene.is_free(q))
    dense = samples_between(q)
    assert np.all(scene.is_free(dense))
    free, decided = oracle.free(scene, dense)
    assert np.all(free[decided]) and decided.mean() > 0.99
    # Each motion as unwrapped rows is the motion its certificate covers.
    assert len(plan.certificates) == len(q) - 1
    for a, b, c in zip(q[:-1], q[1:], plan.certificates):
        assert c.certified
        assert scene.certify_motion(a, b).certified


@pytest.mark.parametrize("path", PAPER_SCENES)
def test_plans_are_certified_and_free_along_the_straight_lines(root, path):
    scene = hgpp.Scene.load(root / path)
    plan = scene.plan(seed=1)
    assert plan.solved and plan.certified and plan.stage is not None and plan.failure is None
    assert_plan_is_free(scene, plan, scene.start, scene.goal)


def test_random_queries_plan_free_interpolations(root):
    scene = hgpp.Scene.load(root / "scenes" / "large-obstacle.ron")
    rng = np.random.default_rng(19)
    configs = rng.uniform(-0.6 * np.pi, 0.6 * np.pi, (5000, scene.dof))
    free, decided = oracle.free(scene, configs)
    pool = configs[free & decided]
    planned = 0
    for seed in range(6):
        # From one free configuration to the end effector of another: a
        # goal in free space and in reach.
        start_config, other = pool[2 * seed], pool[2 * seed + 1]
        goal = oracle.joint_points(scene.base, scene.links, other)[0, -1]
        plan = scene.plan(start_config=start_config, goal=goal, seed=seed, time_limit=5.0)
        if not plan.solved:
            continue
        planned += 1
        turned = plan.configurations[0] - start_config
        assert np.allclose(np.angle(np.exp(1j * turned)), 0, atol=1e-9)
        start = oracle.joint_points(scene.base, scene.links, start_config)[0, -1]
        assert_plan_is_free(scene, plan, start, goal)
    assert planned >= 3


def test_the_same_seed_gives_the_same_plan(root):
    scene = hgpp.Scene.load(root / "scenes" / "narrow-passage.ron")
    a, b = scene.plan(seed=3), scene.plan(seed=3)
    assert np.array_equal(a.configurations, b.configurations)


@pytest.mark.parametrize("name", ["hgpp", "paper", "rrt-connect"])
def test_every_registered_planner_plans_by_name(root, name):
    assert list(hgpp.planners())[0] == "hgpp" and name in hgpp.planners()
    scene = hgpp.Scene.load(root / "scenes" / "large-obstacle.ron")
    plan = scene.plan(planner=name, seed=1)
    assert plan.planner == name
    assert plan.solved
    q = plan.configurations
    assert np.all(scene.is_free(q))
    if plan.certified:
        assert np.all(scene.is_free(samples_between(q)))


def test_errors_are_typed(root):
    scene = hgpp.Scene.load(root / "scenes" / "large-obstacle.ron")
    with pytest.raises(hgpp.PlannerError, match="rrt-connect"):
        scene.plan(planner="astar")
    with pytest.raises(hgpp.QueryError, match="goal"):
        scene.plan(goal=(30, 20))  # inside the large obstacle
    with pytest.raises(hgpp.QueryError, match="out of reach"):
        scene.plan(goal=(59, 39))
    with pytest.raises(hgpp.QueryError, match="collides"):
        scene.plan(start_config=[0.6, 0, 0, 0, 0, 0])  # through the large obstacle
    with pytest.raises(hgpp.QueryError, match="not both"):
        scene.plan(start=(14, 26), start_config=np.zeros(6))
    with pytest.raises(ValueError):
        scene.plan(time_limit=-1)
    assert issubclass(hgpp.QueryError, hgpp.HgppError)


def hgpp_binary(root):
    """The `hgpp` binary `cargo test` or `cargo build` left, if any."""
    for profile in ("release", "debug"):
        path = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", root / "target")) / profile / "hgpp"
        if path.exists():
            return path
    return None


def without_times(value):
    if isinstance(value, dict):
        return {k: without_times(v) for k, v in value.items() if not k.endswith("_ms")}
    if isinstance(value, list):
        return [without_times(v) for v in value]
    return value


def test_to_json_is_what_hgpp_plan_json_prints(root):
    binary = hgpp_binary(root)
    if binary is None:
        pytest.skip("no hgpp binary in target/ (cargo build --release -p hgpp-cli makes one; .ci/run does)")
    path = root / "scenes" / "narrow-passage.ron"
    ours = json.loads(hgpp.Scene.load(path).plan(seed=2).to_json())
    out = subprocess.run([binary, "plan", path, "--json", "--seed", "2"], capture_output=True, text=True, check=True)
    theirs = json.loads(out.stdout)
    assert without_times(ours) == without_times(theirs)


def test_trajectory_follows_the_certified_motion_within_the_limits(root):
    scene = hgpp.Scene.load(root / "scenes" / "narrow-passage.ron")
    plan = scene.plan(seed=1)
    t = plan.trajectory(0.01)
    time, pos, vel, acc = t["time"], t["positions"], t["velocities"], t["accelerations"]
    assert np.all(np.diff(time) > 0) and time[0] == 0.0
    # The configurations are hit exactly, at rest, in order.
    q = plan.configurations
    assert np.array_equal(pos[t["waypoints"]], q)
    assert np.all(vel[t["waypoints"]] == 0.0)
    # Within the scene's limits (the defaults: 1 rad/s, 2 rad/s²), also by
    # finite differences of the samples.
    assert np.all(np.abs(vel) <= 1.0 + 1e-9) and np.all(np.abs(acc) <= 2.0 + 1e-9)
    mean_speed = np.abs(np.diff(pos, axis=0)) / np.diff(time)[:, None]
    assert np.all(mean_speed <= 1.0 + 1e-9)
    # Every sample lies on the straight line of its motion, so each is free.
    assert np.all(scene.is_free(pos))
    for k in range(len(q) - 1):
        a, b = t["waypoints"][k], t["waypoints"][k + 1]
        d = q[k + 1] - q[k]
        s = (pos[a : b + 1] - q[k]) @ d / (d @ d)
        assert np.allclose(q[k] + np.outer(s, d), pos[a : b + 1], atol=1e-9)
    with pytest.raises(ValueError):
        plan.trajectory(0.0)


def test_a_json_scene_is_the_ron_scene(root):
    ron = hgpp.Scene.load(root / "scenes" / "large-obstacle.ron")
    text = (root / "scenes" / "large-obstacle.json").read_text()
    js = hgpp.Scene.from_json(text, "large-obstacle.json")
    assert js.workspace == ron.workspace and np.array_equal(js.links, ron.links)
    configs = np.random.default_rng(5).uniform(-np.pi, np.pi, (2000, len(ron.links)))
    assert np.array_equal(js.is_free(configs), ron.is_free(configs))
    with pytest.raises(hgpp.SceneError) as e:
        hgpp.Scene.from_json('{"name": "x",\n "workspace": 3}', "bad.json")
    assert e.value.file == "bad.json" and e.value.line == 2
