//! Trajectories checked from their samples alone: within the limits (the
//! reported rates and finite differences of the positions), on the
//! certified segments, through every waypoint exactly, and as fast as the
//! closed form of a rest-to-rest motion allows.

use geometry::Point;
use scene::Robot;
use std::f64::consts::PI;
use trajectory::{Trajectory, TrajectoryError};

/// A small seeded generator (xorshift64*), so the random paths are the
/// same on every run.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

/// Checks everything a controller relies on, from the samples alone.
fn check(traj: &Trajectory, waypoints: &[Vec<f64>], speed: &[f64], accel: &[f64], period: f64) {
    let n = speed.len();
    let within = |x: f64, limit: f64| x.abs() <= limit * (1.0 + 1e-9) + 1e-9;
    assert_eq!(traj.times[0], 0.0);
    assert_eq!(traj.waypoints.len(), waypoints.len());
    for w in traj.times.windows(2) {
        assert!(w[1] > w[0], "times must increase: {w:?}");
        assert!(
            w[1] - w[0] <= period * (1.0 + 1e-9),
            "a gap over the period: {w:?}"
        );
    }
    for k in 0..traj.times.len() {
        for j in 0..n {
            assert!(
                within(traj.velocities[k][j], speed[j]),
                "sample {k} joint {j} speed"
            );
            assert!(
                within(traj.accelerations[k][j], accel[j]),
                "sample {k} joint {j} accel"
            );
        }
    }
    // Finite differences: mean speeds over each interval, and second
    // divided differences (a weighted mean of the acceleration).
    let q = &traj.positions;
    let t = &traj.times;
    for k in 0..t.len() - 1 {
        for j in 0..n {
            let v = (q[k + 1][j] - q[k][j]) / (t[k + 1] - t[k]);
            assert!(
                within(v, speed[j]),
                "difference speed at {k}, joint {j}: {v}"
            );
            if k + 2 < t.len() {
                let v2 = (q[k + 2][j] - q[k + 1][j]) / (t[k + 2] - t[k + 1]);
                let a = (v2 - v) / (0.5 * (t[k + 2] - t[k]));
                assert!(
                    a.abs() <= accel[j] * (1.0 + 1e-6) + 1e-6,
                    "difference acceleration at {k}, joint {j}: {a} > {}",
                    accel[j]
                );
            }
        }
    }
    // Waypoints exactly, at rest; every sample between two on their segment.
    for (w, &k) in waypoints.iter().zip(&traj.waypoints) {
        assert_eq!(&traj.positions[k], w, "waypoint at sample {k}");
        assert!(traj.velocities[k].iter().all(|&v| v == 0.0));
    }
    for (seg, pair) in traj.waypoints.windows(2).enumerate() {
        let (a, b) = (&waypoints[seg], &waypoints[seg + 1]);
        let j = (0..n)
            .max_by(|&x, &y| (b[x] - a[x]).abs().total_cmp(&(b[y] - a[y]).abs()))
            .unwrap();
        for k in pair[0]..=pair[1] {
            if b[j] == a[j] {
                assert_eq!(&traj.positions[k], a);
                continue;
            }
            let s = (traj.positions[k][j] - a[j]) / (b[j] - a[j]);
            assert!(
                (-1e-12..=1.0 + 1e-12).contains(&s),
                "sample {k} beyond its segment"
            );
            for i in 0..n {
                let on = a[i] + s * (b[i] - a[i]);
                assert!(
                    (traj.positions[k][i] - on).abs() <= 1e-9,
                    "sample {k} off segment {seg} at joint {i}"
                );
            }
        }
    }
    assert_eq!(*traj.waypoints.last().unwrap(), traj.times.len() - 1);
}

#[test]
fn random_paths_keep_every_limit_and_follow_their_segments() {
    let mut rng = Rng(0x5eed_0019);
    for case in 0..60 {
        let n = 1 + case % 7;
        let speed: Vec<f64> = (0..n).map(|_| rng.range(0.1, 3.0)).collect();
        let accel: Vec<f64> = (0..n).map(|_| rng.range(0.1, 5.0)).collect();
        let mut waypoints = vec![(0..n).map(|_| rng.range(-PI, PI)).collect::<Vec<f64>>()];
        for _ in 0..(1 + case % 9) {
            let last = waypoints.last().unwrap().clone();
            let next = if rng.unit() < 0.1 {
                last // a repeated configuration
            } else {
                // Some segments move one joint only; some are tiny.
                let scale = if rng.unit() < 0.2 { 1e-4 } else { 2.0 };
                let only = (rng.unit() < 0.2).then(|| (rng.unit() * n as f64) as usize);
                last.iter()
                    .enumerate()
                    .map(|(j, x)| match only {
                        Some(o) if o != j => *x,
                        _ => x + scale * rng.range(-1.0, 1.0),
                    })
                    .collect()
            };
            waypoints.push(next);
        }
        let period = [0.001, 0.01, 0.05, 0.3][case % 4];
        let traj = Trajectory::through(&waypoints, &speed, &accel, period).unwrap();
        check(&traj, &waypoints, &speed, &accel, period);
    }
}

/// The textbook rest-to-rest time of one joint over `d` radians.
fn closed_form(d: f64, v: f64, a: f64) -> f64 {
    if d >= v * v / a {
        d / v + v / a
    } else {
        2.0 * (d / a).sqrt()
    }
}

#[test]
fn a_single_segment_takes_the_closed_form_time() {
    // (distance, speed limit, acceleration limit): a trapezoid, a triangle,
    // and the boundary where the peak speed is just reached.
    for (d, v, a) in [(3.0, 1.0, 2.0), (0.2, 1.0, 2.0), (0.5, 1.0, 2.0)] {
        let traj = Trajectory::through(&[vec![0.0], vec![d]], &[v], &[a], 0.01).unwrap();
        let t = closed_form(d, v, a);
        assert!(
            (traj.duration() - t).abs() < 1e-12,
            "{} vs {t}",
            traj.duration()
        );
        check(&traj, &[vec![0.0], vec![d]], &[v], &[a], 0.01);
    }
    // Two joints: the second is the tighter in both rates, so it sets the
    // time and the first is slowed to stay in step with it.
    let (a_lim, b_lim) = ([4.0, 1.0], [8.0, 0.5]);
    let ends = [vec![0.0, 0.0], vec![1.0, -2.0]];
    let traj = Trajectory::through(&ends, &a_lim, &b_lim, 0.01).unwrap();
    let t = closed_form(2.0, 1.0, 0.5);
    assert!(
        (traj.duration() - t).abs() < 1e-12,
        "{} vs {t}",
        traj.duration()
    );
    // And it runs at that joint's limits: full speed, full acceleration.
    let peak = traj
        .velocities
        .iter()
        .map(|v| v[1].abs())
        .fold(0.0, f64::max);
    assert!((peak - 1.0).abs() < 1e-12, "{peak}");
    assert!(
        traj.accelerations
            .iter()
            .any(|a| (a[1].abs() - 0.5).abs() < 1e-12)
    );
}

#[test]
fn a_plan_across_the_wrap_moves_the_shorter_way_round() {
    let robot = Robot::builder(Point::new(0.0, 0.0), vec![1.0, 1.0])
        .max_joint_velocity(vec![0.5])
        .max_joint_acceleration(vec![1.0, 2.0])
        .build()
        .unwrap();
    // Joint 1 goes from just below π to just above −π: 0.2 rad, not 2π − 0.2.
    let plan = vec![vec![PI - 0.1, 0.0], vec![-PI + 0.1, 0.3], vec![0.0, 0.0]];
    let traj = Trajectory::along(&robot, &plan, 0.02).unwrap();
    let unwrapped = robot.unwrapped(&plan);
    assert!((unwrapped[1][0] - (PI + 0.1)).abs() < 1e-12);
    check(&traj, &unwrapped, &[0.5, 0.5], &[1.0, 2.0], 0.02);
    // The first motion: joint 2 (0.3 rad at 0.5 rad/s) bounds the path
    // parameter's speed at 0.5/0.3, joint 1 (0.2 rad at 1 rad/s²) its
    // acceleration at 1/0.2; a trapezoid on s ∈ [0, 1] takes V/A + 1/V.
    let (v, a) = (0.5 / 0.3, 1.0 / 0.2);
    assert!(v * v < a, "a trapezoid, not a triangle");
    let first = traj.times[traj.waypoints[1]];
    assert!((first - (v / a + 1.0 / v)).abs() < 1e-12, "{first}");
}

/// The error of a refused trajectory (not `unwrap_err`, which would print
/// an accepted trajectory's millions of numbers).
fn refused(result: Result<Trajectory, TrajectoryError>) -> TrajectoryError {
    match result {
        Ok(t) => panic!("accepted, with {} samples", t.times.len()),
        Err(e) => e,
    }
}

#[test]
fn a_bad_period_or_path_is_an_error() {
    let robot = Robot::new(Point::new(0.0, 0.0), vec![1.0, 1.0]).unwrap();
    let plan = vec![vec![0.0, 0.0], vec![1.0, 1.0]];
    for period in [0.0, -0.1, f64::NAN, f64::INFINITY, 1e-9] {
        let e = refused(Trajectory::along(&robot, &plan, period));
        assert!(matches!(e, TrajectoryError::BadPeriod(_)), "{e}");
        assert!(e.to_string().contains("sample period"), "{e}");
    }
    assert_eq!(
        Trajectory::along(&robot, &[], 0.1).err(),
        Some(TrajectoryError::EmptyPath)
    );
    let e = refused(Trajectory::along(&robot, &[vec![0.0, 0.0], vec![1.0]], 0.1));
    assert!(
        e.to_string()
            .contains("configuration 1 needs 2 finite angles"),
        "{e}"
    );
    // A period that would give too many samples is refused, not allocated.
    let long = [vec![0.0], vec![1000.0]];
    let e = refused(Trajectory::through(&long, &[1.0], &[1.0], 1e-6));
    assert!(matches!(e, TrajectoryError::TooManySamples { .. }), "{e}");
}

#[test]
fn a_single_configuration_is_one_sample_at_rest() {
    let traj = Trajectory::through(&[vec![0.5, 0.5]], &[1.0, 1.0], &[1.0, 1.0], 0.1).unwrap();
    assert_eq!(traj.times, [0.0]);
    assert_eq!(traj.waypoints, [0]);
}

#[test]
fn the_outputs_have_the_ros_and_csv_shapes() {
    let traj = Trajectory::through(
        &[vec![0.0, 0.0], vec![1.5, -0.5]],
        &[1.0, 1.0],
        &[2.0, 2.0],
        0.25,
    )
    .unwrap();
    let ros = traj.to_ros_json();
    assert_eq!(ros["joint_names"], serde_json::json!(["joint1", "joint2"]));
    let points = ros["points"].as_array().unwrap();
    assert_eq!(points.len(), traj.times.len());
    for (p, &t) in points.iter().zip(&traj.times) {
        let sec = p["time_from_start"]["sec"].as_u64().unwrap() as f64;
        let ns = p["time_from_start"]["nanosec"].as_u64().unwrap();
        assert!(ns < 1_000_000_000);
        assert!((sec + ns as f64 * 1e-9 - t).abs() < 1e-9);
        for field in ["positions", "velocities", "accelerations"] {
            assert_eq!(p[field].as_array().unwrap().len(), 2, "{field}");
        }
    }
    let last = points.last().unwrap();
    assert_eq!(last["positions"], serde_json::json!([1.5, -0.5]));
    let csv = traj.to_csv();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("time,q1,q2,v1,v2,a1,a2"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), traj.times.len());
    for (row, k) in rows.iter().zip(0..) {
        assert_eq!(row[0], traj.times[k]);
        assert_eq!(row[1..3], traj.positions[k][..]);
    }
}
