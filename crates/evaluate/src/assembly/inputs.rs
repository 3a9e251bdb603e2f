//! The two input files of an assembly search, read and validated: the
//! module catalogue and the task. Both are RON; every problem is reported
//! as `file:line:col: message`, as scene files are.

use std::fmt;
use std::path::{Path, PathBuf};

use planner::scene::fmt_num;
use planner::{Point, Position, Query, Scene, SourceMap};
use serde::Deserialize;

/// One standard module: a link and the joint at its base.
#[derive(Clone, Debug, PartialEq)]
pub struct Module {
    /// Its name, as assemblies are written (`short-long-long`).
    pub name: String,
    /// The link's length.
    pub length: f64,
    /// What one costs (any unit; an assembly costs the sum of its modules).
    pub cost: f64,
    /// The joint at the module's base turns within ±this (radians);
    /// `f64::INFINITY` when it turns freely.
    pub joint_limit: f64,
    /// The link's width (0: thin).
    pub thickness: f64,
    /// At most this many of it in one assembly.
    pub max_count: usize,
}

/// The modules an assembly is made of, and how many it may have.
#[derive(Clone, Debug, PartialEq)]
pub struct Catalogue {
    /// The modules, in file order (assemblies refer to them by index).
    pub modules: Vec<Module>,
    /// The fewest modules of an assembly.
    pub min_modules: usize,
    /// The most modules of an assembly.
    pub max_modules: usize,
}

/// Random queries drawn by the paper's protocol with the base fixed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RandomQueries {
    /// How many.
    pub count: usize,
    /// Their seed (query `k` draws from its own stream of it).
    pub seed: u64,
}

/// A task: a scene and the queries every assembly must plan.
#[derive(Clone, Debug)]
pub struct Task {
    /// The task file.
    pub file: PathBuf,
    /// The scene file (resolved against the task file's folder).
    pub scene_file: PathBuf,
    /// The scene: workspace, obstacles, base (its links are ignored;
    /// its `self_collision` applies to every assembly).
    pub scene: Scene,
    /// The queries given in the file.
    pub queries: Vec<Query>,
    /// Further random queries, if asked for.
    pub random_queries: Option<RandomQueries>,
    /// The fraction of queries an assembly must solve, in (0, 1].
    pub required_success: f64,
    /// Seconds each query may take (a guard: a query that hits it makes
    /// the result depend on the machine; records say so).
    pub time_limit: f64,
}

/// Problems with an input file: every one found, with its position.
#[derive(Clone, Debug, PartialEq)]
pub struct InputError {
    /// The file.
    pub file: PathBuf,
    /// Problems, with their positions where known.
    pub problems: Vec<(Option<Position>, String)>,
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, (at, message)) in self.problems.iter().enumerate() {
            if k > 0 {
                writeln!(f)?;
            }
            match at {
                Some(p) => write!(f, "{}:{}:{}: {message}", self.file.display(), p.line, p.col)?,
                None => write!(f, "{}: {message}", self.file.display())?,
            }
        }
        Ok(())
    }
}

impl std::error::Error for InputError {}

/// The most assemblies a catalogue may describe: beyond it, enumerating
/// them alone takes too long to be what the user meant.
pub const MAX_ASSEMBLIES: usize = 2_000_000;
/// The most modules all assemblies of a catalogue may hold together
/// (assemblies × modules): the search keeps every assembly and its record
/// in memory, about 40 bytes a module, so this bounds it near a gigabyte.
/// (1,914,133 assemblies of 62 to 64 modules, under [`MAX_ASSEMBLIES`],
/// ran out of memory at 1.9 GB.)
pub const MAX_ASSEMBLY_MODULES: usize = 20_000_000;
/// The most modules one assembly may have.
pub const MAX_MODULES: usize = 64;
/// The most queries of a task.
pub const MAX_QUERIES: usize = 10_000;
/// The largest cost of one module: sums of up to [`MAX_MODULES`] stay exact
/// enough and finite.
pub const MAX_COST: f64 = 1e12;

fn read_text(path: &Path) -> Result<String, InputError> {
    planner::read_input_text(path).map_err(|e| InputError {
        file: path.to_path_buf(),
        problems: vec![(None, e.to_string())],
    })
}

fn parse_ron<T: for<'de> Deserialize<'de>>(text: &str, path: &Path) -> Result<T, InputError> {
    ron::from_str(text).map_err(|e| InputError {
        file: path.to_path_buf(),
        problems: vec![(
            Some(Position {
                line: e.span.start.line,
                col: e.span.start.col,
            }),
            e.code.to_string(),
        )],
    })
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CatalogueFile {
    modules: Vec<ModuleFile>,
    min_modules: usize,
    max_modules: usize,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ModuleFile {
    name: String,
    length: f64,
    cost: f64,
    #[serde(default)]
    joint_limit: Option<f64>,
    #[serde(default)]
    thickness: Option<f64>,
    #[serde(default)]
    max_count: Option<usize>,
}

impl Catalogue {
    /// Reads and validates the catalogue at `path`.
    pub fn load(path: impl AsRef<Path>) -> Result<Catalogue, InputError> {
        let path = path.as_ref();
        Catalogue::parse(&read_text(path)?, path)
    }

    /// Parses and validates catalogue text; `file` names it in errors.
    pub fn parse(text: &str, file: impl AsRef<Path>) -> Result<Catalogue, InputError> {
        let file = file.as_ref();
        let raw: CatalogueFile = parse_ron(text, file)?;
        let map = SourceMap::build(text);
        let mut problems = Vec::new();
        let mut report = |path: &str, message: String| problems.push((map.find(path), message));
        if raw.modules.is_empty() {
            report("modules", "the catalogue has no modules".into());
        }
        let mut modules = Vec::new();
        let mut names = std::collections::HashSet::new();
        for (k, m) in raw.modules.into_iter().enumerate() {
            check_module(k, &m, &mut names, &mut report);
            modules.push(module_of(m));
        }
        check_module_counts(raw.min_modules, raw.max_modules, &mut report);
        let catalogue = Catalogue {
            modules,
            min_modules: raw.min_modules,
            max_modules: raw.max_modules,
        };
        if let Some(message) = capacity_problem(&catalogue) {
            report("min_modules", message);
        }
        if problems.is_empty()
            && let Some(message) = too_many_assemblies(&catalogue)
        {
            problems.push((map.find("max_modules"), message));
        }
        if problems.is_empty()
            && let Some(message) = too_many_modules(&catalogue)
        {
            problems.push((map.find("max_modules"), message));
        }
        if problems.is_empty() {
            Ok(catalogue)
        } else {
            Err(InputError {
                file: file.to_path_buf(),
                problems,
            })
        }
    }

    /// How many modules the catalogue's assemblies hold in all (the sum of
    /// their lengths), counting up to a little over `cap`.
    pub fn count_assembly_modules(&self, cap: usize) -> usize {
        let mut count = 0usize;
        for_each_sequence(self, &mut |seq| {
            count += seq.len();
            count <= cap
        });
        count
    }

    /// How many assemblies the catalogue describes, counting up to `cap`.
    pub fn count_assemblies(&self, cap: usize) -> usize {
        let mut count = 0usize;
        for_each_sequence(self, &mut |_| {
            count += 1;
            count < cap
        });
        count
    }
}

/// Reports what is wrong with module `k` of a catalogue file: its name
/// (its characters, and whether `names`, the names so far, has it already),
/// length, cost, joint limit, thickness and cap.
fn check_module(
    k: usize,
    m: &ModuleFile,
    names: &mut std::collections::HashSet<String>,
    report: &mut impl FnMut(&str, String),
) {
    check_module_name(k, &m.name, names, report);
    check_module_values(k, m, report);
}

/// Reports a module name that is empty, too long, or has characters that
/// assembly names cannot hold, or that `names` (the names so far) has
/// already; adds it to them.
fn check_module_name(
    k: usize,
    name: &str,
    names: &mut std::collections::HashSet<String>,
    report: &mut impl FnMut(&str, String),
) {
    let at = format!("modules[{k}].name");
    if name.is_empty()
        || name.chars().count() > 64
        || name.chars().any(|c| c.is_control() || c == '-' || c == ',')
    {
        report(
            &at,
            format!(
                "module {k}: the name must be 1 to 64 characters, without control characters, '-' or ','"
            ),
        );
    }
    if let Some(c) = name.chars().find(|&c| is_invisible_format(c)) {
        report(
            &at,
            format!(
                "module {k}: the name holds U+{:04X}, an invisible direction or zero-width character (it would make the name print as another)",
                c as u32
            ),
        );
    }
    if !names.insert(name.to_string()) {
        report(&at, format!("module {k}: the name {name:?} is used twice"));
    }
}

/// Whether `c` is an invisible format character that changes how the text
/// around it prints: direction marks, embeddings, overrides and isolates,
/// zero-width spaces and joiners, the soft hyphen, the byte-order mark and
/// the interlinear annotation marks.
fn is_invisible_format(c: char) -> bool {
    matches!(
        c as u32,
        0x00AD
            | 0x061C
            | 0x180E
            | 0x200B..=0x200F
            | 0x202A..=0x202E
            | 0x2060..=0x206F
            | 0xFEFF
            | 0xFFF9..=0xFFFB
    )
}

/// Reports a module's length, cost, joint limit, thickness or cap out of
/// range.
fn check_module_values(k: usize, m: &ModuleFile, report: &mut impl FnMut(&str, String)) {
    let at = |f: &str| format!("modules[{k}].{f}");
    if !(m.length.is_finite() && m.length > 0.0 && m.length <= 2e4) {
        report(
            &at("length"),
            format!(
                "module {k}: the length must be positive and at most 2e4, found {}",
                fmt_num(m.length)
            ),
        );
    }
    if !(m.cost.is_finite() && (0.0..=MAX_COST).contains(&m.cost)) {
        report(
            &at("cost"),
            format!(
                "module {k}: the cost must be in [0, {MAX_COST:e}], found {}",
                fmt_num(m.cost)
            ),
        );
    }
    if let Some(l) = m.joint_limit
        && (l.is_nan() || l <= 0.0)
    {
        report(
            &at("joint_limit"),
            format!(
                "module {k}: the joint limit must be a positive angle in radians, found {}",
                fmt_num(l)
            ),
        );
    }
    if let Some(w) = m.thickness
        && !(w.is_finite() && (0.0..=2e4).contains(&w))
    {
        report(
            &at("thickness"),
            format!(
                "module {k}: the thickness must be finite and not negative, found {}",
                fmt_num(w)
            ),
        );
    }
    if m.max_count == Some(0) {
        report(
            &at("max_count"),
            format!("module {k}: max_count must be at least 1"),
        );
    }
}

/// The module a catalogue file's entry describes, its defaults filled in (a
/// joint limit of π or more turns freely).
fn module_of(m: ModuleFile) -> Module {
    // `+ 0.0` makes a −0.0 (which the range checks pass) 0.0: it would
    // print as -0 and sort before 0, against the documented tie-break.
    Module {
        name: m.name,
        length: m.length,
        cost: m.cost + 0.0,
        joint_limit: match m.joint_limit {
            Some(l) if l < std::f64::consts::PI => l,
            _ => f64::INFINITY,
        },
        thickness: m.thickness.unwrap_or(0.0) + 0.0,
        max_count: m.max_count.unwrap_or(usize::MAX),
    }
}

/// Reports what is wrong with a catalogue's bounds on the number of modules.
fn check_module_counts(
    min_modules: usize,
    max_modules: usize,
    report: &mut impl FnMut(&str, String),
) {
    if min_modules == 0 {
        report("min_modules", "min_modules must be at least 1".into());
    }
    if max_modules < min_modules {
        report(
            "max_modules",
            format!("max_modules ({max_modules}) is below min_modules ({min_modules})"),
        );
    }
    if max_modules > MAX_MODULES {
        report(
            "max_modules",
            format!("max_modules is {max_modules}; assemblies have at most {MAX_MODULES} modules"),
        );
    }
}

/// The problem of a catalogue whose module caps allow fewer modules than
/// its `min_modules`, if it has that problem.
fn capacity_problem(catalogue: &Catalogue) -> Option<String> {
    let capacity = catalogue
        .modules
        .iter()
        .map(|m| m.max_count)
        .fold(0usize, usize::saturating_add);
    (!catalogue.modules.is_empty() && capacity < catalogue.min_modules).then(|| {
        format!(
            "the module caps allow at most {capacity} modules, fewer than min_modules ({}): the catalogue describes no assembly",
            catalogue.min_modules
        )
    })
}

/// The problem of a catalogue that describes more than [`MAX_ASSEMBLIES`]
/// assemblies, if it has that problem.
fn too_many_assemblies(catalogue: &Catalogue) -> Option<String> {
    (catalogue.count_assemblies(MAX_ASSEMBLIES + 1) > MAX_ASSEMBLIES).then(|| {
        format!(
            "the catalogue describes over {MAX_ASSEMBLIES} assemblies; lower max_modules or cap modules with max_count"
        )
    })
}

/// The problem of a catalogue whose assemblies hold more than
/// [`MAX_ASSEMBLY_MODULES`] modules in all (the search's memory), if it
/// has that problem.
fn too_many_modules(catalogue: &Catalogue) -> Option<String> {
    (catalogue.count_assembly_modules(MAX_ASSEMBLY_MODULES) > MAX_ASSEMBLY_MODULES).then(|| {
        let assemblies = catalogue.count_assemblies(MAX_ASSEMBLIES + 1);
        format!(
            "the catalogue's {assemblies} assemblies of {} to {} modules hold over {MAX_ASSEMBLY_MODULES} modules in all, more than the search can keep in memory; lower max_modules or cap modules with max_count",
            catalogue.min_modules, catalogue.max_modules
        )
    })
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TaskFile {
    scene: String,
    #[serde(default)]
    queries: Vec<QueryFile>,
    #[serde(default)]
    random_queries: Option<RandomFile>,
    required_success: f64,
    #[serde(default)]
    time_limit: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct QueryFile {
    start: (f64, f64),
    goal: (f64, f64),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RandomFile {
    count: usize,
    seed: u64,
}

/// The default seconds per query of a task.
pub const DEFAULT_QUERY_TIME_LIMIT: f64 = 5.0;

impl Task {
    /// Reads and validates the task at `path`, and the scene it names.
    pub fn load(path: impl AsRef<Path>) -> Result<Task, InputError> {
        let path = path.as_ref();
        let text = read_text(path)?;
        let raw: TaskFile = parse_ron(&text, path)?;
        let map = SourceMap::build(&text);
        let mut problems = Vec::new();
        let mut report = |at: &str, message: String| problems.push((map.find(at), message));
        let folder = path.parent().unwrap_or(Path::new("."));
        let scene_file = folder.join(&raw.scene);
        let scene = load_task_scene(&scene_file, &raw.scene, &mut report);
        check_required_success(raw.required_success, &mut report);
        let time_limit = raw.time_limit.unwrap_or(DEFAULT_QUERY_TIME_LIMIT);
        check_time_limit(time_limit, &mut report);
        let random = raw.random_queries.map(|r| RandomQueries {
            count: r.count,
            seed: r.seed,
        });
        check_query_count(raw.queries.len(), random, &mut report);
        let queries = queries_of(&raw.queries);
        if let Some(scene) = &scene {
            check_query_points(scene, &queries, &mut report);
        }
        match scene {
            Some(scene) if problems.is_empty() => Ok(Task {
                file: path.to_path_buf(),
                scene_file,
                scene,
                queries,
                random_queries: random,
                required_success: raw.required_success,
                time_limit,
            }),
            _ => Err(InputError {
                file: path.to_path_buf(),
                problems,
            }),
        }
    }
}

/// The scene a task names (`name`, as written, resolved to `scene_file`),
/// or `None` with a report of why it is not valid.
fn load_task_scene(
    scene_file: &Path,
    name: &str,
    report: &mut impl FnMut(&str, String),
) -> Option<Scene> {
    match Scene::load(scene_file) {
        Ok(s) => Some(s),
        Err(e) => {
            report("scene", format!("the scene {name:?} is not valid:\n{e}"));
            None
        }
    }
}

/// Reports a task's `required_success` outside (0, 1].
fn check_required_success(required_success: f64, report: &mut impl FnMut(&str, String)) {
    if !(required_success > 0.0 && required_success <= 1.0) {
        report(
            "required_success",
            format!(
                "required_success must be in (0, 1], found {}",
                fmt_num(required_success)
            ),
        );
    }
}

/// Reports a task's seconds per query outside (0, 3600].
fn check_time_limit(time_limit: f64, report: &mut impl FnMut(&str, String)) {
    if !(time_limit > 0.0 && time_limit <= 3600.0) {
        report(
            "time_limit",
            format!(
                "time_limit must be in (0, 3600] seconds, found {}",
                fmt_num(time_limit)
            ),
        );
    }
}

/// Reports a task with no queries, or more than [`MAX_QUERIES`]: `given`
/// written out and the `random` ones.
fn check_query_count(
    given: usize,
    random: Option<RandomQueries>,
    report: &mut impl FnMut(&str, String),
) {
    let total = given.saturating_add(random.map_or(0, |r| r.count));
    if total == 0 {
        report(
            "queries",
            "the task has no queries (give queries or random_queries)".into(),
        );
    }
    if total > MAX_QUERIES {
        report(
            "queries",
            format!("the task has {total} queries; at most {MAX_QUERIES}"),
        );
    }
}

/// The queries written out in a task file.
fn queries_of(queries: &[QueryFile]) -> Vec<Query> {
    let pt = |(x, y): (f64, f64)| Point::new(x, y);
    queries
        .iter()
        .map(|q| Query {
            start: pt(q.start),
            goal: pt(q.goal),
        })
        .collect()
}

/// Reports every start and goal of `queries` that is not free in `scene`.
fn check_query_points(scene: &Scene, queries: &[Query], report: &mut impl FnMut(&str, String)) {
    for (k, q) in queries.iter().enumerate() {
        for (field, p) in [("start", q.start), ("goal", q.goal)] {
            if let Err(m) = scene.check_free_point(p) {
                report(
                    &format!("queries[{k}].{field}"),
                    format!("query {k}: the {field} {m}"),
                );
            }
        }
    }
}

/// Calls `visit` with every module sequence of the catalogue, in id order,
/// until it returns `false`. (Recursion depth: at most
/// [`MAX_MODULES`], checked on loading.)
pub(crate) fn for_each_sequence(c: &Catalogue, visit: &mut dyn FnMut(&[usize]) -> bool) {
    fn extend(
        c: &Catalogue,
        len: usize,
        seq: &mut Vec<usize>,
        counts: &mut [usize],
        visit: &mut dyn FnMut(&[usize]) -> bool,
    ) -> bool {
        if seq.len() == len {
            return visit(seq);
        }
        // Not enough modules left under their caps to fill the sequence:
        // nothing below (without this, caps below the length would walk
        // every partial sequence for none).
        let left: usize = c
            .modules
            .iter()
            .zip(counts.iter())
            .map(|(m, &n)| m.max_count.saturating_sub(n))
            .fold(0usize, usize::saturating_add);
        if left < len - seq.len() {
            return true;
        }
        for m in 0..c.modules.len() {
            if counts[m] < c.modules[m].max_count {
                counts[m] += 1;
                seq.push(m);
                let go_on = extend(c, len, seq, counts, visit);
                seq.pop();
                counts[m] -= 1;
                if !go_on {
                    return false;
                }
            }
        }
        true
    }
    let mut counts = vec![0; c.modules.len()];
    for len in c.min_modules..=c.max_modules.min(MAX_MODULES) {
        if !extend(c, len, &mut Vec::with_capacity(len), &mut counts, visit) {
            return;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assembly::search::enumerate;

    #[test]
    fn regression_negative_zero_cost_sorted_before_zero_against_the_tie_break() {
        let c = Catalogue::parse(
            "(modules: [(name: \"z\", length: 5.0, cost: -0.0), (name: \"p\", length: 5.0, cost: 0.0)], min_modules: 4, max_modules: 5)",
            "c.ron",
        )
        .unwrap();
        assert!(c.modules[0].cost.is_sign_positive());
        let all = enumerate(&c);
        let cost = |seq: &[usize]| all.iter().find(|a| a.modules == seq).unwrap().cost(&c);
        // Five z (once −0.0) and four with a p (0.0) cost the same: the
        // tie-break by fewer modules decides, as documented.
        assert_eq!(
            cost(&[0, 0, 0, 0, 0]).total_cmp(&cost(&[0, 0, 0, 1])),
            std::cmp::Ordering::Equal
        );
    }

    #[test]
    fn regression_names_with_direction_or_zero_width_characters_are_refused() {
        for name in ["a\u{202E}b", "a\u{200B}b", "\u{2067}a", "a\u{FEFF}"] {
            let text = format!(
                "(modules: [(name: \"{name}\", length: 5.0, cost: 1.0)], min_modules: 1, max_modules: 1)"
            );
            let e = Catalogue::parse(&text, "c.ron").unwrap_err();
            assert!(
                e.to_string().contains("c.ron:1:") && e.to_string().contains("zero-width"),
                "{e}"
            );
        }
        let fine =
            "(modules: [(name: \"é→ü\", length: 5.0, cost: 1.0)], min_modules: 1, max_modules: 1)";
        assert!(Catalogue::parse(fine, "c.ron").is_ok());
    }
}
