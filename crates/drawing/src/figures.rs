//! The product's pictures: the paper's Fig. 1 (free links, visibility graph,
//! class paths), Fig. 8-style planned motions, and an animated HTML page.

use geometry::Point;
use planner::{CellMap, ClassSearch, GlobalPlanner, Plan, Robot, Scene, Stage};

use crate::svg::{self, Svg, draw_arm, draw_base, draw_query, palette, scene_canvas};

const PANEL_PX: f64 = 520.0;

/// Fig. 1 (a): the free links dividing free space into convex cells.
pub fn free_links_panel(scene: &Scene, gpp: &GlobalPlanner) -> Svg {
    let mut s = scene_canvas(scene, PANEL_PX);
    for link in gpp.decomposition().free_links() {
        s.line(
            link.segment.a,
            link.segment.b,
            r##"stroke="#e07a1f" stroke-width="1.6""##,
        );
    }
    for link in gpp.decomposition().free_links() {
        s.circle(link.segment.midpoint(), 2.6, r##"fill="#1d3557""##);
    }
    svg::caption(
        &mut s,
        &format!(
            "(a) {} free links and their midpoints",
            gpp.decomposition().free_links().len()
        ),
    );
    s
}

/// Fig. 1 (b): the visibility graph of the midpoints (with the query if given).
pub fn graph_panel(scene: &Scene, gpp: &GlobalPlanner, query: Option<(Point, Point)>) -> Svg {
    let mut s = scene_canvas(scene, PANEL_PX);
    let (nodes, edges): (Vec<Point>, Vec<(usize, usize)>) = match query {
        Some((a, b)) => match gpp.query_graph(a, b) {
            Ok(g) => (
                g.nodes().to_vec(),
                g.edges().iter().map(|e| (e.a, e.b)).collect(),
            ),
            Err(_) => base_graph(gpp),
        },
        None => base_graph(gpp),
    };
    for &(a, b) in &edges {
        s.line(
            nodes[a],
            nodes[b],
            r##"stroke="#457b9d" stroke-width="0.9" opacity="0.75""##,
        );
    }
    for p in &nodes {
        s.circle(*p, 2.6, r##"fill="#1d3557""##);
    }
    if let Some((a, b)) = query {
        draw_query(&mut s, a, b);
    }
    svg::caption(
        &mut s,
        &format!(
            "(b) visibility graph: {} nodes, {} edges",
            nodes.len(),
            edges.len()
        ),
    );
    s
}

fn base_graph(gpp: &GlobalPlanner) -> (Vec<Point>, Vec<(usize, usize)>) {
    let g = gpp.graph();
    (
        g.nodes().to_vec(),
        g.edges().iter().map(|e| (e.a, e.b)).collect(),
    )
}

/// Fig. 1 (c): the shortest path of each homotopy class, with a legend.
pub fn classes_panel(scene: &Scene, search: &ClassSearch, start: Point, goal: Point) -> Svg {
    let mut s = scene_canvas(scene, PANEL_PX);
    // As many as have a colour of their own.
    let shown = search.classes.len().min(palette::CLASSES.len());
    // Longest first so that the shortest is drawn on top.
    for (k, class) in search.classes.iter().enumerate().take(shown).rev() {
        let colour = palette::CLASSES[k];
        let width = if k == 0 { 3.2 } else { 2.0 };
        s.polyline(
            &class.path,
            &format!(
                r#"stroke="{colour}" stroke-width="{width}" stroke-linejoin="round" opacity="0.9""#
            ),
        );
    }
    draw_query(&mut s, start, goal);
    let h = s.drawing_height_px();
    let rows = shown + 1;
    s.reserve_bottom(20.0 * rows as f64 + 14.0);
    s.text_px(
        12.0,
        h + 10.0,
        13.0,
        &format!(
            "(c) {} homotopy classes within {:.0} ({})",
            search.classes.len(),
            search.cutoff,
            if shown == search.classes.len() {
                "all shown".to_string()
            } else {
                format!("shortest {shown} shown")
            }
        ),
    );
    for (k, class) in search.classes.iter().enumerate().take(shown) {
        let colour = palette::CLASSES[k];
        let y = h + 30.0 + 20.0 * k as f64;
        s.raw(&format!(
            r#"<rect x="14" y="{:.1}" width="22" height="6" fill="{colour}"/>"#,
            y - 7.0
        ));
        s.text_px(
            44.0,
            y,
            12.0,
            &format!(
                "class {k}: length {:.2}, word {}",
                class.length, class.signature
            ),
        );
    }
    s
}

/// The whole Fig. 1: panels (a), (b) and, with a query, (c).
pub fn graph_figure(
    scene: &Scene,
    gpp: &GlobalPlanner,
    query: Option<(Point, Point, &ClassSearch)>,
) -> String {
    let mut panels = vec![
        free_links_panel(scene, gpp),
        graph_panel(scene, gpp, query.map(|(a, b, _)| (a, b))),
    ];
    if let Some((a, b, search)) = query {
        panels.push(classes_panel(scene, search, a, b));
    }
    svg::hstack(&panels)
}

/// A Fig. 8-style picture of a plan: the GPP path, the intermediate goals'
/// end-effector trace, and the arm at every `every`-th configuration.
pub fn plan_figure(scene: &Scene, robot: &Robot, plan: &Plan, every: usize) -> String {
    let mut s = scene_canvas(scene, 700.0);
    if !plan.path.is_empty() {
        s.polyline(
            &plan.path,
            r##"stroke="#888" stroke-width="1.5" stroke-dasharray="6 4""##,
        );
    }
    let n = plan.configurations.len();
    let every = every.max(1);
    for (i, c) in plan.configurations.iter().enumerate() {
        if i % every == 0 || i + 1 == n {
            let t = if n > 1 {
                i as f64 / (n - 1) as f64
            } else {
                1.0
            };
            draw_arm(&mut s, &robot.joint_points(c), 0.25 + 0.75 * t);
        }
    }
    draw_trace(&mut s, robot, plan, 1.6, 1.0);
    for p in &plan.end_effector {
        s.circle(*p, 1.6, r##"fill="#1d3557""##);
    }
    draw_query(&mut s, plan.query.start, plan.query.goal);
    draw_base(&mut s, robot.base());
    let status = if plan.solved() {
        let by = match (plan.stage(), plan.class_index) {
            (
                Some(Stage::Lmp | Stage::Backbone | Stage::Repair | Stage::Bridge) | None,
                Some(k),
            ) => {
                format!("with class {k} of {}", plan.classes_found)
            }
            (Some(stage), _) => format!("by the {}", stage.name()),
            (None, None) => String::new(),
        };
        format!(
            "solved {by} ({n} configurations{}, {:.0} ms)",
            if plan.certified() { ", certified" } else { "" },
            plan.time.as_secs_f64() * 1e3
        )
    } else {
        format!(
            "not solved: {}",
            plan.failure()
                .as_ref()
                .map(|f| f.to_string())
                .unwrap_or_default()
        )
    };
    svg::caption(&mut s, &format!("{}: {status}", scene.name()));
    if plan.motions.iter().any(|m| m.stage != Stage::Lmp) {
        svg::caption_line(
            &mut s,
            1,
            "end-effector trace: blue LMP, teal backbone, orange repair, red bridge, purple fallback, gold RRT-Connect",
        );
    }
    s.finish()
}

/// The colour of the trace of motions made by `stage`.
fn stage_colour(stage: Stage) -> &'static str {
    match stage {
        Stage::Lmp => "#1d3557",
        Stage::Backbone => "#2a9d8f",
        Stage::Repair => "#f4a261",
        Stage::Bridge => "#e63946",
        Stage::Fallback => "#7b2cbf",
        Stage::RrtConnect => "#c9a227",
    }
}

/// The end effector's true path along each motion (the straight joint-space
/// interpolation, sampled), coloured by the stage that made the motion.
fn draw_trace(s: &mut Svg, robot: &Robot, plan: &Plan, width: f64, opacity: f64) {
    const SAMPLES: usize = 24;
    for (k, w) in plan.configurations.windows(2).enumerate() {
        let stage = plan.motions.get(k).map_or(Stage::Lmp, |m| m.stage);
        let d = robot.joint_steps(&w[0], &w[1]);
        let tip: Vec<Point> = (0..=SAMPLES)
            .map(|i| {
                let t = i as f64 / SAMPLES as f64;
                let q: Vec<f64> = w[0].iter().zip(&d).map(|(a, dx)| a + t * dx).collect();
                robot.end_effector(&q)
            })
            .collect();
        s.polyline(
            &tip,
            &format!(
                r#"stroke="{}" stroke-width="{width}" opacity="{opacity}""#,
                stage_colour(stage)
            ),
        );
    }
}

/// The joint speed at which [`plan_html`] plays a plan, in rad/s.
pub const DEFAULT_ANIMATION_SPEED: f64 = 1.0;

/// A self-contained HTML page animating the plan, with play, pause and a
/// slider, at [`DEFAULT_ANIMATION_SPEED`] (see [`plan_html_at_speed`]).
pub fn plan_html(scene: &Scene, robot: &Robot, plan: &Plan) -> String {
    plan_html_at_speed(scene, robot, plan, DEFAULT_ANIMATION_SPEED)
}

/// When a plan played at `speed` rad/s reaches each configuration, in
/// seconds from the start: each motion takes as long as its largest joint
/// step needs at that speed (the certified motion moves every joint at a
/// constant rate, so the fastest joint turns at `speed`).
pub fn animation_times(robot: &Robot, configurations: &[Vec<f64>], speed: f64) -> Vec<f64> {
    let mut t = 0.0;
    let mut out = Vec::with_capacity(configurations.len());
    for (k, q) in configurations.iter().enumerate() {
        if k > 0 {
            let step = robot
                .joint_steps(&configurations[k - 1], q)
                .iter()
                .fold(0.0, |m: f64, d| m.max(d.abs()));
            t += step / speed;
        }
        out.push(t);
    }
    out
}

/// A self-contained HTML page that plays the plan's certified motion
/// smoothly: the arm interpolated linearly in the unwrapped joint angles
/// (exactly the certified motion), its fastest joint turning at `speed`
/// rad/s (positive and finite), with play, pause and a slider over time.
pub fn plan_html_at_speed(scene: &Scene, robot: &Robot, plan: &Plan, speed: f64) -> String {
    assert!(speed.is_finite() && speed > 0.0, "speed must be positive");
    let mut s = scene_canvas(scene, 700.0);
    if !plan.path.is_empty() {
        s.polyline(
            &plan.path,
            r##"stroke="#888" stroke-width="1.5" stroke-dasharray="6 4""##,
        );
    }
    draw_trace(&mut s, robot, plan, 1.2, 0.7);
    draw_query(&mut s, plan.query.start, plan.query.goal);
    draw_base(&mut s, robot.base());
    s.raw(&format!(
        r#"<polyline id="arm" points="" fill="none" stroke="{}" stroke-width="4" stroke-linejoin="round" stroke-linecap="round"/>"#,
        palette::ARM
    ));
    let configurations = robot.unwrapped(&plan.configurations);
    let times = animation_times(robot, &configurations, speed);
    let list = |xs: &[f64]| {
        let items: Vec<String> = xs.iter().map(|x| format!("{x}")).collect();
        format!("[{}]", items.join(","))
    };
    let configs_js = format!(
        "[{}]",
        configurations
            .iter()
            .map(|q| list(q))
            .collect::<Vec<_>>()
            .join(",")
    );
    // World to pixels: x' = x0 + x·scale, y' = y0 − y·scale.
    let (x0, y0) = s.to_px(Point::new(0.0, 0.0));
    let scale = s.to_px(Point::new(1.0, 0.0)).0 - x0;
    let base = robot.base();
    let title = svg::escape(&format!("hgpp: {}", scene.name()));
    let n = configurations.len();
    let svg_doc = s.finish();
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>body{{font-family:Helvetica,Arial,sans-serif;margin:16px;color:#222}}
#controls{{display:flex;gap:12px;align-items:center;margin:8px 0}} input[type=range]{{width:420px}}</style>
</head><body>
<h2>{title}</h2>
<div id="controls"><button id="play">Pause</button>
<input id="slider" type="range" min="0" max="1000" value="0">
<span id="label">configuration 1 / {n}</span></div>
{svg_doc}
<script>
// The certified motion: straight lines between the unwrapped configurations,
// reached at these times (the fastest joint at {speed} rad/s).
const configurations = {configs_js};
const times = {times_js};
const links = {links_js};
const base = [{bx}, {by}], px = [{x0}, {y0}, {scale}];
const total = times[times.length - 1] || 0;
const arm = document.getElementById('arm');
const slider = document.getElementById('slider');
const label = document.getElementById('label');
const button = document.getElementById('play');
let t = 0, playing = total > 0, last = null;
function pose(t) {{
  let k = 0;
  while (k + 1 < times.length - 1 && times[k + 1] <= t) k++;
  if (times.length < 2) return [0, configurations[0] || []];
  const span = times[k + 1] - times[k];
  const u = span > 0 ? Math.min(1, Math.max(0, (t - times[k]) / span)) : 1;
  const a = configurations[k], b = configurations[k + 1];
  return [u >= 1 ? k + 1 : k, a.map((x, j) => x + u * (b[j] - x))];
}}
function show(time) {{
  t = Math.min(Math.max(time, 0), total);
  const [k, q] = pose(t);
  let x = base[0], y = base[1], phi = 0;
  const pts = [(px[0] + x * px[2]).toFixed(2) + ',' + (px[1] - y * px[2]).toFixed(2)];
  q.forEach((theta, j) => {{ phi += theta; x += links[j] * Math.cos(phi); y += links[j] * Math.sin(phi);
    pts.push((px[0] + x * px[2]).toFixed(2) + ',' + (px[1] - y * px[2]).toFixed(2)); }});
  arm.setAttribute('points', pts.join(' '));
  slider.value = total > 0 ? Math.round(1000 * t / total) : 0;
  label.textContent = 'configuration ' + (k + 1) + ' / ' + configurations.length + ' · ' + t.toFixed(2) + ' / ' + total.toFixed(2) + ' s';
}}
function frame(now) {{
  if (playing) {{
    if (last !== null) show(t + (now - last) / 1000);
    last = now;
    if (t >= total) {{ playing = false; button.textContent = 'Play'; }}
  }} else last = null;
  requestAnimationFrame(frame);
}}
slider.addEventListener('input', e => {{ playing = false; button.textContent = 'Play'; show(total * e.target.value / 1000); }});
button.addEventListener('click', () => {{ playing = !playing; button.textContent = playing ? 'Pause' : 'Play';
  if (playing && t >= total) show(0); }});
// `page.html#t=2.5` opens paused at 2.5 s.
const at = /^#t=([0-9.]+)$/.exec(location.hash);
if (at) {{ playing = false; button.textContent = 'Play'; }}
show(at ? +at[1] : 0);
requestAnimationFrame(frame);
</script>
</body></html>
"#,
        times_js = list(&times),
        links_js = list(robot.links()),
        bx = base.x,
        by = base.y,
    )
}

/// An infeasibility proof's cell map: the torus of the first two joints
/// (θ1 across, θ2 up, each over [−π, π)), excluded cells in the obstacles'
/// grey, each connected set of open cells in a pale colour of its own,
/// cells that may hold the start in blue and those that may hold a goal in
/// green. The proof is that no set holds both colours. Rows are drawn as
/// runs of equal cells, so a fine grid stays a small file.
pub fn cell_map_figure(map: &CellMap, title: &str) -> String {
    use planner::Cell;
    let tau = std::f64::consts::TAU;
    let mut s = Svg::new(tau, tau, PANEL_PX / tau);
    let n = map.grid;
    let side = tau / n as f64;
    // One colour per cell kind, as it is drawn.
    let colour = |cell: Cell| -> (&'static str, f64) {
        match cell {
            Cell::Excluded => (palette::OBSTACLE, 1.0),
            Cell::Open {
                start: true,
                goal: true,
                ..
            } => ("#8e44ad", 0.9),
            Cell::Open { start: true, .. } => (palette::START, 0.9),
            Cell::Open { goal: true, .. } => (palette::GOAL, 0.9),
            Cell::Open { component, .. } => {
                (palette::SERIES[component % palette::SERIES.len()], 0.25)
            }
        }
    };
    for j in 0..n {
        let mut i = 0;
        while i < n {
            let c = colour(map.cells[i * n + j]);
            let mut end = i + 1;
            while end < n && colour(map.cells[end * n + j]) == c {
                end += 1;
            }
            let (x0, y0) = (i as f64 * side, j as f64 * side);
            let (x1, y1) = (end as f64 * side, y0 + side);
            s.polygon(
                &[
                    Point::new(x0, y0),
                    Point::new(x1, y0),
                    Point::new(x1, y1),
                    Point::new(x0, y1),
                ],
                // Crisp edges: sub-pixel rows would show seams between them.
                &format!(
                    r#"fill="{}" fill-opacity="{}" stroke="none" shape-rendering="crispEdges""#,
                    c.0, c.1
                ),
            );
            i = end;
        }
    }
    s.polygon(
        &[
            Point::new(0.0, 0.0),
            Point::new(tau, 0.0),
            Point::new(tau, tau),
            Point::new(0.0, tau),
        ],
        r##"fill="none" stroke="#222" stroke-width="1""##,
    );
    for (at, label) in [(0.0, "−π"), (0.5 * tau, "0"), (tau, "π")] {
        s.text(Point::new(at, 0.0), -6.0, 14.0, 11.0, label);
        s.text(Point::new(0.0, at), -12.0, 4.0, 11.0, label);
    }
    // (Line 0 is left for the θ1 axis's labels.)
    svg::caption_line(&mut s, 1, title);
    svg::caption_line(
        &mut s,
        2,
        &format!("θ1 across, θ2 up, {n}² cells; grey: every configuration collides;"),
    );
    svg::caption_line(
        &mut s,
        3,
        &format!(
            "pale: the {} connected sets of the rest; blue may hold the start, green a goal",
            map.components
        ),
    );
    s.finish()
}
