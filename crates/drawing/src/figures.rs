//! The product's pictures: the paper's Fig. 1 (free links, visibility graph,
//! class paths), Fig. 8-style planned motions, and an animated HTML page.

use std::fmt::Write as _;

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
    let shown = search.classes.len().min(palette::SERIES.len());
    // Longest first so that the shortest is drawn on top.
    for (k, class) in search.classes.iter().enumerate().take(shown).rev() {
        let colour = palette::SERIES[k % palette::SERIES.len()];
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
            "(c) {} homotopy classes within {:.0} (shortest {} shown)",
            search.classes.len(),
            search.cutoff,
            shown
        ),
    );
    for (k, class) in search.classes.iter().enumerate().take(shown) {
        let colour = palette::SERIES[k % palette::SERIES.len()];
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
            (Some(Stage::Lmp | Stage::Backbone | Stage::Repair) | None, Some(k)) => {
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
            "end-effector trace: blue LMP, teal backbone, orange repair, purple fallback, gold RRT-Connect",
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

/// A self-contained HTML page animating the plan, with play, pause and a slider.
pub fn plan_html(scene: &Scene, robot: &Robot, plan: &Plan) -> String {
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
    let mut frames = String::from("[");
    for (i, c) in plan.configurations.iter().enumerate() {
        if i > 0 {
            frames.push(',');
        }
        frames.push('"');
        for (k, p) in robot.joint_points(c).iter().enumerate() {
            let (x, y) = s.to_px(*p);
            if k > 0 {
                frames.push(' ');
            }
            let _ = write!(frames, "{x:.2},{y:.2}");
        }
        frames.push('"');
    }
    frames.push(']');
    let title = svg::escape(&format!("hgpp: {}", scene.name()));
    let n = plan.configurations.len();
    let svg_doc = s.finish();
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>body{{font-family:Helvetica,Arial,sans-serif;margin:16px;color:#222}}
#controls{{display:flex;gap:12px;align-items:center;margin:8px 0}} input[type=range]{{width:420px}}</style>
</head><body>
<h2>{title}</h2>
<div id="controls"><button id="play">Pause</button>
<input id="slider" type="range" min="0" max="{max}" value="0">
<span id="label">configuration 0 / {max}</span></div>
{svg_doc}
<script>
const frames = {frames};
const arm = document.getElementById('arm');
const slider = document.getElementById('slider');
const label = document.getElementById('label');
const button = document.getElementById('play');
let i = 0, playing = frames.length > 1;
function show(k) {{ i = k; arm.setAttribute('points', frames[k] || ''); slider.value = k;
  label.textContent = 'configuration ' + k + ' / ' + (frames.length - 1); }}
slider.addEventListener('input', e => {{ playing = false; button.textContent = 'Play'; show(+e.target.value); }});
button.addEventListener('click', () => {{ playing = !playing; button.textContent = playing ? 'Pause' : 'Play';
  if (playing && i >= frames.length - 1) show(0); }});
setInterval(() => {{ if (playing) {{ if (i < frames.length - 1) show(i + 1); else {{ playing = false; button.textContent = 'Play'; }} }} }}, 120);
show(0);
</script>
</body></html>
"#,
        max = n.saturating_sub(1),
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
