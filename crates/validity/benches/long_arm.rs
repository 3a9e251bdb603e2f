//! Checks on long arms: one collision check and three certified motions of
//! an arm of n = 10, 100 and 1000 links in OMPL's planar-manipulator
//! corridor (`fixtures::corridor`, the scene of `evaluate::long_arms`),
//! thin links, self-collision on.
//!
//! The arm starts straight along the channel floor (every joint 0). The
//! motions, each from that straight arm and each free (asserted, at both
//! ends and at eight points between, before anything is measured):
//! - `zigzag`: every joint but the first turns by an alternating ±δ (the
//!   first by δ/2), so the links point alternately δ/2 up and down: a
//!   zigzag about the channel's middle, a little shorter than the arm
//!   (δ = 0.1 rad, 0.1% shorter);
//! - `tail`: only the last 10% of the joints turn, each by the same angle,
//!   so the tip rises about a quarter of the channel's width;
//! - `curl`: every joint turns by the same small angle, a gentle curl whose
//!   tip rises about a quarter of the channel's width.
//!
//! `collides/n=N` checks the zigzag's end configuration (joint points
//! computed beforehand: the check alone). Whether each motion certified,
//! with its steps and the time of one certificate, is printed once to
//! stderr; the bench does not assert it. The time of a long arm's
//! certificate grows fast with n: n = 1000 is measured with 10 flat
//! samples, and a certificate is measured only if its one run before took
//! at most 3 s; one that does not end within 20 s (`LONG_ARM_PROBE_S`) is
//! reported as such and not measured, so the bench ends in about two
//! minutes whatever the certificate costs.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};
use scene::{Robot, Scene};
use validity::{CollisionChecker, CollisionOptions, MotionCertificate, certify_motion};

const SIZES: [usize; 3] = [10, 100, 1000];
/// The zigzag's joint turn.
const ZIGZAG: f64 = 0.1;

/// The corridor scene of an `n`-link arm, without a query (the checks need
/// none, and past 111 links the corridor's goal point lies in a block).
fn corridor(n: usize) -> Scene {
    let c = fixtures::corridor(n);
    let robot = Robot::new(c.base, c.links).expect("a valid arm");
    Scene::new(
        format!("corridor-{n}"),
        c.workspace,
        c.obstacles,
        robot,
        None,
    )
    .expect("a valid corridor scene")
}

/// The three motions' end configurations, by name (each from the straight arm).
fn motions(n: usize, gap: f64) -> Vec<(&'static str, Vec<f64>)> {
    let zigzag = (0..n)
        .map(|k| match k {
            0 => 0.5 * ZIGZAG,
            _ if k % 2 == 1 => -ZIGZAG,
            _ => ZIGZAG,
        })
        .collect();
    // m joints each turning by δ raise the tip by about l·δ·m²/2 (l = 1/n):
    // a quarter of the gap.
    let m = n.div_ceil(10);
    let tail_delta = (gap * n as f64 / (2.0 * (m * m) as f64)).min(0.5);
    let tail = (0..n)
        .map(|k| if k >= n - m { tail_delta } else { 0.0 })
        .collect();
    // n joints by δ: a turn of nδ over the unit arm raises the tip by nδ/2.
    let curl = vec![0.5 * gap / n as f64; n];
    vec![("zigzag", zigzag), ("tail", tail), ("curl", curl)]
}

/// How long the one certificate before each measurement may take
/// (`LONG_ARM_PROBE_S` seconds, default 20).
fn probe_budget() -> Duration {
    std::env::var("LONG_ARM_PROBE_S")
        .ok()
        .and_then(|s| s.parse().ok())
        .map_or(Duration::from_secs(20), Duration::from_secs_f64)
}

/// A motion whose one certificate takes longer is reported, not measured
/// (criterion would take at least 11 of them).
const MAX_MEASURED: Duration = Duration::from_secs(3);

/// One certificate of the motion from the straight arm to `end`, on a
/// thread of its own, if it ends within `budget`: whether it certified and
/// how long it took. A certificate that does not end in time is left
/// running (the thread ends with the process: the zigzag of the longest
/// arm is the last thing the bench runs).
fn probe(
    scene: &Scene,
    options: CollisionOptions,
    end: &[f64],
    budget: Duration,
) -> Option<(MotionCertificate, Duration)> {
    let (scene, end) = (scene.clone(), end.to_vec());
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let checker = CollisionChecker::new(&scene, options);
        let straight = vec![0.0; end.len()];
        let t0 = Instant::now();
        let cert = certify_motion(scene.robot(), &checker, &straight, &end);
        let _ = tx.send((cert, t0.elapsed()));
    });
    rx.recv_timeout(budget).ok()
}

fn bench(c: &mut Criterion) {
    let options = CollisionOptions {
        link_radius: 0.0,
        self_collision: true,
    };
    for n in SIZES {
        let scene = corridor(n);
        let robot = scene.robot();
        let checker = CollisionChecker::new(&scene, options);
        let gap = fixtures::corridor(n).gap;
        let straight = vec![0.0; n];
        let motions = motions(n, gap);
        for (name, end) in &motions {
            for i in 0..=8 {
                let t = f64::from(i) / 8.0;
                let q: Vec<f64> = end.iter().map(|x| t * x).collect();
                assert!(
                    !checker.collides(&robot.joint_points(&q)),
                    "n = {n}: the {name} motion collides at t = {t}"
                );
            }
        }

        let configure = |group: &mut criterion::BenchmarkGroup<'_, _>| {
            group
                .sample_size(10)
                .warm_up_time(Duration::from_millis(500));
            if n >= 1000 {
                group
                    .sampling_mode(SamplingMode::Flat)
                    .measurement_time(Duration::from_secs(3));
            } else {
                group.measurement_time(Duration::from_secs(2));
            }
        };

        let mut group = c.benchmark_group("collides");
        configure(&mut group);
        let points = robot.joint_points(&motions[0].1);
        group.bench_function(format!("n={n}"), |b| {
            b.iter(|| black_box(checker.collides(black_box(&points))))
        });
        group.finish();

        let mut group = c.benchmark_group("certify");
        configure(&mut group);
        // The zigzag last: its probe may outlive its budget (see `probe`).
        for (name, end) in motions.iter().rev() {
            let id = format!("{name}/n={n}");
            let Some(once) = probe(&scene, options, end, probe_budget()) else {
                eprintln!(
                    "certify/{id}: not finished within the probe's {:?}; not measured",
                    probe_budget()
                );
                continue;
            };
            let (cert, took) = once;
            eprintln!(
                "certify/{id}: certified {}, {} steps, min clearance {:.3e}, {took:.3?} once",
                cert.certified, cert.steps, cert.min_clearance
            );
            if took > MAX_MEASURED {
                eprintln!("certify/{id}: slower than {MAX_MEASURED:?}; not measured");
                continue;
            }
            group.bench_function(id, |b| {
                b.iter(|| black_box(certify_motion(robot, &checker, &straight, black_box(end))))
            });
        }
        group.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
