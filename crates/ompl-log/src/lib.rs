//! Writes hgpp's benchmark results in OMPL's benchmark-log format, so that
//! OMPL's `ompl_benchmark_statistics` can load them (it turns logs into an
//! SQLite database) and Planner Arena can show them next to OMPL planners.
//! It depends on std and on `thiserror` alone (which derives [`LogError`]'s
//! `Display` and `Error` impls).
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
//! - Counted lines are matched on fixed words: `N runs per planner`, `N
//!   planners` (even for N = 1); the other counts only read the leading
//!   number. The writer always writes `0 experiment properties` and `0 enum
//!   types`, as OMPL does when there are none.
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
//! [`write_log`] writes the log of an [`Experiment`] and its
//! [`PlannerBlock`]s.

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
    /// An integer.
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
                | (Value::Integer(_), PropertyType::Integer)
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
}

impl PropertyType {
    /// The type keyword of the log (and the SQLite column type).
    pub fn keyword(self) -> &'static str {
        match self {
            PropertyType::Real => "REAL",
            PropertyType::Integer => "INTEGER",
            PropertyType::Boolean => "BOOLEAN",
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

/// Why [`write_log`] refused its input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LogError {
    /// There is no planner block (OMPL refuses to save such a log).
    #[error("no planner blocks to write")]
    NoPlanners,
    /// Two planner blocks have the same name.
    #[error("planner name {name:?} appears twice")]
    DuplicatePlanner {
        /// The repeated name.
        name: String,
    },
    /// A text field the parser reads as one line or one token is malformed.
    #[error("{field}: {reason}")]
    InvalidText {
        /// Which field.
        field: String,
        /// What is wrong.
        reason: &'static str,
    },
    /// A property name would not become a valid, free database column.
    #[error("{context}: property name {name:?} {reason}")]
    InvalidName {
        /// Where the name is declared.
        context: String,
        /// The name.
        name: String,
        /// What is wrong.
        reason: &'static str,
    },
    /// A run row does not have one value per property.
    #[error("planner {planner:?}, run {run}: {found} values for {expected} properties")]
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
    #[error(
        "planner {planner:?}, run {run}: value {found:?} does not fit {property:?} of type {expected}"
    )]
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
    #[error(
        "planner {planner:?} has {found} runs but the experiment declares {expected} runs per planner"
    )]
    RunCount {
        /// Planner name.
        planner: String,
        /// `Experiment::run_count`.
        expected: usize,
        /// Number of rows.
        found: usize,
    },
    /// A number that must be finite is not.
    #[error("{field} must be a finite number")]
    NonFinite {
        /// Which field.
        field: String,
    },
}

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

/// Writes the log of `experiment` with `planners`, or says why the input
/// would not be read back faithfully by `ompl_benchmark_statistics`.
///
/// This checks that one-line and one-token fields are well formed, that every
/// property name becomes a valid, free column, that every run row has one
/// value per property and each value fits its column type, that each planner
/// has `experiment.run_count` runs (unless it is 0), and that planner names
/// are unique.
pub fn write_log(experiment: &Experiment, planners: &[PlannerBlock]) -> Result<String, LogError> {
    let mut writer = Writer::new();
    writer.log(experiment, planners)?;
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

/// Columns the parser creates itself in the `runs` table.
const RUNS_COLUMNS: &[&str] = &["id", "experimentid", "plannerid"];

/// The database column the parser makes of a run property name:
/// whitespace-separated words joined by `_`.
fn column_of(name: &str) -> String {
    name.split_whitespace().collect::<Vec<_>>().join("_")
}

/// Why `name` cannot be a run property name, or `None` if it can.
fn name_problem(name: &str) -> Option<&'static str> {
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
    if RUNS_COLUMNS.contains(&lower.as_str()) {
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
    columns: &mut HashMap<String, String>,
) -> Result<(), LogError> {
    let invalid = |name: &str, reason| LogError::InvalidName {
        context: context.to_owned(),
        name: name.to_owned(),
        reason,
    };
    let mut local = HashSet::new();
    for (name, _) in properties {
        if let Some(reason) = name_problem(name) {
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
}

impl Writer {
    fn new() -> Self {
        Writer {
            out: String::new(),
            run_columns: HashMap::new(),
        }
    }

    fn line(&mut self, args: fmt::Arguments<'_>) {
        // Writing to a String cannot fail.
        let _ = self.out.write_fmt(args);
        self.out.push('\n');
    }

    fn log(&mut self, exp: &Experiment, planners: &[PlannerBlock]) -> Result<(), LogError> {
        if planners.is_empty() {
            return Err(LogError::NoPlanners);
        }
        self.header(exp, planners.len())?;
        let mut names = HashSet::new();
        for planner in planners {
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
            self.planner(planner)?;
        }
        Ok(())
    }

    fn header(&mut self, exp: &Experiment, planner_count: usize) -> Result<(), LogError> {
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
        // OMPL always writes this count ("properties" is matched, also for 0).
        self.line(format_args!("0 experiment properties"));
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
        // OMPL always writes this count too.
        self.line(format_args!("0 enum types"));
        // "planners" even for one: the parser matches the last word exactly.
        self.line(format_args!("{planner_count} planners"));
        Ok(())
    }

    fn planner(&mut self, planner: &PlannerBlock) -> Result<(), LogError> {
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
        check_property_names(&context, &planner.properties, &mut self.run_columns)?;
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
        self.line(format_args!("."));
        Ok(())
    }
}

#[cfg(test)]
mod tests;
