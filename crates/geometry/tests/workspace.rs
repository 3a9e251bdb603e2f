//! `Workspace`: the axis-aligned rectangle `[0, w] × [0, h]` the arm lives in.

use geometry::tolerance::EPS;
use geometry::workspace::Wall;
use geometry::{Segment, Workspace, pt};

const W: Workspace = Workspace::new(67.0, 53.0);

#[test]
fn corners_run_counter_clockwise_from_the_origin() {
    assert_eq!(
        W.corners(),
        [pt(0.0, 0.0), pt(67.0, 0.0), pt(67.0, 53.0), pt(0.0, 53.0)]
    );
}

#[test]
fn walls_join_consecutive_corners() {
    let walls = W.walls();
    let names: Vec<Wall> = walls.iter().map(|(w, _)| *w).collect();
    assert_eq!(names, [Wall::Bottom, Wall::Right, Wall::Top, Wall::Left]);
    let c = W.corners();
    for (i, (_, s)) in walls.iter().enumerate() {
        assert_eq!(*s, Segment::new(c[i], c[(i + 1) % 4]));
    }
}

#[test]
fn perpendicular_foot_lands_on_each_wall() {
    let p = pt(20.0, 30.0);
    assert_eq!(W.perpendicular_foot(p, Wall::Bottom), pt(20.0, 0.0));
    assert_eq!(W.perpendicular_foot(p, Wall::Right), pt(67.0, 30.0));
    assert_eq!(W.perpendicular_foot(p, Wall::Top), pt(20.0, 53.0));
    assert_eq!(W.perpendicular_foot(p, Wall::Left), pt(0.0, 30.0));
}

#[test]
fn contains_is_closed_within_eps() {
    assert!(W.contains(pt(10.0, 10.0)));
    assert!(W.contains(pt(0.0, 0.0)));
    assert!(W.contains(pt(67.0, 20.0)));
    assert!(W.contains(pt(-0.5 * EPS, 20.0)));
    assert!(!W.contains(pt(-3.0 * EPS, 20.0)));
    assert!(!W.contains(pt(30.0, 53.0 + 3.0 * EPS)));
    assert!(!W.contains(pt(100.0, 10.0)));
}

#[test]
fn contains_strictly_excludes_the_walls() {
    assert!(W.contains_strictly(pt(10.0, 10.0)));
    assert!(!W.contains_strictly(pt(0.0, 10.0)));
    assert!(!W.contains_strictly(pt(10.0, 53.0 - 0.5 * EPS)));
    assert!(W.contains_strictly(pt(10.0, 53.0 - 3.0 * EPS)));
}

#[test]
fn on_boundary_is_on_a_wall_and_nowhere_else() {
    assert!(W.on_boundary(pt(0.0, 10.0)));
    assert!(W.on_boundary(pt(67.0, 53.0)));
    assert!(W.on_boundary(pt(30.0, 0.5 * EPS)));
    assert!(!W.on_boundary(pt(30.0, 26.0)));
    assert!(
        !W.on_boundary(pt(30.0, -1.0)),
        "outside is not on the boundary"
    );
}

#[test]
fn segment_within_the_workspace() {
    assert!(W.contains_segment(&Segment::new(pt(1.0, 1.0), pt(60.0, 50.0))));
    assert!(
        W.contains_segment(&Segment::new(pt(0.0, 0.0), pt(67.0, 53.0))),
        "corner to corner"
    );
    assert!(
        W.contains_segment(&Segment::new(pt(0.0, 5.0), pt(0.0, 40.0))),
        "along a wall"
    );
    assert!(
        !W.contains_segment(&Segment::new(pt(10.0, 10.0), pt(70.0, 10.0))),
        "leaves"
    );
    assert!(
        !W.contains_segment(&Segment::new(pt(-5.0, 10.0), pt(70.0, 10.0))),
        "crosses"
    );
    assert!(
        !W.contains_segment(&Segment::new(pt(-5.0, -5.0), pt(-1.0, -1.0))),
        "outside"
    );
}

#[test]
fn segment_strictly_within_the_workspace_touches_no_wall() {
    assert!(W.contains_segment_strictly(&Segment::new(pt(1.0, 1.0), pt(60.0, 50.0))));
    assert!(!W.contains_segment_strictly(&Segment::new(pt(0.0, 5.0), pt(10.0, 5.0))));
    assert!(!W.contains_segment_strictly(&Segment::new(pt(10.0, 5.0), pt(67.0, 5.0))));
}

#[test]
fn large_workspace_keeps_the_eps_band() {
    let big = Workspace::new(1.0e4, 1.0e4);
    assert!(big.contains(pt(1.0e4 + 0.5 * EPS, 5.0e3)));
    assert!(!big.contains(pt(1.0e4 + 3.0 * EPS, 5.0e3)));
    assert!(big.on_boundary(pt(1.0e4, 1.0e4)));
}
