//! Scenes and independent geometric checks shared by the integration tests.
//!
//! Nothing here uses the crate under test: free space, triangle sweeps and
//! winding numbers are computed from the geometry crate and plain maths.

#![allow(dead_code)]

use fixtures::{poly, rect};
use geometry::{Point, Polygon, Segment, Workspace, orientation, pt};
use homotopy::HomotopySignature;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

pub fn path(vs: &[(f64, f64)]) -> Vec<Point> {
    vs.iter().map(|&(x, y)| pt(x, y)).collect()
}

/// `a` followed by `b`, which must start where `a` ends.
pub fn join(a: &[Point], b: &[Point]) -> Vec<Point> {
    assert_eq!(a.last(), b.first(), "paths must meet");
    a.iter().chain(&b[1..]).copied().collect()
}

pub fn reversed(a: &[Point]) -> Vec<Point> {
    a.iter().rev().copied().collect()
}

#[derive(Clone, Debug)]
pub struct Scene {
    pub name: &'static str,
    pub workspace: Workspace,
    pub obstacles: Vec<Polygon>,
}

/// Scenes covering the awkward cases: a cut through another obstacle, an
/// obstacle inside a pocket, non-convex shapes, obstacles touching each other
/// and the walls.
pub fn scenes() -> Vec<Scene> {
    vec![
        Scene {
            name: "mixed",
            workspace: Workspace::new(20.0, 12.0),
            obstacles: vec![
                rect(3.0, 2.0, 7.0, 3.5), // A, below B
                rect(3.5, 6.0, 6.5, 8.0), // B
                // U open upwards.
                poly(&[
                    (9.0, 2.0),
                    (13.0, 2.0),
                    (13.0, 7.0),
                    (12.0, 7.0),
                    (12.0, 3.0),
                    (10.0, 3.0),
                    (10.0, 7.0),
                    (9.0, 7.0),
                ]),
                poly(&[(15.0, 2.0), (18.0, 3.0), (16.0, 5.5)]),
                rect(15.5, 9.0, 16.5, 12.0), // touches the top wall
                rect(8.5, 9.0, 10.0, 10.0),  // these two touch
                rect(10.0, 9.5, 11.5, 10.5), // along part of an edge
                rect(1.0, 0.0, 2.0, 3.0),    // touches the bottom wall
            ],
        },
        Scene {
            name: "pocket",
            workspace: Workspace::new(14.0, 10.0),
            obstacles: vec![
                // An arch open downwards with a square inside: the square's cut
                // has a piece in the pocket and one above the arch.
                poly(&[
                    (2.0, 3.0),
                    (3.0, 3.0),
                    (3.0, 7.0),
                    (7.0, 7.0),
                    (7.0, 3.0),
                    (8.0, 3.0),
                    (8.0, 8.0),
                    (2.0, 8.0),
                ]),
                rect(4.5, 4.0, 5.5, 5.0),
                // A C open to the right.
                poly(&[
                    (9.5, 1.0),
                    (13.0, 1.0),
                    (13.0, 2.0),
                    (10.5, 2.0),
                    (10.5, 5.0),
                    (13.0, 5.0),
                    (13.0, 6.0),
                    (9.5, 6.0),
                ]),
                poly(&[(10.0, 7.5), (12.0, 7.0), (11.0, 9.0)]),
            ],
        },
        Scene {
            name: "stacked",
            workspace: Workspace::new(12.0, 10.0),
            obstacles: vec![
                rect(2.0, 2.0, 10.0, 3.0),
                rect(3.0, 4.0, 9.0, 5.0),
                rect(4.0, 6.0, 8.0, 7.0),
                // Rests on the top one: a contact, not a passage.
                rect(5.0, 7.0, 7.0, 8.0),
            ],
        },
    ]
}

/// Whether `p` is in the workspace and outside every obstacle's interior.
pub fn point_free(scene: &Scene, p: Point) -> bool {
    scene.workspace.contains(p) && scene.obstacles.iter().all(|o| !o.contains_strictly(p))
}

/// Whether no point of the segment is strictly inside an obstacle.
pub fn segment_free(scene: &Scene, a: Point, b: Point) -> bool {
    let s = Segment::new(a, b);
    scene.workspace.contains_segment(&s)
        && scene
            .obstacles
            .iter()
            .all(|o| !o.segment_enters_interior(&s))
}

pub fn path_free(scene: &Scene, p: &[Point]) -> bool {
    p.windows(2).all(|w| segment_free(scene, w[0], w[1]))
}

fn strictly_inside_triangle(p: Point, a: Point, b: Point, c: Point) -> bool {
    let o1 = orientation(a, b, p);
    let o2 = orientation(b, c, p);
    let o3 = orientation(c, a, p);
    o1 != geometry::Orientation::Collinear && o1 == o2 && o2 == o3
}

/// Whether the closed triangle `abc` holds no point of any obstacle's
/// interior. When no edge of the triangle enters an obstacle's (connected)
/// interior, that interior is either inside the triangle or disjoint from
/// it, which one interior point decides.
pub fn triangle_free(scene: &Scene, a: Point, b: Point, c: Point) -> bool {
    if !(segment_free(scene, a, b) && segment_free(scene, b, c) && segment_free(scene, c, a)) {
        return false;
    }
    scene
        .obstacles
        .iter()
        .all(|o| !strictly_inside_triangle(o.interior_point(), a, b, c))
}

/// The winding number of the closed polyline `lp` (first point = last
/// point) about `p`, from the sum of the turning angles seen from `p`.
pub fn winding_number(lp: &[Point], p: Point) -> i64 {
    assert_eq!(lp.first(), lp.last(), "a loop must close");
    let total: f64 = lp
        .windows(2)
        .map(|w| {
            let (u, v) = (w[0] - p, w[1] - p);
            (u.x * v.y - u.y * v.x).atan2(u.dot(&v))
        })
        .sum();
    (total / std::f64::consts::TAU).round() as i64
}

/// The winding numbers of a loop about each obstacle.
pub fn windings(scene: &Scene, lp: &[Point]) -> Vec<i64> {
    scene
        .obstacles
        .iter()
        .map(|o| winding_number(lp, o.interior_point()))
        .collect()
}

/// Sum of the exponents (+1 left to right, −1 right to left) of the letters
/// of `obstacle`'s cut.
pub fn exponent_sum(sig: &HomotopySignature, obstacle: usize) -> i64 {
    sig.letters()
        .iter()
        .filter(|l| l.obstacle as usize == obstacle)
        .map(|l| if l.positive { 1 } else { -1 })
        .sum()
}

pub fn random_free_point(rng: &mut ChaCha8Rng, scene: &Scene) -> Point {
    loop {
        let p = pt(
            rng.random_range(0.0..scene.workspace.width),
            rng.random_range(0.0..scene.workspace.height),
        );
        if point_free(scene, p) {
            return p;
        }
    }
}

/// A random free polyline from `from` to `to` with `interior` vertices in
/// between, or `None` when the attempts run out.
pub fn random_free_path(
    rng: &mut ChaCha8Rng,
    scene: &Scene,
    from: Point,
    to: Point,
    interior: usize,
) -> Option<Vec<Point>> {
    'attempt: for _ in 0..200 {
        let mut p = vec![from];
        for _ in 0..interior {
            let last = *p.last().unwrap();
            let mut placed = false;
            for _ in 0..200 {
                let q = random_free_point(rng, scene);
                if segment_free(scene, last, q) {
                    p.push(q);
                    placed = true;
                    break;
                }
            }
            if !placed {
                continue 'attempt;
            }
        }
        if segment_free(scene, *p.last().unwrap(), to) {
            p.push(to);
            return Some(p);
        }
    }
    None
}
