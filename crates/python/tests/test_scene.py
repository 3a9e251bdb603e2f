"""Scenes: loading, the constructor, and errors with their place."""

import numpy as np
import pytest

import hgpp
from oracle import joint_points


def test_load_reads_the_file_and_the_constructor_builds_the_same_scene(root):
    loaded = hgpp.Scene.load(root / "scenes" / "narrow-passage.ron")
    built = hgpp.Scene(
        workspace=loaded.workspace,
        obstacles=[o.tolist() for o in loaded.obstacles],  # plain lists
        base=list(loaded.base),
        links=loaded.links,  # a numpy array
        start=loaded.start,
        goal=np.array(loaded.goal),
    )
    assert built.dof == loaded.dof == len(loaded.links)
    assert built.reach == pytest.approx(loaded.links.sum())
    configs = np.random.default_rng(3).uniform(-np.pi, np.pi, (2000, loaded.dof))
    # The same scene answers the same everywhere.
    assert np.array_equal(built.is_free(configs), loaded.is_free(configs))
    assert built.start == loaded.start and built.goal == loaded.goal


def test_joint_points_are_the_forward_kinematics(root):
    scene = hgpp.Scene.load(root / "examples" / "modular-arm.ron")
    q = np.random.default_rng(1).uniform(-1, 1, scene.dof)
    assert np.allclose(scene.joint_points(q), joint_points(scene.base, scene.links, q)[0], atol=1e-9)


def test_modular_arm_fields_reach_python(root):
    scene = hgpp.Scene.load(root / "examples" / "modular-arm.ron")
    text = (root / "examples" / "modular-arm.ron").read_text()
    assert scene.self_collision and "self_collision: true" in text
    # A limit of pi or more is no limit: infinity.
    assert np.isinf(scene.joint_limits[0]) and np.all(scene.joint_limits[1:] == 2.6)
    assert np.all(scene.thickness > 0)


def position_of(text, needle):
    """1-based line and column of the first `needle` in `text`."""
    offset = text.index(needle)
    line = text.count("\n", 0, offset) + 1
    column = offset - (text.rfind("\n", 0, offset) + 1) + 1
    return line, column


def test_scene_error_names_the_line_and_column_of_the_bad_value(root):
    text = (root / "scenes" / "large-obstacle.ron").read_text()
    bad = text.replace("links: [8.0, 8.0, 8.0, 8.0, 8.0, 8.0]", "links: [8.0, 8.0, -8.0, 8.0, 8.0, 8.0]")
    with pytest.raises(hgpp.SceneError) as caught:
        hgpp.Scene.from_ron(bad, file="bad.ron")
    e = caught.value
    assert isinstance(e, hgpp.HgppError)
    assert e.file == "bad.ron"
    line, column = position_of(bad, "-8.0")
    assert (e.line, e.column) == (line, column)
    assert str(e).startswith(f"bad.ron:{line}:{column}: ")
    assert e.problems[0][:2] == (line, column)


def test_scene_error_of_a_syntax_error_has_its_place():
    text = "(\n  name: \"x\",\n  workspace: (width: 10, height: 10),\n  robot: (base: (1, 1), links: [1 2]),\n)"
    with pytest.raises(hgpp.SceneError) as caught:
        hgpp.Scene.from_ron(text)
    assert caught.value.line == 4
    assert caught.value.file == "<string>"


def test_a_missing_file_is_a_scene_error_naming_it(tmp_path):
    path = tmp_path / "none.ron"
    with pytest.raises(hgpp.SceneError) as caught:
        hgpp.Scene.load(path)
    assert caught.value.file == str(path) and caught.value.line is None
    assert str(path) in str(caught.value)


def test_the_constructor_validates_as_files_do():
    square = [(4, 4), (6, 4), (6, 6), (4, 6)]
    good = dict(workspace=(10, 10), obstacles=[square], base=(1, 1), links=[2, 2])
    hgpp.Scene(**good)
    # A vertex outside the workspace, an overlapping obstacle, a goal inside
    # an obstacle: every problem reported, each naming its value.
    with pytest.raises(hgpp.SceneError) as caught:
        hgpp.Scene(**dict(good, obstacles=[square, [(5, 5), (12, 5), (5, 7)]]))
    assert "obstacle 1, vertex 1" in str(caught.value) and "outside the workspace" in str(caught.value)
    with pytest.raises(hgpp.SceneError) as caught:
        hgpp.Scene(**dict(good, obstacles=[square, [(5, 5), (7, 5), (7, 7), (5, 7)]]))
    assert "obstacle 1 overlaps obstacle 0" in str(caught.value)
    with pytest.raises(hgpp.SceneError) as caught:
        hgpp.Scene(**good, start=(3, 1), goal=(5, 5))
    assert "goal" in str(caught.value) and caught.value.line is None
    with pytest.raises(hgpp.SceneError, match="needs a goal"):
        hgpp.Scene(**good, start=(3, 1))
    with pytest.raises(hgpp.SceneError, match="joint_limits|limit"):
        hgpp.Scene(**good, joint_limits=[1.0])
    with pytest.raises(ValueError, match="obstacle 0"):
        hgpp.Scene(**dict(good, obstacles=[[(1, 2, 3)]]))


def test_start_config_sets_the_start_point():
    scene = hgpp.Scene((10, 10), [], (1, 1), [2, 2], start_config=[0.0, 0.0], goal=(1, 3))
    assert scene.start == pytest.approx((5.0, 1.0))
    assert np.array_equal(scene.start_config, [0.0, 0.0])
