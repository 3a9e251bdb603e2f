//! Writer for OMPL's benchmark log format, so that hgpp's experiments can be
//! loaded by `ompl_benchmark_statistics` (which turns logs into an SQLite
//! database) and browsed in Planner Arena next to OMPL planners.
//!
//! The format is the text that `ompl::tools::Benchmark::saveResultsToStream`
//! writes and that `readBenchmarkLog` in OMPL's `ompl_benchmark_statistics.py`
//! reads (grammar in OMPL's `doc/markdown/benchmark.md`, "The benchmark
//! logfile format"). The parser is line-based and strict about a few things
//! that the grammar does not make obvious; this writer follows the parser and
//! refuses (with a [`LogError`]) input that it would not read back faithfully:
//!
//! - Single-token fields: the experiment name and the host name are read as
//!   the *last* whitespace-separated token of their line, so they must be one
//!   non-empty token (`my experiment` would otherwise become `experiment`).
//! - Counted lines are matched on fixed words: `N experiment properties` (even
//!   for N = 1), `N runs per planner`, `N planners` (even for N = 1), `N enum
//!   type(s)`; the other counts only read the leading number.
//! - Run rows: every value is followed by `"; "` (semicolon *and* space), the
//!   row is split on `"; "` and the last piece dropped. An empty field, `nan`
//!   or `inf` become SQL NULL, so a missing value (unsolved run's length,
//!   [`Value::Missing`], any non-finite [`Value::Real`]) is an empty field, as
//!   OMPL writes it. Booleans are `1`/`0` (`std::to_string(bool)`).
//! - Property names may contain spaces: the database column is the name with
//!   runs of whitespace replaced by `_` (`classes tried` → `classes_tried`).
//!   The column is added with an unquoted `ALTER TABLE`, so it must be an SQL
//!   identifier that is not a keyword, must not clash (case-insensitively) with
//!   another column of the same table, and `id`/`experimentid`/`plannerid` are
//!   taken. A run row must have exactly one value per property.
//! - The setup text is a `<<<|` … `|>>>` block read until a line *starting*
//!   with `|>>>`; a block without that line makes the parser loop forever, so
//!   the text always gets a final newline, and text lines that start with
//!   `|>>>` are indented by one space.
//! - The parser reads the file in Python's universal-newline mode, so `\r` is a
//!   line break too; one-line fields (planner names, parameters) must contain
//!   neither `\n` nor `\r`.
//!
//! [`try_write_log`] writes the log, including the optional parts in
//! [`LogExtras`] (experiment properties, enum types, progress properties).

use std::collections::{HashMap, HashSet};
use std::fmt::{self, Write as _};

/// The experiment header: what was run, where, when, and with which limits.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Experiment {
    /// Experiment name (one non-empty token: the parser keeps only the last word).
    pub name: String,
    /// Host name (one non-empty token, like `name`).
    pub host: String,
    /// CPU description (multi-line text; may be empty).
    pub cpu: String,
    /// Start of the experiment, seconds since the Unix epoch (written as UTC).
    pub date_unix_s: u64,
    /// The master random seed.
    pub seed: u64,
    /// Time limit per run, seconds.
    pub time_limit_s: f64,
    /// Memory limit per run, MB.
    pub memory_limit_mb: f64,
    /// Runs per planner (0 means "as many as fit in the time limit", as in OMPL).
    pub run_count: usize,
    /// Wall-clock time spent collecting the data, seconds.
    pub total_time_s: f64,
    /// `"<library> <version>"`, e.g. `"hgpp 0.1.0"`; stored by the parser as is.
    pub version: String,
    /// Free text describing the setup (scene, robot, configuration).
    pub setup: String,
}

/// A property value of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// A real number; NaN and ±∞ are written as a missing value.
    Real(f64),
    /// An integer (also the value of an [`PropertyType::Enum`] property).
    Integer(i64),
    /// A flag, written `1` or `0`.
    Boolean(bool),
    /// No value (e.g. the solution length of an unsolved run): an empty field.
    Missing,
}

impl Value {
    /// Whether the value is written as an empty field (SQL NULL).
    pub fn is_missing(&self) -> bool {
        match self {
            Value::Real(x) => !x.is_finite(),
            Value::Missing => true,
            Value::Integer(_) | Value::Boolean(_) => false,
        }
    }

    /// The field text as OMPL writes it (empty when missing).
    fn field(&self) -> String {
        match *self {
            Value::Real(x) if x.is_finite() => format_real(x),
            Value::Real(_) | Value::Missing => String::new(),
            Value::Integer(i) => i.to_string(),
            Value::Boolean(b) => u8::from(b).to_string(),
        }
    }

    /// Whether a value of this kind may stand in a column of type `ty`.
    fn fits(&self, ty: PropertyType) -> bool {
        if self.is_missing() {
            return true;
        }
        matches!(
            (self, ty),
            (Value::Real(_) | Value::Integer(_), PropertyType::Real)
                | (
                    Value::Integer(_),
                    PropertyType::Integer | PropertyType::Enum
                )
                | (Value::Boolean(_), PropertyType::Boolean)
        )
    }
}

impl From<f64> for Value {
    fn from(x: f64) -> Self {
        Value::Real(x)
    }
}

impl From<i64> for Value {
    fn from(i: i64) -> Self {
        Value::Integer(i)
    }
}

impl From<usize> for Value {
    /// Saturates at `i64::MAX` (a count that large is not a real count).
    fn from(n: usize) -> Self {
        Value::Integer(i64::try_from(n).unwrap_or(i64::MAX))
    }
}

impl From<bool> for Value {
    fn from(b: bool) -> Self {
        Value::Boolean(b)
    }
}

impl<T: Into<Value>> From<Option<T>> for Value {
    fn from(v: Option<T>) -> Self {
        v.map_or(Value::Missing, Into::into)
    }
}

/// The type of a property column, written after its name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PropertyType {
    /// `REAL`
    Real,
    /// `INTEGER`
    Integer,
    /// `BOOLEAN` (stored as 0/1)
    Boolean,
    /// `ENUM`: an integer indexing an [`EnumType`] of the same name.
    Enum,
}

impl PropertyType {
    /// The type keyword of the log (and the SQLite column type).
    pub fn keyword(self) -> &'static str {
        match self {
            PropertyType::Real => "REAL",
            PropertyType::Integer => "INTEGER",
            PropertyType::Boolean => "BOOLEAN",
            PropertyType::Enum => "ENUM",
        }
    }
}

impl fmt::Display for PropertyType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.keyword())
    }
}

/// One planner's block: its configuration and one row per run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PlannerBlock {
    /// Planner name as shown in Planner Arena (spaces allowed, one line).
    pub name: String,
    /// Planner parameters, written `name = value`, sorted by name as OMPL does
    /// (the parser identifies a configuration by name *and* this text).
    pub params: Vec<(String, String)>,
    /// Property names and types, in column order.
    pub properties: Vec<(String, PropertyType)>,
    /// One row per run, values in the order of `properties`.
    pub runs: Vec<Vec<Value>>,
}

/// An enumerated type: `values[i]` describes the integer `i` in columns of
/// type [`PropertyType::Enum`] whose column name is `name`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct EnumType {
    /// Name, equal to the column name of the properties using it (e.g. `status`).
    pub name: String,
    /// Descriptions of the values 0, 1, …
    pub values: Vec<String>,
}

/// Properties sampled during each run of one planner (e.g. best cost per
/// generation). OMPL requires a `time REAL` property: samples are keyed by
/// (run, time) in the database.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Progress {
    /// Names and types, in column order; one must be `time` of type REAL.
    pub properties: Vec<(String, PropertyType)>,
    /// `runs[r][s]` is sample `s` of run `r` (runs in the planner's run order),
    /// values in the order of `properties`.
    pub runs: Vec<Vec<Vec<Value>>>,
}

/// Optional parts of a log, written by [`try_write_log`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LogExtras {
    /// Experiment-level properties (columns of the `experiments` table), e.g.
    /// `("obstacles", Integer(4))`; the type is the value's kind.
    pub experiment_properties: Vec<(String, Value)>,
    /// Enumerated types used by [`PropertyType::Enum`] properties.
    pub enums: Vec<EnumType>,
    /// Progress data, `progress[i]` for planner `i` (may be shorter than the
    /// planner list; `None` means no progress data for that planner).
    pub progress: Vec<Option<Progress>>,
}

/// Why [`try_write_log`] refused its input.
#[derive(Debug, Clone, PartialEq)]
pub enum LogError {
    /// There is no planner block (OMPL refuses to save such a log).
    NoPlanners,
    /// Two planner blocks have the same name.
    DuplicatePlanner {
        /// The repeated name.
        name: String,
    },
    /// A text field the parser reads as one line or one token is malformed.
    InvalidText {
        /// Which field.
        field: String,
        /// What is wrong.
        reason: &'static str,
    },
    /// A property name would not become a valid, free database column.
    InvalidName {
        /// Where the name is declared.
        context: String,
        /// The name.
        name: String,
        /// What is wrong.
        reason: &'static str,
    },
    /// A run row does not have one value per property.
    RowLength {
        /// Planner name.
        planner: String,
        /// Run index.
        run: usize,
        /// Number of properties.
        expected: usize,
        /// Number of values.
        found: usize,
    },
    /// A value does not fit its column's type (e.g. a Boolean in an INTEGER column).
    TypeMismatch {
        /// Planner name.
        planner: String,
        /// Run index.
        run: usize,
        /// Property name.
        property: String,
        /// The column's type.
        expected: PropertyType,
        /// The value.
        found: Value,
    },
    /// A planner's number of runs differs from the experiment's `run_count`.
    RunCount {
        /// Planner name.
        planner: String,
        /// `Experiment::run_count`.
        expected: usize,
        /// Number of rows.
        found: usize,
    },
    /// An ENUM property has no enum type of its name, or a value out of range.
    Enum {
        /// Property name.
        property: String,
        /// What is wrong.
        reason: String,
    },
    /// Progress data is inconsistent with its planner.
    Progress {
        /// Planner name (or index when there is no such planner).
        planner: String,
        /// What is wrong.
        reason: String,
    },
    /// A number that must be finite is not.
    NonFinite {
        /// Which field.
        field: String,
    },
}

impl fmt::Display for LogError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LogError::NoPlanners => write!(f, "no planner blocks to write"),
            LogError::DuplicatePlanner { name } => write!(f, "planner name {name:?} appears twice"),
            LogError::InvalidText { field, reason } => write!(f, "{field}: {reason}"),
            LogError::InvalidName {
                context,
                name,
                reason,
            } => {
                write!(f, "{context}: property name {name:?} {reason}")
            }
            LogError::RowLength {
                planner,
                run,
                expected,
                found,
            } => write!(
                f,
                "planner {planner:?}, run {run}: {found} values for {expected} properties"
            ),
            LogError::TypeMismatch {
                planner,
                run,
                property,
                expected,
                found,
            } => write!(
                f,
                "planner {planner:?}, run {run}: value {found:?} does not fit {property:?} of type {expected}"
            ),
            LogError::RunCount {
                planner,
                expected,
                found,
            } => write!(
                f,
                "planner {planner:?} has {found} runs but the experiment declares {expected} runs per planner"
            ),
            LogError::Enum { property, reason } => {
                write!(f, "enum property {property:?}: {reason}")
            }
            LogError::Progress { planner, reason } => {
                write!(f, "progress of planner {planner:?}: {reason}")
            }
            LogError::NonFinite { field } => write!(f, "{field} must be a finite number"),
        }
    }
}

impl std::error::Error for LogError {}

/// The per-run properties users of OMPL benchmarks expect, in this order:
/// time REAL, solved BOOLEAN, approximate solution BOOLEAN, solution length
/// REAL, solution clearance REAL, solution segments INTEGER, graph states
/// INTEGER, memory REAL, correct solution BOOLEAN.
pub fn standard_properties() -> Vec<(String, PropertyType)> {
    use PropertyType::{Boolean, Integer, Real};
    [
        ("time", Real),
        ("solved", Boolean),
        ("approximate solution", Boolean),
        ("solution length", Real),
        ("solution clearance", Real),
        ("solution segments", Integer),
        ("graph states", Integer),
        ("memory", Real),
        ("correct solution", Boolean),
    ]
    .into_iter()
    .map(|(name, ty)| (name.to_owned(), ty))
    .collect()
}

/// Writes the log of `experiment` with `planners` and the optional `extras`,
/// or says why the input would not be read back faithfully by
/// `ompl_benchmark_statistics`.
///
/// This checks that one-line and one-token fields are well formed, that every
/// property name becomes a valid, free column, that every run row has one
/// value per property and each value fits its column type, that each planner
/// has `experiment.run_count` runs (unless it is 0), that planner names are
/// unique, that ENUM values index their enum type, and that progress data has
/// one series per run and a `time` column.
pub fn try_write_log(
    experiment: &Experiment,
    planners: &[PlannerBlock],
    extras: &LogExtras,
) -> Result<String, LogError> {
    let mut writer = Writer::new();
    writer.log(experiment, planners, extras)?;
    Ok(writer.out)
}

/// Formats a finite real so that it reads back as the same `f64` in Python and
/// SQLite: shortest round-trip digits, with an exponent for very large or very
/// small magnitudes (Rust's `Display` would write hundreds of digits).
fn format_real(x: f64) -> String {
    let magnitude = x.abs();
    if magnitude != 0.0 && !(1e-5..1e16).contains(&magnitude) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// `YYYY-MM-DD HH:MM:SS` in UTC (OMPL writes `%F %T`, in local time).
fn format_utc(unix_s: u64) -> String {
    let days = unix_s / 86_400;
    let secs = unix_s % 86_400;
    let (year, month, day) = civil_from_days(days);
    format!(
        "{year:04}-{month:02}-{day:02} {:02}:{:02}:{:02}",
        secs / 3600,
        secs / 60 % 60,
        secs % 60
    )
}

/// Gregorian date of `days` after 1970-01-01 (H. Hinnant's `civil_from_days`,
/// restricted to non-negative day counts).
fn civil_from_days(days: u64) -> (u64, u64, u64) {
    let z = days + 719_468;
    let era = z / 146_097;
    let doe = z % 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + u64::from(month <= 2);
    (year, month, day)
}

/// SQL words that SQLite (3.40) rejects as a bare column name in the parser's
/// `ALTER TABLE … ADD name TYPE` / `INSERT INTO … (name)` statements, plus the
/// `current_*` words, which parse but name a function instead of the column.
#[rustfmt::skip]
const SQL_RESERVED: &[&str] = &[
    "add", "all", "alter", "and", "as", "autoincrement", "between", "case", "cast", "check",
    "collate", "column", "commit", "constraint", "create", "current_date", "current_time",
    "current_timestamp", "default", "deferrable", "delete", "distinct", "drop", "else", "escape",
    "except", "exists", "foreign", "from", "group", "having", "in", "index", "insert", "intersect",
    "into", "is", "isnull", "join", "limit", "not", "nothing", "notnull", "null", "on", "or",
    "order", "primary", "raise", "references", "returning", "select", "set", "table", "then", "to",
    "transaction", "union", "unique", "update", "using", "values", "when", "where",
];

/// Columns the parser creates itself in each table.
const RUNS_COLUMNS: &[&str] = &["id", "experimentid", "plannerid"];
const PROGRESS_COLUMNS: &[&str] = &["runid"];
#[rustfmt::skip]
const EXPERIMENT_COLUMNS: &[&str] = &[
    "id", "name", "totaltime", "timelimit", "memorylimit", "runcount", "version", "hostname",
    "cpuinfo", "date", "seed", "setup",
];

/// The database column the parser makes of a run or progress property name:
/// whitespace-separated words joined by `_`.
fn column_of(name: &str) -> String {
    name.split_whitespace().collect::<Vec<_>>().join("_")
}

/// Why `name` cannot be a run/progress property name, or `None` if it can.
/// `taken` are the lower-cased columns the parser creates for that table.
fn name_problem(name: &str, taken: &[&str]) -> Option<&'static str> {
    let column = column_of(name);
    if column.is_empty() {
        return Some("is empty");
    }
    if !name
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == ' ')
    {
        return Some("may only contain ASCII letters, digits, '_' and spaces");
    }
    if column.starts_with(|c: char| c.is_ascii_digit()) {
        return Some("must not start with a digit");
    }
    let lower = column.to_ascii_lowercase();
    if SQL_RESERVED.contains(&lower.as_str()) {
        return Some("is an SQL keyword");
    }
    if taken.contains(&lower.as_str()) {
        return Some("is a column the parser uses itself");
    }
    None
}

/// Text for a `<<<|` … `|>>>` block: normalised line ends, a final newline,
/// and no line that the parser would take for the end marker.
fn block_text(text: &str) -> String {
    let normalised = text.replace("\r\n", "\n").replace('\r', "\n");
    let mut out = String::with_capacity(normalised.len() + 1);
    for line in normalised.lines() {
        if line.starts_with("|>>>") {
            out.push(' ');
        }
        out.push_str(line);
        out.push('\n');
    }
    out
}

/// Checks that `text` is one line as Python reads it (no `\n` or `\r`).
fn check_one_line(text: &str, field: &str) -> Result<(), LogError> {
    if text.contains(['\n', '\r']) {
        return Err(LogError::InvalidText {
            field: field.to_owned(),
            reason: "contains a line break",
        });
    }
    Ok(())
}

/// Checks that `text` is one non-empty, whitespace-free token (the parser
/// keeps only the last word of such a line).
fn check_one_token(text: &str, field: &str) -> Result<(), LogError> {
    if text.is_empty() {
        return Err(LogError::InvalidText {
            field: field.to_owned(),
            reason: "is empty",
        });
    }
    if text.contains(|c: char| c.is_whitespace() || c.is_control()) {
        return Err(LogError::InvalidText {
            field: field.to_owned(),
            reason: "must be one token (the parser keeps only the last word)",
        });
    }
    Ok(())
}

/// Checks that a header number is finite.
fn check_finite(x: f64, field: &str) -> Result<(), LogError> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(LogError::NonFinite {
            field: field.to_owned(),
        })
    }
}

/// Checks that `row` has exactly one value per property and that each value
/// fits its property's type.
fn check_row(
    planner: &str,
    run: usize,
    row: &[Value],
    properties: &[(String, PropertyType)],
) -> Result<(), LogError> {
    if row.len() != properties.len() {
        return Err(LogError::RowLength {
            planner: planner.to_owned(),
            run,
            expected: properties.len(),
            found: row.len(),
        });
    }
    for (value, (name, ty)) in row.iter().zip(properties) {
        if !value.fits(*ty) {
            return Err(LogError::TypeMismatch {
                planner: planner.to_owned(),
                run,
                property: name.clone(),
                expected: *ty,
                found: *value,
            });
        }
    }
    Ok(())
}

/// Checks property names: each must be a usable column, distinct within
/// `properties`, and spelled like any column of the same name (up to case)
/// that an earlier planner declared; `columns` records the declared columns,
/// lower-cased → spelling, over all planners.
fn check_property_names(
    context: &str,
    properties: &[(String, PropertyType)],
    taken: &[&str],
    columns: &mut HashMap<String, String>,
) -> Result<(), LogError> {
    let invalid = |name: &str, reason| LogError::InvalidName {
        context: context.to_owned(),
        name: name.to_owned(),
        reason,
    };
    let mut local = HashSet::new();
    for (name, _) in properties {
        if let Some(reason) = name_problem(name, taken) {
            return Err(invalid(name, reason));
        }
        let column = column_of(name);
        if !local.insert(column.to_ascii_lowercase()) {
            return Err(invalid(
                name,
                "appears twice (column names ignore case and spacing)",
            ));
        }
        match columns.get(&column.to_ascii_lowercase()) {
            Some(earlier) if *earlier != column => {
                return Err(invalid(
                    name,
                    "differs only in case from a column of an earlier planner",
                ));
            }
            Some(_) => {}
            None => {
                columns.insert(column.to_ascii_lowercase(), column);
            }
        }
    }
    Ok(())
}

/// Renders a log into `out`, failing on the first problem.
#[derive(Debug)]
struct Writer {
    out: String,
    /// Run columns already declared, lower-cased → spelling, over all planners
    /// (SQLite columns are case-insensitive and shared by all planners).
    run_columns: HashMap<String, String>,
    /// The same for progress columns.
    progress_columns: HashMap<String, String>,
}

impl Writer {
    fn new() -> Self {
        Writer {
            out: String::new(),
            run_columns: HashMap::new(),
            progress_columns: HashMap::new(),
        }
    }

    fn line(&mut self, args: fmt::Arguments<'_>) {
        // Writing to a String cannot fail.
        let _ = self.out.write_fmt(args);
        self.out.push('\n');
    }

    fn log(
        &mut self,
        exp: &Experiment,
        planners: &[PlannerBlock],
        extras: &LogExtras,
    ) -> Result<(), LogError> {
        if planners.is_empty() {
            return Err(LogError::NoPlanners);
        }
        if extras.progress.len() > planners.len() {
            return Err(LogError::Progress {
                planner: format!("#{}", planners.len()),
                reason: format!(
                    "{} progress entries for {} planners",
                    extras.progress.len(),
                    planners.len()
                ),
            });
        }
        self.header(exp, extras, planners.len())?;
        let mut names = HashSet::new();
        for (index, planner) in planners.iter().enumerate() {
            if !names.insert(planner.name.as_str()) {
                return Err(LogError::DuplicatePlanner {
                    name: planner.name.clone(),
                });
            }
            if exp.run_count != 0 && planner.runs.len() != exp.run_count {
                return Err(LogError::RunCount {
                    planner: planner.name.clone(),
                    expected: exp.run_count,
                    found: planner.runs.len(),
                });
            }
            let progress = extras.progress.get(index).and_then(Option::as_ref);
            self.planner(planner, progress, &extras.enums)?;
        }
        Ok(())
    }

    fn header(
        &mut self,
        exp: &Experiment,
        extras: &LogExtras,
        planner_count: usize,
    ) -> Result<(), LogError> {
        let words: Vec<&str> = exp.version.split_whitespace().collect();
        let [library, version] = words[..] else {
            return Err(LogError::InvalidText {
                field: "version".to_owned(),
                reason: "must be \"<library> <version>\"",
            });
        };
        // The parser stores "<first word> <last word>" of this line.
        self.line(format_args!("{library} version {version}"));
        check_one_token(&exp.name, "experiment name")?;
        self.line(format_args!("Experiment {}", exp.name));
        self.experiment_properties(&extras.experiment_properties)?;
        check_one_token(&exp.host, "host")?;
        self.line(format_args!("Running on {}", exp.host));
        self.line(format_args!("Starting at {}", format_utc(exp.date_unix_s)));
        let setup = block_text(&exp.setup);
        self.line(format_args!("<<<|\n{setup}|>>>"));
        // OMPL always writes the (optional in the grammar) cpu block.
        let cpu = block_text(&exp.cpu);
        self.line(format_args!("<<<|\n{cpu}|>>>"));
        check_finite(exp.time_limit_s, "time limit")?;
        check_finite(exp.memory_limit_mb, "memory limit")?;
        check_finite(exp.total_time_s, "total time")?;
        self.line(format_args!("{} is the random seed", exp.seed));
        self.line(format_args!(
            "{} seconds per run",
            format_real(exp.time_limit_s)
        ));
        self.line(format_args!(
            "{} MB per run",
            format_real(exp.memory_limit_mb)
        ));
        self.line(format_args!("{} runs per planner", exp.run_count));
        self.line(format_args!(
            "{} seconds spent to collect the data",
            format_real(exp.total_time_s)
        ));
        self.enums(&extras.enums)?;
        // "planners" even for one: the parser matches the last word exactly.
        self.line(format_args!("{planner_count} planners"));
        Ok(())
    }

    /// `N experiment properties` and `name TYPE = value` lines (always written,
    /// as OMPL does; "properties" even for one, as the parser requires).
    fn experiment_properties(&mut self, properties: &[(String, Value)]) -> Result<(), LogError> {
        let mut seen = HashSet::new();
        for (name, value) in properties {
            // The parser's column: the words before the type, concatenated
            // *without* separator, with '-' replaced by '_'.
            let column: String = name
                .split_whitespace()
                .collect::<String>()
                .replace('-', "_");
            let problem = name_problem(&column, EXPERIMENT_COLUMNS).or_else(|| {
                (!name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || "_- ".contains(c)))
                .then_some("may only contain ASCII letters, digits, '_', '-' and spaces")
            });
            let problem = problem
                .or_else(|| (!seen.insert(column.to_ascii_lowercase())).then_some("appears twice"));
            // An empty value makes the parser fail ("name TYPE =" has no " = ").
            let problem = problem.or_else(|| value.is_missing().then_some("has no (finite) value"));
            if let Some(reason) = problem {
                return Err(LogError::InvalidName {
                    context: "experiment properties".to_owned(),
                    name: name.clone(),
                    reason,
                });
            }
        }
        self.line(format_args!("{} experiment properties", properties.len()));
        for (name, value) in properties {
            let ty = match value {
                Value::Real(_) => PropertyType::Real,
                Value::Boolean(_) => PropertyType::Boolean,
                Value::Integer(_) | Value::Missing => PropertyType::Integer,
            };
            self.line(format_args!("{name} {ty} = {}", value.field()));
        }
        Ok(())
    }

    /// `N enum types` and `name|value0|value1…` lines.
    fn enums(&mut self, enums: &[EnumType]) -> Result<(), LogError> {
        let mut seen = HashSet::new();
        for e in enums {
            let problem = name_problem(&e.name, RUNS_COLUMNS)
                .or_else(|| e.name.contains(' ').then_some("must not contain spaces"))
                .or_else(|| (!seen.insert(e.name.to_ascii_lowercase())).then_some("appears twice"))
                .or_else(|| e.values.is_empty().then_some("has no values"))
                .or_else(|| {
                    e.values
                        .iter()
                        .any(|v| v.is_empty() || v.contains(['|', '\n', '\r']))
                        .then_some("has an empty value or one containing '|' or a line break")
                });
            if let Some(reason) = problem {
                return Err(LogError::InvalidName {
                    context: "enum types".to_owned(),
                    name: e.name.clone(),
                    reason,
                });
            }
        }
        let noun = if enums.len() == 1 { "type" } else { "types" };
        self.line(format_args!("{} enum {noun}", enums.len()));
        for e in enums {
            self.line(format_args!("{}|{}", e.name, e.values.join("|")));
        }
        Ok(())
    }

    fn planner(
        &mut self,
        planner: &PlannerBlock,
        progress: Option<&Progress>,
        enums: &[EnumType],
    ) -> Result<(), LogError> {
        let label = &planner.name;
        if planner.name.is_empty() {
            return Err(LogError::InvalidText {
                field: "planner name".to_owned(),
                reason: "is empty",
            });
        }
        check_one_line(&planner.name, "planner name")?;
        self.line(format_args!("{}", planner.name));

        // Sorted by name as OMPL does, so equal configurations compare equal.
        let mut params: Vec<&(String, String)> = Vec::with_capacity(planner.params.len());
        for param in &planner.params {
            let (key, value) = param;
            let context = format!("parameter {key:?} of planner {label:?}");
            check_one_line(key, &context)?;
            check_one_line(value, &context)?;
            params.push(param);
        }
        params.sort_by(|a, b| a.0.cmp(&b.0));
        self.line(format_args!("{} common properties", params.len()));
        for (key, value) in params {
            self.line(format_args!("{key} = {value}"));
        }

        let context = format!("properties of planner {label:?}");
        check_property_names(
            &context,
            &planner.properties,
            RUNS_COLUMNS,
            &mut self.run_columns,
        )?;
        for (position, (name, ty)) in planner.properties.iter().enumerate() {
            if *ty == PropertyType::Enum {
                check_enum(name, position, &planner.runs, enums)?;
            }
        }
        self.line(format_args!(
            "{} properties for each run",
            planner.properties.len()
        ));
        for (name, ty) in &planner.properties {
            self.line(format_args!("{name} {ty}"));
        }

        self.line(format_args!("{} runs", planner.runs.len()));
        for (run, row) in planner.runs.iter().enumerate() {
            check_row(label, run, row, &planner.properties)?;
            let mut text = String::new();
            for value in row {
                text.push_str(&value.field());
                text.push_str("; ");
            }
            self.line(format_args!("{text}"));
        }

        if let Some(progress) = progress {
            self.progress(planner, progress)?;
        }
        self.line(format_args!("."));
        Ok(())
    }

    /// The optional progress section.
    fn progress(&mut self, planner: &PlannerBlock, progress: &Progress) -> Result<(), LogError> {
        let label = planner.name.clone();
        let fail = |reason: String| LogError::Progress {
            planner: label.clone(),
            reason,
        };
        if progress.runs.len() != planner.runs.len() {
            return Err(fail(format!(
                "{} progress series for {} runs",
                progress.runs.len(),
                planner.runs.len()
            )));
        }
        if !progress
            .properties
            .iter()
            .any(|(n, t)| n == "time" && *t == PropertyType::Real)
        {
            return Err(fail("needs a \"time\" property of type REAL".to_owned()));
        }
        let context = format!("progress properties of planner {label:?}");
        check_property_names(
            &context,
            &progress.properties,
            PROGRESS_COLUMNS,
            &mut self.progress_columns,
        )?;
        let time_column = progress
            .properties
            .iter()
            .position(|(n, _)| n == "time")
            .unwrap_or(0);
        let mut rows = Vec::with_capacity(progress.runs.len());
        for (run, samples) in progress.runs.iter().enumerate() {
            // (run, time) is the table's primary key: the parser drops samples
            // with a repeated time, so times must exist and increase.
            let times: Vec<Option<f64>> = samples
                .iter()
                .map(|s| match s.get(time_column) {
                    Some(Value::Real(t)) if t.is_finite() => Some(*t),
                    Some(Value::Integer(t)) => Some(*t as f64),
                    _ => None,
                })
                .collect();
            let increasing = times
                .windows(2)
                .all(|w| matches!(w, [Some(a), Some(b)] if a < b));
            if times.contains(&None) || !increasing {
                return Err(fail(format!(
                    "run {run}: sample times must be present and strictly increasing"
                )));
            }
            let mut text = String::new();
            for sample in samples {
                check_row(&label, run, sample, &progress.properties)?;
                for value in sample {
                    text.push_str(&value.field());
                    text.push(',');
                }
                text.push(';');
            }
            rows.push(text);
        }
        self.line(format_args!(
            "{} progress properties for each run",
            progress.properties.len()
        ));
        for (name, ty) in &progress.properties {
            self.line(format_args!("{name} {ty}"));
        }
        self.line(format_args!("{} runs", rows.len()));
        for row in rows {
            self.line(format_args!("{row}"));
        }
        Ok(())
    }
}

/// An ENUM column needs an enum type of its column name, and its values
/// must index it.
fn check_enum(
    name: &str,
    position: usize,
    runs: &[Vec<Value>],
    enums: &[EnumType],
) -> Result<(), LogError> {
    let Some(e) = enums.iter().find(|e| e.name == column_of(name)) else {
        return Err(LogError::Enum {
            property: name.to_owned(),
            reason: "no enum type of that name".to_owned(),
        });
    };
    for (run, row) in runs.iter().enumerate() {
        if let Some(Value::Integer(v)) = row.get(position)
            && !usize::try_from(*v).is_ok_and(|v| v < e.values.len())
        {
            return Err(LogError::Enum {
                property: name.to_owned(),
                reason: format!("run {run} has value {v}, outside 0..{}", e.values.len()),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn experiment() -> Experiment {
        Experiment {
            name: "robustness-maze".to_owned(),
            host: "lab1".to_owned(),
            cpu: "2 cores".to_owned(),
            date_unix_s: 1_700_000_000,
            seed: 7,
            time_limit_s: 10.0,
            memory_limit_mb: 4096.0,
            run_count: 2,
            total_time_s: 3.5,
            version: "hgpp 0.1.0".to_owned(),
            setup: "scene maze.ron".to_owned(),
        }
    }

    /// One planner, a solved and an unsolved run.
    fn planner(name: &str) -> PlannerBlock {
        PlannerBlock {
            name: name.to_owned(),
            params: vec![
                ("population".to_owned(), "50".to_owned()),
                ("policy".to_owned(), "all".to_owned()),
            ],
            properties: vec![
                ("time".to_owned(), PropertyType::Real),
                ("solved".to_owned(), PropertyType::Boolean),
                ("solution length".to_owned(), PropertyType::Real),
                ("classes tried".to_owned(), PropertyType::Integer),
            ],
            runs: vec![
                vec![
                    Value::Real(0.25),
                    Value::Boolean(true),
                    Value::Real(12.5),
                    Value::Integer(3),
                ],
                vec![
                    Value::Real(10.0),
                    Value::Boolean(false),
                    Value::Real(f64::NAN),
                    Value::Integer(7),
                ],
            ],
        }
    }

    fn lines(text: &str) -> Vec<&str> {
        text.lines().collect()
    }

    /// The log of valid input without extras.
    fn write(experiment: &Experiment, planners: &[PlannerBlock]) -> String {
        try_write_log(experiment, planners, &LogExtras::default()).expect("valid input")
    }

    /// The run rows of the first planner block, as the parser sees them.
    fn run_rows(log: &str) -> Vec<String> {
        let all = lines(log);
        let start = all
            .iter()
            .position(|l| l.ends_with(" runs") && !l.ends_with("per planner"))
            .unwrap_or(all.len());
        let count: usize = all[start]
            .split(' ')
            .next()
            .and_then(|n| n.parse().ok())
            .unwrap_or(0);
        all[start + 1..start + 1 + count]
            .iter()
            .map(|s| (*s).to_owned())
            .collect()
    }

    #[test]
    fn golden_log_matches_ompl_layout() {
        // Written by hand from Benchmark::saveResultsToStream: header, setup
        // and cpu blocks, counts, then the planner block closed by ".".
        let expected = "\
hgpp version 0.1.0
Experiment robustness-maze
0 experiment properties
Running on lab1
Starting at 2023-11-14 22:13:20
<<<|
scene maze.ron
|>>>
<<<|
2 cores
|>>>
7 is the random seed
10 seconds per run
4096 MB per run
2 runs per planner
3.5 seconds spent to collect the data
0 enum types
1 planners
hgpp all
2 common properties
policy = all
population = 50
4 properties for each run
time REAL
solved BOOLEAN
solution length REAL
classes tried INTEGER
2 runs
0.25; 1; 12.5; 3; \n10; 0; ; 7; \n.
";
        assert_eq!(
            try_write_log(&experiment(), &[planner("hgpp all")], &LogExtras::default()),
            Ok(expected.to_owned())
        );
    }

    #[test]
    fn counts_keep_the_words_the_parser_matches() {
        // The parser matches "planners", "experiment properties" and
        // "runs per planner" as last words, also for a count of one.
        let extras = LogExtras {
            experiment_properties: vec![("obstacles".to_owned(), Value::Integer(4))],
            ..LogExtras::default()
        };
        let log = try_write_log(&experiment(), &[planner("a")], &extras).unwrap_or_default();
        let all = lines(&log);
        assert!(all.contains(&"1 planners"), "{log}");
        assert!(all.contains(&"1 experiment properties"), "{log}");
        assert!(all.contains(&"obstacles INTEGER = 4"), "{log}");
        assert!(all.contains(&"2 runs per planner"), "{log}");
        // Header order as the parser reads it.
        let order = [
            "hgpp version",
            "Experiment ",
            "1 experiment properties",
            "Running on ",
            "Starting at ",
            "<<<|",
            "7 is the random seed",
            "10 seconds per run",
            "4096 MB per run",
            "2 runs per planner",
            "3.5 seconds spent to collect the data",
            "0 enum types",
            "1 planners",
            "a",
        ];
        let positions: Vec<usize> = order
            .iter()
            .map(|p| {
                all.iter()
                    .position(|l| l.starts_with(p))
                    .unwrap_or(usize::MAX)
            })
            .collect();
        assert!(
            positions.windows(2).all(|w| w[0] < w[1]),
            "{positions:?}\n{log}"
        );
    }

    #[test]
    fn run_rows_have_one_field_per_property() {
        let block = planner("p");
        let rows = run_rows(&write(&experiment(), std::slice::from_ref(&block)));
        assert_eq!(rows.len(), block.runs.len());
        for row in rows {
            // The parser splits on "; " and drops the last (empty) piece.
            let fields: Vec<&str> = row.split("; ").collect();
            assert_eq!(fields.len(), block.properties.len() + 1, "{row:?}");
            assert_eq!(fields.last(), Some(&""), "{row:?}");
        }
    }

    #[test]
    fn booleans_are_written_as_one_and_zero() {
        let rows = run_rows(&write(&experiment(), &[planner("p")]));
        let solved: Vec<&str> = rows
            .iter()
            .map(|r| r.split("; ").nth(1).unwrap_or("?"))
            .collect();
        assert_eq!(solved, ["1", "0"]);
    }

    #[test]
    fn non_finite_and_missing_values_are_empty_fields() {
        let mut block = planner("p");
        block.runs = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY]
            .iter()
            .map(|&x| {
                vec![
                    Value::Real(x),
                    Value::Missing,
                    Value::Real(1.0),
                    Value::Missing,
                ]
            })
            .collect();
        block.runs.push(vec![
            Value::Real(2.0),
            Value::Missing,
            Value::Real(f64::NAN),
            Value::Missing,
        ]);
        // Missing values are valid in any column.
        let log = write(
            &Experiment {
                run_count: 4,
                ..experiment()
            },
            &[block],
        );
        assert_eq!(
            run_rows(&log),
            ["; ; 1; ; ", "; ; 1; ; ", "; ; 1; ; ", "2; ; ; ; "]
        );
    }

    #[test]
    fn names_with_spaces_are_kept() {
        let log = write(&experiment(), &[planner("hgpp all classes")]);
        let all = lines(&log);
        assert!(all.contains(&"hgpp all classes"));
        assert!(all.contains(&"classes tried INTEGER"));
        assert!(all.contains(&"solution length REAL"));
    }

    #[test]
    fn regression_experiment_and_host_names_must_be_single_tokens() {
        // The parser keeps only the last word of these lines.
        let log = write(&experiment(), &[planner("p")]);
        assert!(lines(&log).contains(&"Experiment robustness-maze"), "{log}");
        assert!(lines(&log).contains(&"Running on lab1"), "{log}");
        let refused =
            |exp: Experiment| match try_write_log(&exp, &[planner("p")], &LogExtras::default()) {
                Err(LogError::InvalidText { field, reason }) => Some((field, reason)),
                _ => None,
            };
        let spaced = Experiment {
            name: "my robustness run".to_owned(),
            ..experiment()
        };
        assert_eq!(
            refused(spaced),
            Some((
                "experiment name".to_owned(),
                "must be one token (the parser keeps only the last word)"
            ))
        );
        let tabbed = Experiment {
            host: "lab\t1".to_owned(),
            ..experiment()
        };
        assert_eq!(
            refused(tabbed),
            Some((
                "host".to_owned(),
                "must be one token (the parser keeps only the last word)"
            ))
        );
        let unnamed = Experiment {
            name: String::new(),
            ..experiment()
        };
        assert_eq!(
            refused(unnamed),
            Some(("experiment name".to_owned(), "is empty"))
        );
        let no_host = Experiment {
            host: String::new(),
            ..experiment()
        };
        assert_eq!(refused(no_host), Some(("host".to_owned(), "is empty")));
    }

    #[test]
    fn header_needs_a_two_word_version_and_finite_numbers() {
        let exp = Experiment {
            version: "hgpp".to_owned(),
            ..experiment()
        };
        assert!(matches!(
            try_write_log(&exp, &[planner("p")], &LogExtras::default()),
            Err(LogError::InvalidText { ref field, .. }) if field == "version"
        ));
        for (exp, field) in [
            (
                Experiment {
                    time_limit_s: f64::NAN,
                    ..experiment()
                },
                "time limit",
            ),
            (
                Experiment {
                    memory_limit_mb: f64::INFINITY,
                    ..experiment()
                },
                "memory limit",
            ),
            (
                Experiment {
                    total_time_s: f64::NEG_INFINITY,
                    ..experiment()
                },
                "total time",
            ),
        ] {
            assert_eq!(
                try_write_log(&exp, &[planner("p")], &LogExtras::default()),
                Err(LogError::NonFinite {
                    field: field.to_owned()
                })
            );
        }
    }

    #[test]
    fn regression_setup_block_always_ends_with_the_marker_line() {
        // Without a line starting with "|>>>" the parser never stops reading.
        let exp = Experiment {
            setup: "a\r\n|>>> not the end\rb".to_owned(),
            cpu: "2 cores\n|>>>x".to_owned(),
            ..experiment()
        };
        let log = write(&exp, &[planner("p")]);
        let all = lines(&log);
        let open = all.iter().position(|l| *l == "<<<|").unwrap_or(0);
        let close = all.iter().position(|l| l.starts_with("|>>>")).unwrap_or(0);
        assert_eq!(&all[open + 1..close], ["a", " |>>> not the end", "b"]);
        assert_eq!(all[close], "|>>>");
        // The cpu block follows, escaped the same way.
        assert_eq!(
            &all[close + 1..close + 5],
            ["<<<|", "2 cores", " |>>>x", "|>>>"]
        );
        assert_eq!(all[close + 5], "7 is the random seed");
        // An empty cpu text still gives a well-formed (empty) block.
        let empty = write(
            &Experiment {
                cpu: String::new(),
                ..experiment()
            },
            &[planner("p")],
        );
        assert!(
            empty.contains("|>>>\n<<<|\n|>>>\n7 is the random seed\n"),
            "{empty}"
        );
    }

    #[test]
    fn params_are_sorted_by_name_like_ompl() {
        let mut block = planner("p");
        block.params = vec![
            ("z".to_owned(), "1".to_owned()),
            ("a".to_owned(), "2 3".to_owned()),
        ];
        let log = write(&experiment(), std::slice::from_ref(&block));
        let all = lines(&log);
        let at = all
            .iter()
            .position(|l| *l == "2 common properties")
            .unwrap_or(0);
        assert_eq!(&all[at + 1..at + 3], ["a = 2 3", "z = 1"]);
        // A line break would end the parameter line early.
        for broken in ["2\n3", "2\r3"] {
            block.params[1].1 = broken.to_owned();
            assert!(matches!(
                try_write_log(
                    &experiment(),
                    std::slice::from_ref(&block),
                    &LogExtras::default()
                ),
                Err(LogError::InvalidText {
                    reason: "contains a line break",
                    ..
                })
            ));
        }
        let mut block = planner("p\nq");
        block.params.clear();
        assert_eq!(
            try_write_log(&experiment(), &[block], &LogExtras::default()),
            Err(LogError::InvalidText {
                field: "planner name".to_owned(),
                reason: "contains a line break"
            })
        );
    }

    #[test]
    fn reals_read_back_as_the_same_number_and_stay_short() {
        let values = [
            0.0,
            -0.0,
            1.0,
            0.1,
            0.1 + 0.2,
            1e-5,
            9.99e-6,
            1e15,
            1e16,
            -1.5e-7,
            1e-300,
            1e300,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
            -123_456.789,
            1.0 / 3.0,
        ];
        for x in values {
            let text = format_real(x);
            assert_eq!(text.parse::<f64>().ok(), Some(x), "{x:e} written as {text}");
            assert!(text.len() <= 24, "{x:e} written as {text}");
            assert!(!text.contains([' ', ';', ',']), "{text}");
        }
    }

    #[test]
    fn utc_dates_match_known_calendar_days() {
        // Reference values from Python's datetime (UTC).
        assert_eq!(format_utc(0), "1970-01-01 00:00:00");
        assert_eq!(format_utc(951_782_400), "2000-02-29 00:00:00");
        assert_eq!(format_utc(951_868_799), "2000-02-29 23:59:59");
        assert_eq!(format_utc(1_700_000_000), "2023-11-14 22:13:20");
        assert_eq!(format_utc(4_107_542_399), "2100-02-28 23:59:59");
        assert_eq!(format_utc(253_402_300_799), "9999-12-31 23:59:59");
        // No overflow at the far end (u64::MAX mod 86400 s is 07:00:15).
        assert!(format_utc(u64::MAX).ends_with(" 07:00:15"));
    }

    #[test]
    fn strict_mode_rejects_rows_of_wrong_length() {
        let mut block = planner("p");
        block.runs[0].pop();
        block.runs[1].push(Value::Integer(1));
        let err = try_write_log(
            &experiment(),
            std::slice::from_ref(&block),
            &LogExtras::default(),
        );
        assert_eq!(
            err,
            Err(LogError::RowLength {
                planner: "p".to_owned(),
                run: 0,
                expected: 4,
                found: 3
            })
        );
        // Too long a row is refused as well.
        block.runs[0].push(Value::Integer(3));
        assert_eq!(
            try_write_log(&experiment(), &[block], &LogExtras::default()),
            Err(LogError::RowLength {
                planner: "p".to_owned(),
                run: 1,
                expected: 4,
                found: 5
            })
        );
    }

    #[test]
    fn strict_mode_rejects_values_of_the_wrong_type() {
        let mut block = planner("p");
        block.runs[1][1] = Value::Integer(0);
        let err = try_write_log(&experiment(), &[block], &LogExtras::default());
        assert!(
            matches!(err, Err(LogError::TypeMismatch { run: 1, ref property, .. }) if property == "solved")
        );
        // An integer in a REAL column is fine (SQLite stores it as a real).
        let mut block = planner("p");
        block.runs[0][0] = Value::Integer(1);
        assert!(try_write_log(&experiment(), &[block], &LogExtras::default()).is_ok());
    }

    #[test]
    fn strict_mode_rejects_names_the_parser_cannot_turn_into_columns() {
        for bad in [
            "order",
            "Select",
            "id",
            "plannerid",
            "",
            "2nd try",
            "a-b",
            "solution (m)",
        ] {
            let mut block = planner("p");
            block.properties[3].0 = bad.to_owned();
            let err = try_write_log(&experiment(), &[block], &LogExtras::default());
            assert!(
                matches!(err, Err(LogError::InvalidName { ref name, .. }) if name == bad),
                "{bad:?}: {err:?}"
            );
        }
        // Duplicates, also up to case and spacing, within one planner.
        for duplicate in ["Solution  length", "solution_length", "TIME"] {
            let mut block = planner("p");
            block.properties[3].0 = duplicate.to_owned();
            assert!(
                matches!(
                    try_write_log(&experiment(), &[block], &LogExtras::default()),
                    Err(LogError::InvalidName { ref name, reason, .. })
                        if name == duplicate && reason.starts_with("appears twice")
                ),
                "{duplicate:?}"
            );
        }
    }

    #[test]
    fn strict_mode_rejects_columns_differing_in_case_across_planners() {
        let mut second = planner("q");
        second.properties[0].0 = "Time".to_owned();
        let planners = [planner("p"), second];
        assert!(matches!(
            try_write_log(&experiment(), &planners, &LogExtras::default()),
            Err(LogError::InvalidName { ref name, .. }) if name == "Time"
        ));
        // The same spelling in both planners shares one column.
        let log = write(&experiment(), &[planner("p"), planner("q")]);
        assert_eq!(
            lines(&log).iter().filter(|l| **l == "time REAL").count(),
            2,
            "{log}"
        );
    }

    #[test]
    fn strict_mode_checks_run_count_planner_names_and_emptiness() {
        let exp = Experiment {
            run_count: 3,
            ..experiment()
        };
        assert!(matches!(
            try_write_log(&exp, &[planner("p")], &LogExtras::default()),
            Err(LogError::RunCount {
                expected: 3,
                found: 2,
                ..
            })
        ));
        let exp = Experiment {
            run_count: 0,
            ..experiment()
        };
        assert!(try_write_log(&exp, &[planner("p")], &LogExtras::default()).is_ok());
        assert_eq!(
            try_write_log(
                &experiment(),
                &[planner("p"), planner("p")],
                &LogExtras::default()
            ),
            Err(LogError::DuplicatePlanner {
                name: "p".to_owned()
            })
        );
        assert_eq!(
            try_write_log(&experiment(), &[], &LogExtras::default()),
            Err(LogError::NoPlanners)
        );
    }

    fn status_planner(values: [i64; 2]) -> PlannerBlock {
        let mut block = planner("p");
        block
            .properties
            .push(("status".to_owned(), PropertyType::Enum));
        for (row, v) in block.runs.iter_mut().zip(values) {
            row.push(Value::Integer(v));
        }
        block
    }

    fn status_enum() -> EnumType {
        EnumType {
            name: "status".to_owned(),
            values: vec!["exact".to_owned(), "none".to_owned()],
        }
    }

    #[test]
    fn enum_types_are_declared_in_the_header_and_checked() {
        let extras = LogExtras {
            enums: vec![status_enum()],
            ..LogExtras::default()
        };
        let log =
            try_write_log(&experiment(), &[status_planner([0, 1])], &extras).unwrap_or_default();
        let all = lines(&log);
        let at = all
            .iter()
            .position(|l| *l == "1 enum type")
            .unwrap_or(usize::MAX - 1);
        assert_eq!(all.get(at + 1), Some(&"status|exact|none"), "{log}");
        assert_eq!(all.get(at + 2), Some(&"1 planners"), "{log}");
        assert!(all.contains(&"status ENUM"));
        assert!(matches!(
            try_write_log(&experiment(), &[status_planner([0, 2])], &extras),
            Err(LogError::Enum { .. })
        ));
        assert!(matches!(
            try_write_log(&experiment(), &[status_planner([-1, 0])], &extras),
            Err(LogError::Enum { .. })
        ));
        assert!(matches!(
            try_write_log(
                &experiment(),
                &[status_planner([0, 1])],
                &LogExtras::default()
            ),
            Err(LogError::Enum { .. })
        ));
        let bad = LogExtras {
            enums: vec![EnumType {
                name: "status".to_owned(),
                values: vec!["a|b".to_owned()],
            }],
            ..LogExtras::default()
        };
        assert!(matches!(
            try_write_log(&experiment(), &[planner("p")], &bad),
            Err(LogError::InvalidName { .. })
        ));
    }

    fn progress(series: usize) -> Progress {
        Progress {
            properties: vec![
                ("time".to_owned(), PropertyType::Real),
                ("best cost".to_owned(), PropertyType::Real),
            ],
            runs: (0..series)
                .map(|r| {
                    (0..2)
                        .map(|s| {
                            vec![
                                Value::Real(0.5 * (s + 1) as f64),
                                Value::Real((10 - r - s) as f64),
                            ]
                        })
                        .collect()
                })
                .collect(),
        }
    }

    #[test]
    fn progress_section_sits_between_runs_and_end_marker() {
        let extras = LogExtras {
            progress: vec![Some(progress(2))],
            ..LogExtras::default()
        };
        let log = try_write_log(&experiment(), &[planner("p")], &extras).unwrap_or_default();
        let all = lines(&log);
        let at = all
            .iter()
            .position(|l| l.starts_with("10; 0;"))
            .unwrap_or(usize::MAX - 10);
        assert_eq!(
            all.get(at + 1..at + 7),
            Some(
                &[
                    "2 progress properties for each run",
                    "time REAL",
                    "best cost REAL",
                    "2 runs",
                    "0.5,10,;1,9,;",
                    "0.5,9,;1,8,;",
                ][..]
            ),
            "{log}"
        );
        assert_eq!(all.get(at + 7), Some(&"."));
        assert_eq!(all.len(), at + 8);
    }

    #[test]
    fn progress_needs_one_series_per_run_and_a_time_column() {
        let short = LogExtras {
            progress: vec![Some(progress(1))],
            ..LogExtras::default()
        };
        assert!(matches!(
            try_write_log(&experiment(), &[planner("p")], &short),
            Err(LogError::Progress { .. })
        ));
        let mut untimed = progress(2);
        untimed.properties[0].0 = "clock".to_owned();
        let untimed = LogExtras {
            progress: vec![Some(untimed)],
            ..LogExtras::default()
        };
        assert!(matches!(
            try_write_log(&experiment(), &[planner("p")], &untimed),
            Err(LogError::Progress { .. })
        ));
        let too_many = LogExtras {
            progress: vec![None, Some(progress(2))],
            ..LogExtras::default()
        };
        assert!(matches!(
            try_write_log(&experiment(), &[planner("p")], &too_many),
            Err(LogError::Progress { .. })
        ));
        let mut repeated = progress(2);
        repeated.runs[1][1][0] = Value::Real(0.5);
        let repeated = LogExtras {
            progress: vec![Some(repeated)],
            ..LogExtras::default()
        };
        assert!(matches!(
            try_write_log(&experiment(), &[planner("p")], &repeated),
            Err(LogError::Progress { .. })
        ));
        let none = LogExtras {
            progress: vec![None],
            ..LogExtras::default()
        };
        let log = try_write_log(&experiment(), &[planner("p")], &none).unwrap_or_default();
        assert!(!log.contains("progress properties"), "{log}");
    }

    #[test]
    fn experiment_properties_need_a_finite_value_and_a_free_column() {
        for (name, value) in [
            ("obstacles", Value::Missing),
            ("scale", Value::Real(f64::NAN)),
            ("seed", Value::Integer(1)),
            ("host name", Value::Integer(1)),
            ("a=b", Value::Integer(1)),
        ] {
            let extras = LogExtras {
                experiment_properties: vec![(name.to_owned(), value)],
                ..LogExtras::default()
            };
            assert!(
                matches!(
                    try_write_log(&experiment(), &[planner("p")], &extras),
                    Err(LogError::InvalidName { .. })
                ),
                "{name}"
            );
        }
    }

    #[test]
    fn value_conversions_map_none_to_missing() {
        assert_eq!(Value::from(Some(2.5)), Value::Real(2.5));
        assert_eq!(Value::from(None::<f64>), Value::Missing);
        assert_eq!(Value::from(Some(true)), Value::Boolean(true));
        assert_eq!(Value::from(3usize), Value::Integer(3));
        assert_eq!(Value::from(usize::MAX), Value::Integer(i64::MAX));
    }

    #[test]
    fn standard_properties_are_in_the_documented_order() {
        let names: Vec<String> = standard_properties()
            .iter()
            .map(|(n, t)| format!("{n} {t}"))
            .collect();
        assert_eq!(
            names,
            [
                "time REAL",
                "solved BOOLEAN",
                "approximate solution BOOLEAN",
                "solution length REAL",
                "solution clearance REAL",
                "solution segments INTEGER",
                "graph states INTEGER",
                "memory REAL",
                "correct solution BOOLEAN",
            ]
        );
    }

    /// End to end with OMPL's own parser: `cargo test -p xtask -- --ignored ompl_benchmark_statistics`.
    #[test]
    #[ignore = "needs OMPL's ompl_benchmark_statistics (pip install ompl) and python3"]
    fn ompl_benchmark_statistics_reads_the_log_back() {
        use std::process::Command;
        let dir = std::env::temp_dir().join(format!("hgpp-ompl-log-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temporary directory");
        let (log, db) = (dir.join("robustness.log"), dir.join("robustness.db"));
        let planners = [status_planner([0, 1]), status_planner([0, 1])];
        let planners = [
            PlannerBlock {
                name: "hgpp-shortest".to_owned(),
                ..planners[0].clone()
            },
            PlannerBlock {
                name: "hgpp-all".to_owned(),
                ..planners[1].clone()
            },
        ];
        let extras = LogExtras {
            experiment_properties: vec![("obstacles".to_owned(), Value::Integer(4))],
            enums: vec![status_enum()],
            progress: vec![Some(progress(2)), None],
        };
        let text = try_write_log(&experiment(), &planners, &extras).expect("valid input");
        std::fs::write(&log, text).expect("write log");

        let parse = Command::new("ompl_benchmark_statistics")
            .arg(&log)
            .arg("-d")
            .arg(&db)
            .output();
        let parse = parse.expect("ompl_benchmark_statistics on PATH");
        assert!(
            parse.status.success(),
            "{}",
            String::from_utf8_lossy(&parse.stderr)
        );

        let checker = concat!(env!("CARGO_MANIFEST_DIR"), "/ompl_check.py");
        let check = Command::new("python3")
            .args([
                checker,
                &db.to_string_lossy(),
                "--planners",
                "hgpp-shortest",
                "hgpp-all",
            ])
            .args(["--runs", "2", "--experiments", "1"])
            .output()
            .expect("python3 on PATH");
        let report = String::from_utf8_lossy(&check.stdout).into_owned();
        assert!(
            check.status.success(),
            "{report}{}",
            String::from_utf8_lossy(&check.stderr)
        );
        assert_eq!(
            report.matches("solved fraction 0.500").count(),
            2,
            "{report}"
        );

        // The unsolved run's length is NULL, booleans are 0/1, the names
        // with spaces became columns, progress and enum rows are there.
        let query = r#"
import sqlite3, sys
c = sqlite3.connect(sys.argv[1])
print(c.execute("SELECT group_concat(coalesce(solution_length, 'NULL') || '/' || solved || '/' || classes_tried, ' ') FROM runs").fetchone()[0])
print(c.execute("SELECT COUNT(*), SUM(best_cost) FROM progress").fetchone())
print(c.execute("SELECT COUNT(*) FROM enums").fetchone()[0], c.execute("SELECT obstacles, hostname, date FROM experiments").fetchone())
"#;
        let dump = Command::new("python3")
            .args(["-c", query, &db.to_string_lossy()])
            .output()
            .expect("python3");
        let dump = String::from_utf8_lossy(&dump.stdout).into_owned();
        assert_eq!(
            dump,
            "12.5/1/3 NULL/0/7 12.5/1/3 NULL/0/7\n(4, 36.0)\n2 (4, 'lab1', '2023-11-14 22:13:20')\n"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
