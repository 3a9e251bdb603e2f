"""Batch checks against an independent oracle (tests/oracle.py)."""

import threading
import time

import numpy as np
import pytest

import hgpp
import oracle

SCENES = ["scenes/large-obstacle.ron", "scenes/narrow-passage.ron", "examples/modular-arm.ron"]


@pytest.mark.parametrize("path", SCENES)
def test_is_free_agrees_with_an_independent_check(root, path):
    scene = hgpp.Scene.load(root / path)
    rng = np.random.default_rng(7)
    configs = rng.uniform(-np.pi, np.pi, (20000, scene.dof))
    # Small angles too: a good share of free configurations near the
    # stretched arm.
    configs[::2] *= 0.3
    free = scene.is_free(configs)
    expected, decided = oracle.free(scene, configs)
    assert free.dtype == np.bool_ and free.shape == (len(configs),)
    assert decided.mean() > 0.99
    assert np.array_equal(free[decided], expected[decided])
    # Both answers occur often, so the comparison means something.
    assert expected[decided].sum() > 100 and (~expected[decided]).sum() > 100


def test_known_configurations(root):
    # The README's `render --config` example crosses obstacles 1 and 2
    # of narrow-passage (issue 19); the stretched arm along +y from its
    # base is clear of them.
    scene = hgpp.Scene.load(root / "scenes" / "narrow-passage.ron")
    crossing = [1.2, -0.3, 0.2, 0.1, -0.4, 0.3]
    assert scene.is_free(crossing) is False
    assert oracle.free(scene, crossing)[0][0] == False  # noqa: E712
    up = [np.pi / 2, 0, 0, 0, 0, 0]
    pts = oracle.joint_points(scene.base, scene.links, up)[0]
    assert pts[-1][1] > 40  # reaches high, past every obstacle's side
    assert scene.is_free(up) == bool(oracle.free(scene, up)[0][0])


def test_limits_and_non_finite_angles_are_not_free(root):
    scene = hgpp.Scene.load(root / "examples" / "modular-arm.ron")
    q = np.zeros(scene.dof)
    q[0] = np.pi / 2
    free_q = q.copy()
    assert scene.is_free(free_q) == bool(oracle.free(scene, free_q)[0][0])
    beyond = free_q.copy()
    beyond[1] = 2.7  # joint 2's limit is 2.6
    nan = free_q.copy()
    nan[3] = np.nan
    assert not scene.is_free(beyond)
    assert not scene.is_free(nan)


def test_is_free_is_deterministic_and_independent_of_batching(root):
    scene = hgpp.Scene.load(root / "scenes" / "large-obstacle.ron")
    configs = np.random.default_rng(11).uniform(-np.pi, np.pi, (50001, scene.dof))
    whole = scene.is_free(configs)
    assert np.array_equal(whole, scene.is_free(configs))
    pieces = np.concatenate([scene.is_free(c) for c in np.array_split(configs, 7)])
    assert np.array_equal(whole, pieces)
    # Lists, float32 and non-contiguous views give the same answers.
    assert np.array_equal(scene.is_free(configs[:100].tolist()), whole[:100])
    assert np.array_equal(scene.is_free(configs[::3]), whole[::3])
    assert np.array_equal(scene.is_free(configs.astype(np.float32)), scene.is_free(configs.astype(np.float32).astype(float)))
    assert scene.is_free(np.zeros((0, scene.dof))).shape == (0,)


def test_wrong_shapes_raise_configuration_error(root):
    scene = hgpp.Scene.load(root / "scenes" / "large-obstacle.ron")
    for bad in (np.zeros((3, 5)), np.zeros(7), np.zeros((2, 2, 6))):
        with pytest.raises(hgpp.ConfigurationError, match="6-link"):
            scene.is_free(bad)
    with pytest.raises(hgpp.ConfigurationError):
        scene.certify_motion(np.zeros(6), np.zeros(5))


def test_certify_motion_agrees_with_sampling(root):
    scene = hgpp.Scene.load(root / "scenes" / "large-obstacle.ron")
    rng = np.random.default_rng(5)
    pool = rng.uniform(-np.pi, np.pi, (4000, scene.dof)) * 0.5
    free, decided = oracle.free(scene, pool)
    certified = 0
    for a in pool[free & decided][:200]:
        b = a + rng.uniform(-0.1, 0.1, scene.dof)
        c = scene.certify_motion(a, b)
        assert isinstance(c, hgpp.Certificate)
        if c.certified:
            certified += 1
            t = np.linspace(0, 1, 200)[:, None]
            samples = a + t * (b - a)
            free, decided = oracle.free(scene, samples)
            assert np.all(free[decided])
            assert c.min_clearance > 0
    assert certified > 20


def test_the_gil_is_released_while_checking(root):
    scene = hgpp.Scene.load(root / "scenes" / "large-obstacle.ron")
    configs = np.random.default_rng(2).uniform(-np.pi, np.pi, (2_000_000, scene.dof))
    window = {}

    def check():
        window["enter"] = time.perf_counter()
        scene.is_free(configs)
        window["exit"] = time.perf_counter()

    worker = threading.Thread(target=check)
    stamps = []
    worker.start()
    while worker.is_alive():
        stamps.append(time.perf_counter())
        for _ in range(1000):
            pass
    worker.join()
    # The main thread runs Python only while the worker does not hold the
    # GIL: with it held through the check, no stamp falls in the middle of
    # the call (the edges allow for the switch interval).
    enter, exit_ = window["enter"], window["exit"]
    middle = [t for t in stamps if enter + 0.2 * (exit_ - enter) < t < exit_ - 0.2 * (exit_ - enter)]
    assert len(middle) > 10


def test_is_free_agrees_with_the_planners_start_check(root):
    # The planner refuses a start configuration that collides (its own
    # check, which names the link and obstacle): is_free must say the same.
    scene = hgpp.Scene.load(root / "examples" / "modular-arm.ron")
    scene.plan(seed=1)  # builds the global planner, so the next plans check the start at once
    rng = np.random.default_rng(23)
    configs = rng.uniform(-np.pi, np.pi, (4000, scene.dof)) * 0.5
    free = scene.is_free(configs)
    picked = np.concatenate([np.flatnonzero(free)[:15], np.flatnonzero(~free)[:15]])
    assert len(picked) == 30
    goal = scene.goal
    for q, is_free in zip(configs[picked], free[picked]):
        try:
            scene.plan(start_config=q, goal=goal, time_limit=0.001)
            refused = False
        except hgpp.QueryError as e:
            refused = "start" in str(e)
        assert refused == (not is_free), (q, str(is_free))
