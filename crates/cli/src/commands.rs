//! `hgpp graph` and `hgpp plan`.

use std::path::Path;

use anyhow::{Context, Result, bail};
use planner::Point;
use planner::{
    GlobalPlanner, GppConfig, LmpConfig, MutationKind, Plan, PlannerOptions, PlanningContext,
    Policy, Problem, Query, Scene, Search, Start, Stop,
};
use serde_json::{Value, json};

use crate::{
    EXIT_NOT_SOLVED, Io, MutationArg, PlanArgs, PolicyArg, SearchArg, load_within, write_file,
};

fn xy(p: Point) -> Value {
    json!([p.x, p.y])
}

/// The query: the scene's, with any end given on the command line replacing it.
fn query_of(
    scene: &Scene,
    path: &Path,
    start: Option<Point>,
    goal: Option<Point>,
) -> Result<Query> {
    match (
        start.or(scene.query().map(|q| q.start)),
        goal.or(scene.query().map(|q| q.goal)),
    ) {
        (Some(start), Some(goal)) => Ok(Query { start, goal }),
        _ => bail!(
            "{} has no default query: give both --start x,y and --goal x,y",
            path.display()
        ),
    }
}

/// How `hgpp graph` searches classes: the cutoff in arm lengths, the
/// search, and the most classes to find.
pub(crate) struct ClassOptions {
    pub(crate) cutoff: f64,
    pub(crate) search: SearchArg,
    pub(crate) max_classes: usize,
    /// `--time-limit`: the limit and the deadline it sets (from the start
    /// of the command).
    pub(crate) time_limit: Option<(std::time::Duration, std::time::Instant)>,
}

pub(crate) fn graph(
    scene_path: &Path,
    (start, goal): (Option<Point>, Option<Point>),
    output: Option<&Path>,
    json: bool,
    options: ClassOptions,
    io: &mut Io<'_>,
) -> Result<()> {
    let limit = GraphLimit {
        scene_path,
        time_limit: options.time_limit,
    };
    let (scene, gpp) = build_global_planner(scene_path, &limit)?;
    let query = if start.is_some() || goal.is_some() || scene.query().is_some() {
        Some(query_of(&scene, scene_path, start, goal)?)
    } else {
        None
    };
    let search = match query {
        Some(q) => Some(enumerate_classes(&scene, &gpp, q, &options, &limit)?),
        None => None,
    };
    if let Some(out) = output {
        write_file(out, &graph_svg(&scene, &gpp, query, search.as_ref()))?;
        let classes = match &search {
            Some(s) => format!(
                ", the shortest paths of {} homotopy classes",
                s.classes.len()
            ),
            None => String::new(),
        };
        // With --json, stdout holds the JSON alone.
        let said = format!(
            "wrote {}: the free links and visibility graph of {}{classes}",
            out.display(),
            scene.name()
        );
        if json {
            writeln!(io.err, "{said}")?;
        } else {
            writeln!(io.out, "{said}")?;
        }
    }
    if json {
        let value = graph_json(&scene, &gpp, query, search.as_ref())?;
        writeln!(io.out, "{value}")?;
    }
    Ok(())
}

/// `hgpp graph --time-limit`, whose running out is an error.
struct GraphLimit<'a> {
    scene_path: &'a Path,
    time_limit: Option<(std::time::Duration, std::time::Instant)>,
}

impl GraphLimit<'_> {
    /// The deadline, if there is a limit.
    fn deadline(&self) -> Option<std::time::Instant> {
        self.time_limit.map(|(_, d)| d)
    }

    /// The error of a limit that ran out `during` a step, with a `note`.
    fn ran_out(&self, during: &str, note: &str) -> anyhow::Error {
        let limit = self.time_limit.map_or(0.0, |(t, _)| t.as_secs_f64());
        anyhow::anyhow!(
            "the time limit of {limit} s ran out {during} of {}{note}",
            self.scene_path.display()
        )
    }
}

/// `hgpp graph`'s first step: the scene, and its global planner
/// (decomposition and visibility graph), each within the time limit.
fn build_global_planner(
    scene_path: &Path,
    limit: &GraphLimit<'_>,
) -> Result<(Scene, GlobalPlanner)> {
    let deadline = limit.deadline();
    let give_up = limit.time_limit.map(|(t, d)| crate::loading_give_up(t, d));
    let Some(scene) = load_within(scene_path, give_up)? else {
        return Err(limit.ran_out("while loading the scene", ""));
    };
    if deadline.is_some_and(|d| std::time::Instant::now() > d) {
        return Err(limit.ran_out("while loading the scene", ""));
    }
    let gpp = match GlobalPlanner::new_within(&scene, deadline) {
        Err(planner::GppError::TimeLimit) => {
            return Err(limit.ran_out(
                "while building the global planner (decomposition and visibility graph)",
                "",
            ));
        }
        other => other.with_context(|| {
            format!(
                "cannot build the global planner of {}",
                scene_path.display()
            )
        })?,
    };
    Ok((scene, gpp))
}

/// The classes of `query`, shortest first, as `options` ask; a search the
/// time limit stopped is an error.
fn enumerate_classes(
    scene: &Scene,
    gpp: &GlobalPlanner,
    query: Query,
    options: &ClassOptions,
    limit: &GraphLimit<'_>,
) -> Result<planner::ClassSearch> {
    // The command line checked the cutoff (0, 6]: beyond a few arm lengths
    // the number of classes explodes (195,000 at 10 on narrow-passage)
    // while no arm could follow such paths.
    let config = GppConfig {
        cutoff_factor: options.cutoff,
        search: match options.search {
            SearchArg::BestFirst => Search::BestFirst,
            SearchArg::DepthFirst => Search::DepthFirst,
        },
        ..GppConfig::default()
    };
    let search = gpp
        .first_classes(
            query.start,
            query.goal,
            scene.robot().reach(),
            &config,
            Some(options.max_classes),
            limit.deadline(),
        )
        .with_context(|| format!("cannot search paths in {}", limit.scene_path.display()))?;
    if search.stopped_by == Some(planner::SearchStop::Deadline) {
        return Err(limit.ran_out(
            "during the class search",
            &format!(" ({} classes found)", search.classes.len()),
        ));
    }
    Ok(search)
}

/// `hgpp graph --output`: the figure of the graph, with the query and its
/// classes when there is one.
fn graph_svg(
    scene: &Scene,
    gpp: &GlobalPlanner,
    query: Option<Query>,
    search: Option<&planner::ClassSearch>,
) -> String {
    drawing::graph_figure(
        scene,
        gpp,
        query.zip(search).map(|(q, s)| (q.start, q.goal, s)),
    )
}

/// `hgpp graph --json`: the free links, the graph (with the query's start
/// and goal when there is one) and the classes found.
fn graph_json(
    scene: &Scene,
    gpp: &GlobalPlanner,
    query: Option<Query>,
    search: Option<&planner::ClassSearch>,
) -> Result<Value> {
    let (nodes, edges) = graph_nodes_and_edges_json(gpp, query)?;
    Ok(json!({
        "scene": scene.name(),
        "free_links": free_links_json(gpp),
        "nodes": nodes,
        "edges": edges,
        "start": query.map(|q| xy(q.start)),
        "goal": query.map(|q| xy(q.goal)),
        "cutoff": search.map(|s| s.cutoff),
        "classes": classes_json(search),
        "paths_explored": search.map(|s| s.paths_explored),
        "expansions": search.map(|s| s.expansions),
        "truncated": search.map(|s| s.truncated),
        "stopped_by": search.and_then(|s| s.stopped_by).map(|s| format!("{s:?}").to_lowercase()),
    }))
}

/// The decomposition's free links as JSON: their ends, midpoints and what
/// each end touches.
fn free_links_json(gpp: &GlobalPlanner) -> Vec<Value> {
    gpp.decomposition()
        .free_links()
        .iter()
        .map(|l| {
            json!({
                "a": xy(l.segment.a),
                "b": xy(l.segment.b),
                "midpoint": xy(l.segment.midpoint()),
                "ends": l.ends.iter().map(|e| format!("{e:?}")).collect::<Vec<_>>(),
            })
        })
        .collect()
}

/// The visibility graph's nodes and edges as JSON, extended by `query`
/// when there is one.
fn graph_nodes_and_edges_json(
    gpp: &GlobalPlanner,
    query: Option<Query>,
) -> Result<(Vec<Value>, Vec<Value>)> {
    Ok(match query {
        Some(q) => {
            let g = gpp.query_graph(q.start, q.goal)?;
            (
                g.nodes().iter().map(|p| xy(*p)).collect::<Vec<_>>(),
                g.edges()
                    .iter()
                    .map(|e| json!([e.a, e.b, e.length]))
                    .collect::<Vec<_>>(),
            )
        }
        None => (
            gpp.graph().nodes().iter().map(|p| xy(*p)).collect(),
            gpp.graph()
                .edges()
                .iter()
                .map(|e| json!([e.a, e.b, e.length]))
                .collect(),
        ),
    })
}

/// The classes found as JSON, shortest first (none without a search).
fn classes_json(search: Option<&planner::ClassSearch>) -> Vec<Value> {
    search
        .map(|s| {
            s.classes
                .iter()
                .map(|c| {
                    json!({
                        "length": c.length,
                        "signature": c.signature.to_string(),
                        "path": c.path.iter().map(|p| xy(*p)).collect::<Vec<_>>(),
                    })
                })
                .collect()
        })
        .unwrap_or_default()
}

pub(crate) fn plan(args: &PlanArgs, io: &mut Io<'_>) -> Result<u8> {
    // --time-limit bounds the whole command: what loading and building the
    // global planner took comes off the planner's own limit.
    let t0 = std::time::Instant::now();
    let give_up = crate::loading_give_up(args.time_limit, io.work_deadline(args.time_limit));
    // A scene loaded after the deadline gives an unsolved plan, as any
    // limit that runs out before planning starts.
    let Some(scene) = load_within(&args.scene, Some(give_up))? else {
        bail!(
            "the time limit of {} s ran out while loading the scene {}",
            planner::scene::fmt_num(args.time_limit.as_secs_f64()),
            args.scene.display()
        );
    };
    let robot = scene
        .robot()
        .on_base(args.base.unwrap_or(scene.robot().base()));
    let goal_config = crate::goal_config::of_plan(args, &scene, &robot);
    let query = query_of(
        &scene,
        &args.scene,
        args.start,
        args.goal.or(goal_config.as_ref().map(|g| g.point)),
    )?;
    let policy = match args.policy {
        None | Some(PolicyArg::All) => Policy::AllClasses,
        Some(PolicyArg::Shortest) => Policy::ShortestOnly,
    };
    let entry = args.planner;
    let mutation = match args.mutation {
        MutationArg::Gaussian => MutationKind::default(),
        MutationArg::Reset => MutationKind::UniformReset,
    };
    let (b, d) = args.rates.unwrap_or((
        planner::DEFAULT_BASE_MUTATION,
        planner::DEFAULT_DISTAL_MUTATION,
    ));
    let mut lmp = LmpConfig::paper(&scene, b, d, mutation);
    lmp.reuse_population = !args.random_population;
    lmp.continuous_motion = args.continuous;
    let options = PlannerOptions {
        policy: Some(policy),
        lmp: Some(lmp),
        class_attempts: Some(args.class_attempts as usize),
        max_classes: args.max_classes.map(|m| m as usize),
        rrt_iterations: args.iterations.map(|n| n as usize),
        ..PlannerOptions::default()
    };
    let deadline = Some(io.work_deadline(args.time_limit));
    let plan = match PlanningContext::new_within(scene.clone(), deadline) {
        // Out of time before planning could start: an unsolved plan.
        Err(planner::GppError::TimeLimit) => {
            Ok(Plan::out_of_time(robot.base(), query, t0.elapsed()))
        }
        Err(e) => {
            return Err(anyhow::Error::from(e).context(format!(
                "cannot build the global planner of {}",
                args.scene.display()
            )));
        }
        Ok(ctx) => {
            let planner = (entry.make)(&ctx, &robot, &options);
            // A start configuration: the command line's, else the scene's
            // when the start is the scene's too (a planner that takes only
            // a start point gets the scene's point).
            let start_config = match (&args.start_config, args.start) {
                (Some(q), _) => Some(q.0.clone()),
                (None, None) if entry.specs.accepts_start_configuration => {
                    scene.start_config().map(<[f64]>::to_vec)
                }
                _ => None,
            };
            let problem = match (start_config, goal_config) {
                (start, Some(g)) => {
                    let start = start.map_or(Start::Point(query.start), Start::Configuration);
                    Problem::to_configuration(robot.clone(), start, g.angles)
                }
                (Some(q), None) => Problem::from_configuration(robot.clone(), q, query.goal),
                (None, None) => Problem::from_query(robot.clone(), query),
            };
            planner.plan(&problem, &Stop::at_optional(deadline), args.seed)
        }
    };
    let plan = plan.with_context(|| format!("cannot plan in {}", args.scene.display()))?;
    if let Some(path) = &args.svg {
        write_file(
            path,
            &drawing::plan_figure(&scene, &robot, &plan, args.every),
        )?;
    }
    if let Some(path) = &args.html {
        let speed = args.speed.unwrap_or(drawing::DEFAULT_ANIMATION_SPEED);
        write_file(
            path,
            &drawing::plan_html_at_speed(&scene, &robot, &plan, speed),
        )?;
    }
    crate::trajectory::write(args, &robot, &plan, io)?;
    if args.json {
        writeln!(
            io.out,
            "{}",
            plan_json(&scene, &robot, &plan, args.seed, entry.name, policy)
        )?;
    } else if !crate::trajectory::to_stdout(args) {
        print_plan(&plan, io)?;
    }
    Ok(if plan.solved() { 0 } else { EXIT_NOT_SOLVED })
}

/// The plan as one JSON object (see the README for the fields): the plan's
/// own serialization ([`Plan::json`], angles unwrapped for `robot`), with
/// the scene's name, the seed, the planner and the policy, which the plan
/// does not know.
pub(crate) fn plan_json(
    scene: &Scene,
    robot: &planner::Robot,
    plan: &Plan,
    seed: u64,
    planner: &str,
    policy: Policy,
) -> Value {
    let mut value = serde_json::to_value(plan.json(robot)).expect("a plan serializes to JSON");
    value["scene"] = json!(scene.name());
    value["seed"] = json!(seed);
    value["planner"] = json!(planner);
    value["policy"] = json!(policy.name());
    value
}

fn print_plan(plan: &Plan, io: &mut Io<'_>) -> Result<()> {
    let o = &mut io.out;
    if plan.solved() {
        let by = match (plan.stage(), plan.class_index) {
            (Some(stage), Some(k)) => format!(
                "by the {} along class {k} of {} found",
                stage.name(),
                plan.classes_found
            ),
            (Some(stage), None) => format!("by the {}", stage.name()),
            (None, _) => String::new(),
        };
        writeln!(
            o,
            "solved {by}: {} configurations, {}, {:.1} ms",
            plan.configurations.len(),
            if plan.certified() {
                "every motion certified"
            } else {
                "not every motion certified"
            },
            plan.time.as_secs_f64() * 1e3
        )?;
    } else {
        writeln!(
            o,
            "not solved: {} ({:.1} ms)",
            plan.failure()
                .as_ref()
                .map(|f| f.to_string())
                .unwrap_or_default(),
            plan.time.as_secs_f64() * 1e3
        )?;
    }
    for a in &plan.attempts {
        writeln!(
            o,
            "  class {}{} (length {:.2}, {}): {}/{} goals reached{}",
            a.class_index,
            if a.attempt > 0 {
                format!(" attempt {}", a.attempt + 1)
            } else {
                String::new()
            },
            a.length,
            a.signature,
            a.goals_reached,
            a.goals,
            a.failure
                .as_ref()
                .map(|f| format!(", failed: {f}"))
                .unwrap_or_else(|| ", followed to the goal".into())
        )?;
    }
    writeln!(
        o,
        "  generations {}, evaluations {}, continuously valid: {}",
        plan.total_generations(),
        plan.evaluations,
        plan.continuous_valid
    )?;
    Ok(())
}
