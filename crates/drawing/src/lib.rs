//! hgpp's pictures: every SVG and HTML drawing of a scene, a global
//! planner's graph, a plan or an infeasibility proof, and the generic SVG
//! charts (bar charts, heat maps) the experiments draw their results with.
//!
//! Pictures are part of the product: every figure in docs/ comes from here.
//! Every function returns the document as a `String`; this crate reads and
//! writes no file (callers do). It depends on `planner` (for the types it
//! draws: [`planner::Scene`], [`planner::Plan`], [`planner::GlobalPlanner`],
//! [`planner::CellMap`]…) and `geometry`, and on nothing above them: the
//! evaluation library, the `hgpp` binary and the `xtask` call it.
//!
//! ```
//! use planner::Scene;
//!
//! let scene = Scene::load("../../scenes/large-obstacle.ron")?;
//! let svg = drawing::render_scene(&scene, None);
//! assert!(svg.starts_with("<svg") && svg.contains(scene.name()));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # The public surface
//!
//! Scenes, graphs and plans
//! - [`render_scene`], [`render_scene_titled`]: the scene (workspace,
//!   obstacles, base, query), optionally with the arm in a configuration;
//!   [`render_scene_marked`] draws its colliding links red.
//! - [`graph_figure`]: the paper's Fig. 1: free links, the visibility graph
//!   and, with a query, each homotopy class's shortest path.
//! - [`plan_figure`], [`plan_html`], [`plan_html_at_speed`]: a plan as a
//!   Fig. 8-style SVG, and as a self-contained HTML page that plays its
//!   certified motion smoothly ([`animation_times`], at
//!   [`DEFAULT_ANIMATION_SPEED`] or a given joint speed).
//! - [`cell_map_figure`]: an infeasibility proof's cells on the torus of the
//!   first two joints.
//!
//! Charts
//! - [`bar_chart`], [`bar_chart_log`], [`BarGroup`]: grouped bar charts on a
//!   linear or a logarithmic axis.
//! - [`heat_map`]: a heat map of a grid of values (the paper's Fig. 10).
//! - [`line_chart_loglog`], [`LineSeries`], [`LinePoint`]: lines on
//!   logarithmic axes (times against sizes), open markers for bounds.
//!
//! Text
//! - [`escape_xml`]: text escaped for SVG and HTML content, for callers that
//!   draw their own pictures.

mod charts;
mod figures;
mod svg;

pub use charts::{
    BarGroup, LinePoint, LineSeries, bar_chart, bar_chart_log, heat_map, line_chart_loglog,
};
pub use figures::{
    DEFAULT_ANIMATION_SPEED, animation_times, cell_map_figure, graph_figure, plan_figure,
    plan_html, plan_html_at_speed,
};
pub use svg::{escape as escape_xml, render_scene, render_scene_marked, render_scene_titled};
