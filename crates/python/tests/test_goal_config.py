"""Plans to a goal configuration end there (each angle up to whole turns),
re-checked independently along the straight lines between configurations."""

import numpy as np
import pytest

import hgpp
import oracle
from test_plan import samples_between


def free_configurations(scene, rng, count):
    """`count` random collision-free configurations (the oracle agrees)."""
    found = []
    while len(found) < count:
        q = rng.uniform(-np.pi, np.pi, size=(64, scene.dof))
        free, decided = oracle.free(scene, q)
        found.extend(q[free & decided & scene.is_free(q)])
    return np.array(found[:count])


def test_plans_end_at_the_goal_configuration(root):
    scene = hgpp.Scene.load(root / "scenes" / "large-obstacle.ron")
    rng = np.random.default_rng(5)
    for planner in ["hgpp", "rrt-connect"]:
        for goal in free_configurations(scene, rng, 3):
            plan = scene.plan(goal_config=goal, planner=planner, seed=1, time_limit=30.0)
            assert plan.certified
            q = plan.configurations
            turns = (q[-1] - goal) / (2 * np.pi)
            assert np.allclose(turns, np.round(turns), atol=1e-9)
            dense = samples_between(q)
            assert np.all(scene.is_free(dense))
            free, decided = oracle.free(scene, dense)
            assert np.all(free[decided])


def test_bad_goal_configurations_are_typed_errors(root):
    scene = hgpp.Scene.load(root / "scenes" / "large-obstacle.ron")
    with pytest.raises(hgpp.QueryError, match="2 angles but the robot has 6"):
        scene.plan(goal_config=np.array([0.1, 0.2]))
    with pytest.raises(hgpp.QueryError, match="not both"):
        scene.plan(goal=(45.0, 20.0), goal_config=np.zeros(6))
    with pytest.raises(hgpp.QueryError, match="paper planner"):
        scene.plan(goal_config=np.zeros(6), planner="paper")
