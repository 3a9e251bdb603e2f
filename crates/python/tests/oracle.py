"""An independent collision check for the tests, in numpy alone: its own
forward kinematics, segment distances and point-in-polygon test, sharing
no code with hgpp. It answers only where every distance it compares is
clearly away from its threshold (by ``MARGIN``); elsewhere it abstains."""

import numpy as np

MARGIN = 1e-6


def joint_points(base, links, configs):
    """(M, n + 1, 2): base, joints and end effector of each configuration
    (relative angles: theta1 from +x, theta_k from link k - 1)."""
    configs = np.atleast_2d(np.asarray(configs, dtype=float))
    heading = np.cumsum(configs, axis=1)
    steps = np.stack([np.cos(heading), np.sin(heading)], axis=-1) * np.asarray(links)[None, :, None]
    pts = np.concatenate([np.zeros((len(configs), 1, 2)), np.cumsum(steps, axis=1)], axis=1)
    return pts + np.asarray(base, dtype=float)


def _point_segment(p, a, b):
    ab = b - a
    t = np.clip(np.sum((p - a) * ab, -1) / np.maximum(np.sum(ab * ab, -1), 1e-300), 0.0, 1.0)
    return np.linalg.norm(p - (a + t[..., None] * ab), axis=-1)


def _cross(o, a, b):
    return (a[..., 0] - o[..., 0]) * (b[..., 1] - o[..., 1]) - (a[..., 1] - o[..., 1]) * (b[..., 0] - o[..., 0])


def segment_distance(a, b, c, d):
    """Distance between segments ab and cd (broadcast). Where they cross,
    minus the depth of the crossing: the least distance of an end point
    from the other segment's line (a clear crossing is clearly negative)."""
    abc, abd, cda, cdb = _cross(a, b, c), _cross(a, b, d), _cross(c, d, a), _cross(c, d, b)
    crossing = (np.sign(abc) * np.sign(abd) < 0) & (np.sign(cda) * np.sign(cdb) < 0)
    dist = np.minimum.reduce(
        [_point_segment(a, c, d), _point_segment(b, c, d), _point_segment(c, a, b), _point_segment(d, a, b)]
    )
    ab, cd = np.linalg.norm(b - a, axis=-1), np.linalg.norm(d - c, axis=-1)
    depth = np.minimum(np.minimum(abs(abc), abs(abd)) / ab, np.minimum(abs(cda), abs(cdb)) / cd)
    return np.where(crossing, -depth, dist)


def _inside(p, poly):
    """Even-odd test of points p (..., 2) in polygon poly (k, 2)."""
    inside = np.zeros(p.shape[:-1], dtype=bool)
    for i in range(len(poly)):
        a, b = poly[i], poly[(i + 1) % len(poly)]
        straddles = (a[1] > p[..., 1]) != (b[1] > p[..., 1])
        x = a[0] + (p[..., 1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1] if b[1] != a[1] else 1e-300)
        inside ^= straddles & (p[..., 0] < x)
    return inside


def free(scene, configs):
    """(free, decided): whether each configuration is free, and whether
    that answer is clear of every threshold by MARGIN."""
    configs = np.atleast_2d(np.asarray(configs, dtype=float))
    pts = joint_points(scene.base, scene.links, configs)
    a, b = pts[:, :-1], pts[:, 1:]  # (M, n, 2) links
    radius = scene.thickness / 2.0  # (n,)
    collides = np.zeros(len(configs), dtype=bool)
    clear_hit = np.zeros(len(configs), dtype=bool)
    near = np.zeros(len(configs), dtype=bool)

    def compare(dist, threshold):
        nonlocal collides, clear_hit, near
        axes = tuple(range(1, dist.ndim))
        collides |= np.any(dist <= threshold, axis=axes)
        clear_hit |= np.any(dist < threshold - MARGIN, axis=axes)
        near |= np.any(np.abs(dist - threshold) <= MARGIN, axis=axes)

    w, h = scene.workspace
    # Walls: both ends of each link at least its radius inside (the base of
    # a thin arm is free by the scene's validity).
    for ends in (a, b):
        wall = np.minimum.reduce([ends[..., 0], ends[..., 1], w - ends[..., 0], h - ends[..., 1]])
        compare(wall, np.broadcast_to(radius, wall.shape))
    for poly in scene.obstacles:
        c, d = poly, np.roll(poly, -1, axis=0)
        dist = segment_distance(a[:, :, None], b[:, :, None], c[None, None], d[None, None]).min(axis=2)
        # An end point inside: the link is in the obstacle (unless that
        # point is within MARGIN of its boundary, which `dist` then shows).
        inside = _inside(a, poly) | _inside(b, poly)
        dist = np.where(inside & (dist > MARGIN), -1.0, dist)
        compare(dist, np.broadcast_to(radius, dist.shape))
    if scene.self_collision:
        n = scene.dof
        for i in range(n):
            for j in range(i + 2, n):
                dist = segment_distance(a[:, i], b[:, i], a[:, j], b[:, j])
                compare(dist, radius[i] + radius[j])
    within = np.all(np.abs(configs) <= scene.joint_limits, axis=1)
    return within & ~collides, clear_hit | ~near | ~within
