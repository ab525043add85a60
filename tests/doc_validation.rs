//! `doc_*`: docs/validation.md checked against the code.
//!
//! Every number of an "ours" column of the document's tables (and of the columns that are
//! ours under another name: the least-squares fits of App. A, the preset's values, the
//! residuals of the trim balance) is read back from the document and compared with the same
//! quantity computed here through the public APIs, so that the document cannot drift from
//! what the code computes. The document is the repository's
//! (`env!("CARGO_MANIFEST_DIR")/docs/validation.md`); a row is found by its first cell, in
//! the table of its section (`### ...` heading) whose header starts with a given cell.
//!
//! A printed number agrees when it is within half a unit of its last printed digit of the
//! computed value, plus 1e-12 relative for floating-point ties (`2.194229` holds to 5e-7,
//! `1.7e-7` to 5e-9, `12` to 0.5). Three printed forms say something else: a bare `0` is an
//! exact zero (|computed| <= 1e-12), `~3e-13` is a round-off-level number (|computed| at
//! most ten times it), and `< 1e-9` (or `≤`) is a bound (|computed| below it).
//!
//! The columns of round-off numbers ([`ROUND_OFF_COLUMNS`]) are checked as a bound only.
//!
//! Also compared where the code computes them: the error column of the Table 3.1 trims, the
//! bounds and percentages printed in parentheses beside an "ours" number, the "thesis" column
//! of the modes of our model (the modes of the thesis's printed tables) and the "num. vs
//! thesis" column there. Not compared: the thesis's numbers and the tolerances (the thesis's
//! and the project's choices), the error columns of the chapter 4 tables (their forms differ
//! row by row), the reconstruction column of the turn table, and the prose.
//!
//! Coverage cannot drop silently: every table of the document must be listed in [`TABLES`],
//! and in a covered table every row must be checked or listed in [`NOT_CHECKED`] with its
//! reason; a listed row that disappears, or a new row that is not checked, fails the test of
//! its section.

use std::collections::BTreeSet;
use std::f64::consts::PI;
use std::sync::OnceLock;

use mav::aero::thesis::{appendix_a, thesis_mav};
use mav::aero::{
    AeroInput, AeroModel, ComponentBuildUp, DuctFlowLaw, OutOfRange, Table1D, fit_least_squares,
};
use mav::dynamics::Aircraft;
use mav::dynamics::environment::{Calm, ConstantDensity};
use mav::linear::aero_derivatives::{TailFactor, derivative_inputs_at_trim};
use mav::linear::models::{LateralOptions, LongitudinalOptions, lateral_model, longitudinal_model};
use mav::linear::nonlinear::{LinearizeOptions, linearize_trim};
use mav::linear::root_locus::{imaginary_axis_crossings, real_axis_break_points, thesis_loop};
use mav::linear::thesis::{self, printed};
use mav::linear::{
    Axes, DynamicMode, LateralDerivatives, LongitudinalDerivatives, ModeKind, Modes, MuConvention,
    StateSpace, TransferFunction, lateral_modes, longitudinal_modes,
};
use mav::trim::{
    Climb, FixedPointOptions, FixedPointReport, LateralConstraint, Level, TrimCondition,
    TrimOptions, TrimPoint, Turn, thesis_fixed_point, trim,
};

const DOC: &str = "docs/validation.md";

/// Every table of the document: (section heading, first header cell). A table that is not
/// here fails `doc_validation_every_table_is_covered`.
const TABLES: &[(&str, &str)] = &[
    ("App. A fits against the printed eqs 3.1-3.12", "eq"),
    ("The reconstructed parameters of the preset", "parameter"),
    ("Trim balance with the preset", "trim (T, alpha, d_HT, d_S)"),
    ("Trim balance with the preset", "quantity"),
    ("Level and climb against Table 3.1", "quantity"),
    ("The thesis's fixed-point iteration (Figure 3.5)", ""),
    ("The turn of eq 3.48 (not reproducible)", "quantity"),
    ("Longitudinal (Table 4.2)", "quantity"),
    ("Lateral-directional (Table 4.3)", "quantity"),
    ("Root locus", "quantity"),
    ("Derivative formulas", "derivative"),
    ("Our model against the thesis tables", "derivative"),
    ("Our model against the thesis tables", "mode"),
];

/// Rows of covered tables that are not regenerated here: ("section heading / first cell",
/// reason). Each must exist in the document (a row that disappears fails).
const NOT_CHECKED: &[(&str, &str)] = &[];

/// Columns of round-off numbers, checked as a bound only: (section heading, column, bound,
/// reason). Every printed and every computed value of the column must be below the bound.
const ROUND_OFF_COLUMNS: &[(&str, &str, f64, &str)] = &[(
    "Our model against the thesis tables",
    "num. vs C + terms",
    1e-8,
    "|num. - (C + terms)| / |num.| is the finite-difference error of the Jacobian: its digits \
     change with any change of rounding in the model (or in the platform's libm), so only its \
     claim is checked, agreement to finite-difference accuracy (the 1e-8 relative of \
     crates/mav-linear/tests/nonlinear.rs)",
)];

// ------------------------------------------------------------------------------------------
// The document: sections, tables, rows.

fn doc() -> &'static str {
    static TEXT: OnceLock<String> = OnceLock::new();
    TEXT.get_or_init(|| {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(DOC);
        std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
    })
}

/// The `### ` headings of the document.
fn headings() -> Vec<&'static str> {
    doc()
        .lines()
        .filter_map(|l| l.strip_prefix("### "))
        .map(str::trim)
        .collect()
}

/// The full heading that is `prefix`, or else starts with it (exactly one must), and the
/// lines under it, up to the next heading.
fn section(prefix: &str) -> (&'static str, Vec<&'static str>) {
    let lines: Vec<&'static str> = doc().lines().collect();
    let heading = |i: usize| lines[i].strip_prefix("### ").map(str::trim);
    let exact: Vec<usize> = (0..lines.len())
        .filter(|&i| heading(i) == Some(prefix))
        .collect();
    let starts: Vec<usize> = if exact.is_empty() {
        (0..lines.len())
            .filter(|&i| heading(i).is_some_and(|h| h.starts_with(prefix)))
            .collect()
    } else {
        exact
    };
    assert_eq!(
        starts.len(),
        1,
        "{DOC}: {} sections headed \"{prefix}...\"",
        starts.len()
    );
    let s = starts[0];
    let end = lines[s + 1..]
        .iter()
        .position(|l| l.starts_with('#'))
        .map_or(lines.len(), |k| s + 1 + k);
    (lines[s][4..].trim(), lines[s + 1..end].to_vec())
}

/// The cells of a table line; `\|` is a literal bar inside a cell.
fn cells(line: &str) -> Vec<String> {
    let line = line.trim().replace("\\|", "\u{1}");
    let inner = line
        .strip_prefix('|')
        .unwrap_or(&line)
        .strip_suffix('|')
        .unwrap_or(&line);
    inner
        .split('|')
        .map(|c| c.trim().replace('\u{1}', "|"))
        .collect()
}

/// A table of the document: its section heading, header and rows (key, cells). The key is
/// the first cell, with ` #n` appended to its n-th occurrence (n >= 2).
struct Table {
    section: &'static str,
    header: Vec<String>,
    rows: Vec<(String, Vec<String>)>,
}

/// The tables of a block of lines: (header, rows).
fn tables_in(lines: &[&str]) -> Vec<(Vec<String>, Vec<Vec<String>>)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        if !lines[i].trim_start().starts_with('|') {
            i += 1;
            continue;
        }
        let mut block = Vec::new();
        while i < lines.len() && lines[i].trim_start().starts_with('|') {
            block.push(lines[i]);
            i += 1;
        }
        assert!(
            block.len() >= 2 && block[1].contains("---"),
            "{DOC}: a table without a separator line: {block:?}"
        );
        let rows = block[2..].iter().map(|l| cells(l)).collect();
        out.push((cells(block[0]), rows));
    }
    out
}

/// The table of the section headed `prefix...` whose first header cell is `first`.
fn table(prefix: &str, first: &str) -> Table {
    let (heading, lines) = section(prefix);
    let mut found: Vec<_> = tables_in(&lines)
        .into_iter()
        .filter(|(h, _)| h[0] == first)
        .collect();
    assert_eq!(
        found.len(),
        1,
        "{DOC}, \"{heading}\": {} tables whose header starts with \"{first}\"",
        found.len()
    );
    let (header, raw) = found.pop().unwrap();
    let mut rows: Vec<(String, Vec<String>)> = Vec::new();
    for r in raw {
        assert_eq!(
            r.len(),
            header.len(),
            "{DOC}, \"{heading}\": row {r:?} has {} cells, the header {}",
            r.len(),
            header.len()
        );
        let n = rows.iter().filter(|(_, c)| c[0] == r[0]).count();
        let key = if n == 0 {
            r[0].clone()
        } else {
            format!("{} #{}", r[0], n + 1)
        };
        rows.push((key, r));
    }
    Table {
        section: heading,
        header,
        rows,
    }
}

// ------------------------------------------------------------------------------------------
// Printed numbers.

/// How a printed number is to be compared (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Form {
    /// To half a unit of the last printed digit.
    Digits,
    /// A bare `0`: exactly zero.
    Zero,
    /// `~x`: round-off level, at most ten times `x`.
    Approx,
    /// `< x` or `≤ x`: a bound on the magnitude.
    Below,
}

/// A number as printed.
#[derive(Debug, Clone, PartialEq)]
struct Num {
    /// The printed text (sign and form included).
    token: String,
    value: f64,
    /// Half a unit of the last printed digit.
    half_unit: f64,
    form: Form,
    /// Followed by `i` (the imaginary part of a complex number).
    imaginary: bool,
}

fn is_sign(c: char) -> bool {
    matches!(c, '-' | '+' | '−' | '±')
}

/// The numbers of a text, in order. A number starts at a digit that does not continue a word
/// (`A.1`, `s^3`, `3rd` hold none); a sign directly before it, or spaced as in `a - 0.07`,
/// is its sign (`±` counts as `+`: the upper member of a pair); `~`, `<` or `≤` before it set
/// its form; an exponent (`1.7e-7`) and an `i` suffix are part of it; units after it are
/// ignored.
fn numbers(text: &str) -> Vec<Num> {
    let c: Vec<char> = text.chars().collect();
    let word = |ch: char| ch.is_alphanumeric() || matches!(ch, '_' | '.' | '^');
    let mut out = Vec::new();
    let mut i = 0;
    while i < c.len() {
        if !c[i].is_ascii_digit() || (i > 0 && word(c[i - 1])) {
            i += 1;
            continue;
        }
        // sign and form, looking back
        let mut negative = false;
        let mut before = i; // index of the first character before the number's own text
        if i >= 1 && is_sign(c[i - 1]) && (i < 2 || !c[i - 2].is_alphanumeric()) {
            negative = matches!(c[i - 1], '-' | '−');
            before = i - 1;
        } else if i >= 2 && c[i - 1] == ' ' && is_sign(c[i - 2]) && (i < 3 || c[i - 3] == ' ') {
            negative = matches!(c[i - 2], '-' | '−');
            before = i - 2;
        }
        let mut k = before;
        while k > 0 && c[k - 1] == ' ' {
            k -= 1;
        }
        let mut form = match k.checked_sub(1).map(|k| c[k]) {
            Some('~') => Form::Approx,
            Some('<' | '≤') => Form::Below,
            _ => Form::Digits,
        };
        // mantissa, exponent, imaginary unit
        let mut j = i;
        while j < c.len() && c[j].is_ascii_digit() {
            j += 1;
        }
        let mut decimals = 0i32;
        if j + 1 < c.len() && c[j] == '.' && c[j + 1].is_ascii_digit() {
            j += 1;
            while j < c.len() && c[j].is_ascii_digit() {
                j += 1;
                decimals += 1;
            }
        }
        let mantissa: String = c[i..j].iter().collect();
        let mut exponent = 0i32;
        if j < c.len() && matches!(c[j], 'e' | 'E') {
            let mut e = j + 1;
            if e < c.len() && matches!(c[e], '-' | '+') {
                e += 1;
            }
            if e < c.len() && c[e].is_ascii_digit() {
                while e < c.len() && c[e].is_ascii_digit() {
                    e += 1;
                }
                let text: String = c[j + 1..e].iter().collect();
                exponent = text.parse().unwrap();
                j = e;
            }
        }
        let mut imaginary = false;
        if j < c.len() && c[j] == 'i' && c.get(j + 1).is_none_or(|&n| !n.is_alphanumeric()) {
            imaginary = true;
            j += 1;
        }
        let magnitude: f64 = mantissa.parse::<f64>().unwrap() * 10f64.powi(exponent);
        if form == Form::Digits && mantissa == "0" && exponent == 0 {
            form = Form::Zero;
        }
        let start = match form {
            Form::Digits | Form::Zero => before,
            _ => k - 1,
        };
        out.push(Num {
            token: c[start..j].iter().collect::<String>().trim().to_owned(),
            value: if negative { -magnitude } else { magnitude },
            half_unit: 0.5 * 10f64.powi(exponent - decimals),
            form,
            imaginary,
        });
        i = j;
    }
    out
}

/// The text without its parenthesised parts.
fn outside_parens(text: &str) -> String {
    let mut depth = 0usize;
    let mut out = String::new();
    for ch in text.chars() {
        match ch {
            '(' => depth += 1,
            ')' => depth = depth.saturating_sub(1),
            _ if depth == 0 => out.push(ch),
            _ => {}
        }
    }
    out
}

/// The parenthesised parts of the text (outermost), joined by `; `.
fn inside_parens(text: &str) -> String {
    let mut depth = 0usize;
    let mut parts = Vec::new();
    let mut cur = String::new();
    for ch in text.chars() {
        match ch {
            '(' => {
                if depth > 0 {
                    cur.push(ch);
                }
                depth += 1;
            }
            ')' if depth > 0 => {
                depth -= 1;
                if depth == 0 {
                    parts.push(std::mem::take(&mut cur));
                } else {
                    cur.push(ch);
                }
            }
            _ if depth > 0 => cur.push(ch),
            _ => {}
        }
    }
    parts.join("; ")
}

/// Whether a computed value agrees with a printed number, and the allowance.
fn agrees(n: &Num, x: f64) -> (bool, f64) {
    match n.form {
        Form::Digits => {
            let tol = n.half_unit + 1e-12 * x.abs();
            ((n.value - x).abs() <= tol, tol)
        }
        Form::Zero => (x.abs() <= 1e-12, 1e-12),
        Form::Approx => (x.abs() <= 10.0 * n.value.abs(), 10.0 * n.value.abs()),
        Form::Below => (x.abs() < n.value, n.value),
    }
}

fn rel_pct(ours: f64, reference: f64) -> f64 {
    100.0 * (ours - reference) / reference
}

// ------------------------------------------------------------------------------------------
// Checking a table.

/// Compares the rows of one table with computed values; collects every disagreement and
/// fails at [`Check::finish`] with all of them.
struct Check {
    table: Table,
    seen: BTreeSet<String>,
    failures: Vec<String>,
    compared: usize,
}

impl Check {
    fn new(prefix: &str, first_header: &str) -> Check {
        Check {
            table: table(prefix, first_header),
            seen: BTreeSet::new(),
            failures: Vec::new(),
            compared: 0,
        }
    }

    fn fail(&mut self, row: &str, msg: String) {
        self.failures.push(format!(
            "{DOC}, \"{}\" / \"{row}\": {msg}",
            self.table.section
        ));
    }

    /// The key of the one row whose first cell starts with `prefix`.
    fn key(&mut self, prefix: &str) -> String {
        let keys: Vec<String> = self
            .table
            .rows
            .iter()
            .map(|(k, _)| k.clone())
            .filter(|k| k.starts_with(prefix))
            .collect();
        if keys.len() == 1 {
            keys[0].clone()
        } else {
            self.fail(prefix, format!("{} rows start with this", keys.len()));
            prefix.to_owned()
        }
    }

    /// The cell of a row in a column (marks the row as checked); `None` (and a failure) if
    /// the row or the column is missing.
    fn cell(&mut self, row: &str, column: &str) -> Option<String> {
        self.seen.insert(row.to_owned());
        let Some(col) = self.table.header.iter().position(|h| h == column) else {
            self.fail(row, format!("no column \"{column}\""));
            return None;
        };
        match self.table.rows.iter().find(|(k, _)| k == row) {
            Some((_, c)) => Some(c[col].clone()),
            None => {
                self.fail(row, "row missing".into());
                None
            }
        }
    }

    /// Printed numbers against computed values, one by one.
    fn compare(&mut self, row: &str, column: &str, text: &str, printed: &[Num], computed: &[f64]) {
        if printed.len() != computed.len() {
            self.fail(
                row,
                format!(
                    "[{column}] \"{text}\" prints {} numbers, the test computes {}: {computed:?}",
                    printed.len(),
                    computed.len()
                ),
            );
            return;
        }
        for (k, (n, &x)) in printed.iter().zip(computed).enumerate() {
            self.compared += 1;
            let (ok, tol) = agrees(n, x);
            if !ok {
                self.fail(
                    row,
                    format!(
                        "[{column}] number {} of \"{text}\": printed {}, computed {x:.9e} \
                         (allowed {tol:.1e})",
                        k + 1,
                        n.token,
                    ),
                );
            }
        }
    }

    /// All the numbers of a cell against computed values.
    fn all(&mut self, row: &str, column: &str, computed: &[f64]) {
        if let Some(text) = self.cell(row, column) {
            self.compare(row, column, &text, &numbers(&text), computed);
        }
    }

    /// The numbers outside the parentheses of a cell.
    fn outside(&mut self, row: &str, column: &str, computed: &[f64]) {
        if let Some(text) = self.cell(row, column) {
            self.compare(
                row,
                column,
                &text,
                &numbers(&outside_parens(&text)),
                computed,
            );
        }
    }

    /// The numbers inside the parentheses of a cell.
    fn inside(&mut self, row: &str, column: &str, computed: &[f64]) {
        if let Some(text) = self.cell(row, column) {
            self.compare(
                row,
                column,
                &text,
                &numbers(&inside_parens(&text)),
                computed,
            );
        }
    }

    /// The numbers of a cell (parsed, for inputs and reference values).
    fn nums(&mut self, row: &str, column: &str) -> Vec<f64> {
        self.cell(row, column)
            .map(|t| numbers(&t).iter().map(|n| n.value).collect())
            .unwrap_or_default()
    }

    /// A column of [`ROUND_OFF_COLUMNS`]: one printed number, it and the computed value
    /// below the column's bound.
    fn round_off(&mut self, row: &str, column: &str, computed: f64) {
        let section = self.table.section;
        let Some(&(_, _, bound, _)) = ROUND_OFF_COLUMNS
            .iter()
            .find(|(s, c, _, _)| section.starts_with(s) && *c == column)
        else {
            self.fail(row, format!("[{column}] is not in ROUND_OFF_COLUMNS"));
            return;
        };
        let Some(text) = self.cell(row, column) else {
            return;
        };
        let n = numbers(&text);
        self.compared += 1;
        if n.len() != 1 || n[0].value.abs() >= bound || computed.abs() >= bound {
            self.fail(
                row,
                format!(
                    "[{column}] \"{text}\": round-off expected, printed and computed \
                     ({computed:.1e}) below {bound:e}"
                ),
            );
        }
    }

    /// A cell that must say `what` (and so hold no number of its own).
    fn says(&mut self, row: &str, column: &str, what: &str) {
        if let Some(text) = self.cell(row, column)
            && text != what
        {
            self.fail(row, format!("[{column}] \"{text}\", expected \"{what}\""));
        }
    }

    /// A cell without numbers.
    fn no_numbers(&mut self, row: &str, column: &str) {
        if let Some(text) = self.cell(row, column)
            && !numbers(&text).is_empty()
        {
            self.fail(
                row,
                format!("[{column}] \"{text}\" has numbers the test does not check"),
            );
        }
    }

    /// Fails with every disagreement, an unchecked row that is not in [`NOT_CHECKED`], or a
    /// listed row that is gone.
    fn finish(self) {
        self.finish_with(NOT_CHECKED);
    }

    /// [`Check::finish`] with another list of rows not checked.
    fn finish_with(mut self, not_checked: &[(&str, &str)]) {
        let heading = self.table.section;
        let listed: Vec<(&str, &str)> = not_checked
            .iter()
            .filter_map(|(k, why)| {
                k.strip_prefix(heading)
                    .and_then(|r| r.strip_prefix(" / "))
                    .map(|r| (r, *why))
            })
            .collect();
        let keys: Vec<String> = self.table.rows.iter().map(|(k, _)| k.clone()).collect();
        for k in &keys {
            let is_listed = listed.iter().any(|(r, _)| r == k);
            if !self.seen.contains(k) && !is_listed {
                self.fail(k, "row not checked and not in NOT_CHECKED".into());
            }
            if self.seen.contains(k) && is_listed {
                self.fail(k, "row checked but listed in NOT_CHECKED".into());
            }
        }
        // a listed row must exist in one of the section's tables
        let (_, lines) = section(heading);
        let all: Vec<String> = tables_in(&lines)
            .into_iter()
            .flat_map(|(_, rows)| rows.into_iter().map(|r| r[0].clone()))
            .collect();
        for (r, why) in listed {
            let base = r.split(" #").next().unwrap_or(r);
            if !all.iter().any(|k| k == base) {
                self.fail(
                    r,
                    format!("listed in NOT_CHECKED ({why}) but not in the document"),
                );
            }
        }
        if self.compared == 0 {
            self.fail("-", "no number compared".into());
        }
        println!(
            "{DOC}, \"{heading}\" ({} | ...): {} numbers compared in {} rows, {} rows listed \
             as not checked",
            self.table.header[0],
            self.compared,
            self.seen.len(),
            keys.len().saturating_sub(self.seen.len())
        );
        assert!(
            self.failures.is_empty(),
            "{} disagreement(s) between the document and the code:\n{}",
            self.failures.len(),
            self.failures.join("\n")
        );
    }
}

// ------------------------------------------------------------------------------------------
// The models.

type Craft = Aircraft<ComponentBuildUp, Calm, ConstantDensity>;

const V: f64 = 15.0; // thesis ch.3 sec.2.1
const RHO: f64 = 1.225; // thesis ch.3 sec.2.1
const G: f64 = 9.81; // thesis ch.3 sec.2.1

fn aircraft() -> Craft {
    let v = thesis_mav();
    Aircraft::new(v.aero, v.mass, Calm, ConstantDensity::SEA_LEVEL)
}

fn trimmed(ac: &Craft, c: &TrimCondition, o: &TrimOptions) -> TrimPoint {
    trim(ac, c, o).expect("trim converges")
}

fn mode(m: &Modes, k: ModeKind) -> &DynamicMode {
    m.get(k).expect("mode present")
}

fn lon(altitude: bool) -> StateSpace {
    longitudinal_model(
        &thesis::table_4_2(MuConvention::AsPrinted),
        &thesis::reference_condition(),
        LongitudinalOptions { altitude },
    )
    .unwrap()
}

fn lat() -> StateSpace {
    lateral_model(
        &thesis::table_4_3(),
        &thesis::reference_condition(),
        LateralOptions::default(),
    )
    .unwrap()
}

/// The real zeros of a transfer function, ascending.
fn real_zeros(tf: &TransferFunction) -> Vec<f64> {
    let mut z: Vec<f64> = tf
        .zeros()
        .iter()
        .filter(|z| z.im == 0.0)
        .map(|z| z.re)
        .collect();
    z.sort_by(f64::total_cmp);
    z
}

/// The upper member of the complex zero pair: [re, im].
fn zero_pair(tf: &TransferFunction) -> [f64; 2] {
    let z = tf
        .zeros()
        .iter()
        .find(|z| z.im > 0.0)
        .expect("a complex zero pair");
    [z.re, z.im]
}

/// Aero input at V, RHO for (T, alpha, delta_HT, delta_S).
fn aero_input(t: f64, alpha: f64, dht: f64, ds: f64) -> AeroInput {
    let mut i = AeroInput::default();
    i.air.airspeed_mps = V;
    i.air.alpha_rad = alpha;
    i.air.density_kgpm3 = RHO;
    i.surfaces.delta_ht_rad = dht;
    i.surfaces.delta_s_rad = ds;
    i.thrust_n = t;
    i
}

// ------------------------------------------------------------------------------------------
// The number parser itself.

#[test]
fn doc_validation_number_parser() {
    let v = |t: &str| numbers(t).iter().map(|n| n.value).collect::<Vec<_>>();
    assert_eq!(v("-0.052021"), [-0.052021]);
    assert_eq!(v("2.19422 N"), [2.19422]);
    assert_eq!(v("1.7e-7"), [1.7e-7]);
    assert_eq!(v("-4.064846 ± 9.954060i"), [-4.064846, 9.954060]);
    assert_eq!(
        v("-1127.356; -3.4925 ± 1.6499i"),
        [-1127.356, -3.4925, 1.6499]
    );
    assert_eq!(
        v("2.342182 a² - 0.078730 a + 0.033998"),
        [2.342182, -0.078730, 0.033998]
    );
    assert_eq!(
        v("-0.038378 vs +0.038379 N m (1.7e-7 qSb)"),
        [-0.038378, 0.038379, 1.7e-7]
    );
    assert_eq!(v("6.54107 (at s = ±12.4786i)"), [6.54107, 12.4786]);
    assert_eq!(v("A.1's C_m row, s^3, X_q,b 0.00964"), [0.00964]);
    assert_eq!(v("12-20 m/s"), [12.0, 20.0]);
    let n = numbers("1.7e-7");
    assert!((n[0].half_unit - 0.5e-8).abs() < 1e-22);
    let n = numbers("2.194229, 12, 0, ~3e-13, < 1e-9, 9.9i");
    assert_eq!(
        n.iter().map(|n| n.form).collect::<Vec<_>>(),
        [
            Form::Digits,
            Form::Digits,
            Form::Zero,
            Form::Approx,
            Form::Below,
            Form::Digits
        ]
    );
    assert!((n[0].half_unit - 5e-7).abs() < 1e-18 && n[1].half_unit == 0.5);
    assert!(n[5].imaginary && !n[0].imaginary);
    assert_eq!(outside_parens("0.251390 d ({d}, A.3)").trim(), "0.251390 d");
    assert_eq!(inside_parens("2.27496 N (-5.0 %)"), "-5.0 %");
    assert_eq!(
        cells("| a | 12 to \\|dT\\| < 1 | b |"),
        ["a", "12 to |dT| < 1", "b"]
    );
    // the comparison: half a unit of the last digit
    assert!(agrees(&numbers("2.194229")[0], 2.19422949).0);
    assert!(!agrees(&numbers("2.194229")[0], 2.19422951).0);
    assert!(agrees(&numbers("0")[0], 0.0).0 && !agrees(&numbers("0")[0], 1e-9).0);
}

/// The checks can fail: a changed digit, an unchecked row, a listed row that is gone or is
/// checked (on the root-locus table, its printed numbers compared with themselves).
#[test]
fn doc_validation_checks_can_fail() {
    use std::panic::{AssertUnwindSafe, catch_unwind};
    let col = "ours (exact)";
    let section = table("Root locus", "quantity").section;
    // check the rows (all, or all but the last), one number off by `shift` half-units
    let run = |all_rows: bool, shift: f64, not_checked: &[(&str, &str)]| {
        let mut c = Check::new("Root locus", "quantity");
        let keys: Vec<String> = c.table.rows.iter().map(|(k, _)| k.clone()).collect();
        let n = if all_rows { keys.len() } else { keys.len() - 1 };
        for (i, k) in keys[..n].iter().enumerate() {
            let text = c.cell(k, col).unwrap();
            let mut x: Vec<f64> = numbers(&text).iter().map(|n| n.value).collect();
            if i == 0 {
                x[0] += shift * numbers(&text)[0].half_unit;
            }
            c.all(k, col, &x);
        }
        catch_unwind(AssertUnwindSafe(|| c.finish_with(not_checked))).is_ok()
    };
    let last = table("Root locus", "quantity")
        .rows
        .last()
        .unwrap()
        .0
        .clone();
    let last_listed = format!("{section} / {last}");
    let gone = format!("{section} / no such row");
    assert!(
        run(true, 0.0, &[]),
        "the printed numbers agree with themselves"
    );
    assert!(run(true, 0.9, &[]), "within half a unit");
    assert!(!run(true, 1.1, &[]), "half a unit off fails");
    assert!(!run(false, 0.0, &[]), "an unchecked row fails");
    assert!(
        run(false, 0.0, &[(&last_listed, "listed")]),
        "a listed row is fine"
    );
    assert!(
        !run(true, 0.0, &[(&last_listed, "listed")]),
        "listed and checked fails"
    );
    assert!(
        !run(true, 0.0, &[(&gone, "gone")]),
        "a listed row that is gone fails"
    );
}

/// Every table of the document is one this file covers.
#[test]
fn doc_validation_every_table_is_covered() {
    let mut found = Vec::new();
    for h in headings() {
        let (heading, lines) = section(h);
        for (header, _) in tables_in(&lines) {
            found.push((heading, header[0].clone()));
        }
    }
    for (h, first) in &found {
        assert!(
            TABLES.iter().any(|(p, f)| h.starts_with(p) && f == first),
            "{DOC}: the table \"{first} | ...\" of \"{h}\" is not covered by {}",
            file!()
        );
    }
    for (p, f) in TABLES {
        assert!(
            found
                .iter()
                .any(|(h, first)| h.starts_with(p) && first == f),
            "{DOC}: no table \"{f} | ...\" in a section \"{p}...\" any more"
        );
    }
}

// ------------------------------------------------------------------------------------------
// Aerodynamics.

#[test]
fn doc_validation_aero_fits() {
    let a = appendix_a(OutOfRange::Extrapolate).unwrap();
    let fit = |t: &Table1D, p: &[i32]| fit_least_squares(t.x(), t.y(), p).unwrap();
    let mut c = Check::new("App. A fits", "eq");
    let col = "LS over App. A (basis)";
    let f = fit(&a.wb_lift, &[0, 1]);
    c.outside("3.1 C_L,WB", col, &[f[1], f[0]]);
    let f = fit(&a.wb_drag, &[0, 1, 2]);
    c.outside("3.2 C_D,WB", col, &[f[2], f[1], f[0]]);
    // "A.1's C_m row as extracted: -0.006924 a - 0.000415"
    let f = fit(&a.wb_pitch_as_extracted, &[0, 1]);
    if let Some(text) = c.cell("3.3 C_m,WB", col) {
        let fitted = text.split_once(':').map_or("", |(_, r)| r);
        c.compare("3.3 C_m,WB", col, &text, &numbers(fitted), &[f[1], f[0]]);
    }
    c.outside("3.4 C_L,HT", col, &fit(&a.tail_lift, &[1]));
    let f = fit(&a.tail_drag, &[0, 2]);
    c.outside("3.5 C_D,HT", col, &[f[1], f[0]]);
    c.outside("3.6 C_m,HT", col, &fit(&a.tail_pitch, &[1]));
    c.no_numbers("3.7 VT", col);
    let f = fit(&a.stator_drag, &[0, 2]);
    c.outside("3.8 C_D,S", col, &[f[1], f[0]]);
    c.outside("3.9 C_y", col, &fit(&a.wb_side, &[1]));
    c.outside("3.10 C_l", col, &fit(&a.wb_roll, &[1]));
    c.outside("3.11 C_n, linear", col, &fit(&a.wb_yaw, &[1]));
    let f = fit(&a.wb_yaw, &[1, 3]);
    c.outside("3.11 C_n, cubic", col, &[f[1], f[0]]);
    c.outside("3.12 C_l,S", col, &fit(&a.stator_roll, &[1]));
    c.finish();
}

#[test]
fn doc_validation_reconstructed_parameters() {
    let v = thesis_mav();
    let spec = v.aero.spec();
    let i = v.mass.inertia();
    let mut c = Check::new("The reconstructed parameters of the preset", "parameter");
    let col = "preset";
    c.all("mass m", col, &[v.mass.mass_kg()]);
    c.all("I_xx", col, &[i.ixx()]);
    c.all("I_yy", col, &[i.iyy()]);
    c.all("I_zz", col, &[i.izz()]);
    c.all("I_xz", col, &[i.ixz()]);
    c.all("l_HT (c.g. to HT)", col, &[spec.horizontal_tail.arm_m]);
    c.all("l_VT (c.g. to VT)", col, &[spec.vertical_tail.arm_m]);
    let k = c.key("J = ");
    c.all(&k, col, &[spec.wing_body.strip_integral_m4]);
    // "π (0.1 m)² = 0.031416 m²": the radius and the area
    let area = spec.geometry.duct_exit_area_m2;
    c.all("duct exit area A", col, &[(area / PI).sqrt(), area]);
    c.no_numbers("exit-velocity law", col);
    if !matches!(spec.duct_law, DuctFlowLaw::CosAlphaPlusInduced) {
        c.fail(
            "exit-velocity law",
            format!("the preset's law is {:?}", spec.duct_law),
        );
    }
    c.all(
        "k_Q (motor torque / thrust)",
        col,
        &[spec.motor.torque_per_thrust_m],
    );
    c.all("rate floor", col, &[spec.rate_min_airspeed_mps]);
    c.finish();
}

#[test]
fn doc_validation_trim_balance() {
    let veh = thesis_mav();
    let qbar = 0.5 * RHO * V * V;
    let g = veh.aero.geometry();
    let (qs, qsb) = (qbar * g.wing_area_m2, qbar * g.wing_area_m2 * g.span_m);
    let m = veh.mass.mass_kg();

    // the residual table; the trim inputs are read from the first cell
    let mut c = Check::new("Trim balance with the preset", "trim (T, alpha, d_HT, d_S)");
    let mut inputs = Vec::new();
    for (prefix, gamma) in [("level (", 0.0), ("climb 1 m/s", (1.0f64 / 15.0).asin())] {
        let key = c.key(prefix);
        let Some(first) = c.cell(&key, "trim (T, alpha, d_HT, d_S)") else {
            continue;
        };
        // the last parenthesised group: (T, alpha, d_HT, d_S)
        let group = first.rsplit_once('(').map_or("", |(_, g)| g);
        let x: Vec<f64> = numbers(group).iter().map(|n| n.value).collect();
        if x.len() != 4 {
            c.fail(&key, format!("trim inputs {x:?}"));
            continue;
        }
        let (t, alpha, dht, ds) = (x[0], x[1], x[2], x[3]);
        let out = veh.aero.evaluate(&aero_input(t, alpha, dht, ds)).unwrap();
        let theta = alpha + gamma;
        let (f, mo) = (out.wrench.force_n, out.wrench.moment_nm);
        let rx = (t + f.x() - m * G * theta.sin()) / qs;
        let rz = (f.z() + m * G * theta.cos()) / qs;
        c.all(&key, "X / qS", &[rx]);
        c.all(&key, "Z / qS", &[rz]);
        c.all(&key, "L / qSb", &[mo.x() / qsb]);
        c.all(&key, "M / qSb", &[mo.y() / qsb]);
        inputs.push(x);
    }
    c.finish();

    let mut c = Check::new("Trim balance with the preset", "quantity");
    assert_eq!(inputs.len(), 2, "the level and climb inputs");
    for (row, x) in [
        ("stator roll vs motor torque, level", &inputs[0]),
        ("same, climb", &inputs[1]),
    ] {
        let b = veh
            .aero
            .breakdown(&aero_input(x[0], x[1], x[2], x[3]))
            .unwrap();
        let (s, mo) = (b.stators.moment_nm.x(), b.motor.moment_nm.x());
        c.all(row, "ours", &[s, mo, (s + mo) / qsb]);
    }
    for (row, x) in [
        ("duct factor n, level", &inputs[0]),
        ("duct factor n, climb", &inputs[1]),
    ] {
        let n = veh.aero.duct_flow(V, x[1], RHO, x[0]).n().unwrap();
        c.all(row, "ours", &[n]);
    }
    let row = c.key("qbar, qbar S, qbar S b");
    let q = veh
        .aero
        .duct_flow(V, 0.0, RHO, 0.0)
        .freestream_dynamic_pressure_pa;
    c.says(&row, "ours", "the same");
    c.all(
        &row,
        "reference",
        &[q, q * g.wing_area_m2, q * g.wing_area_m2 * g.span_m],
    );
    let row = c.key("mg / (qbar S)");
    c.all(&row, "ours", &[m * G / qs]);
    c.finish();
}

// ------------------------------------------------------------------------------------------
// Trim.

#[test]
fn doc_validation_trims() {
    let ac = aircraft();
    let o = TrimOptions::default();
    let level = trimmed(
        &ac,
        &TrimCondition::level(Level {
            airspeed_mps: V,
            altitude_m: 100.0,
        }),
        &o,
    );
    let climb = trimmed(
        &ac,
        &TrimCondition::climb(Climb {
            airspeed_mps: V,
            altitude_m: 100.0,
            climb_rate_mps: 1.0,
        }),
        &o,
    );
    let mut c = Check::new("Level and climb against Table 3.1", "quantity");
    let rows: [(&str, &[f64]); 9] = [
        ("level T", &[level.controls.thrust_n]),
        ("level alpha = theta", &[level.alpha_rad, level.pitch_rad]),
        ("level delta_HT", &[level.controls.surfaces.delta_ht_rad]),
        ("level delta_S", &[level.controls.surfaces.delta_s_rad]),
        ("climb 1 m/s T", &[climb.controls.thrust_n]),
        ("climb alpha", &[climb.alpha_rad]),
        ("climb theta", &[climb.pitch_rad]),
        ("climb delta_HT", &[climb.controls.surfaces.delta_ht_rad]),
        ("climb delta_S", &[climb.controls.surfaces.delta_s_rad]),
    ];
    for (row, values) in rows {
        // one printed number, equal to each computed value ("alpha = theta")
        for &x in values {
            c.all(row, "ours", &[x]);
        }
        let thesis = c.nums(row, "thesis (Table 3.1, eqs 3.38-3.40)");
        if let Some(&t) = thesis.first() {
            c.all(row, "error", &[(values[0] - t).abs()]);
        }
    }
    let row = "climb flight path";
    let fp = climb.state.flight_path_rad();
    c.says(row, "ours", "the same");
    if let Some(text) = c.cell(row, "thesis (Table 3.1, eqs 3.38-3.40)") {
        let value = text.split_once('=').map_or("", |(_, r)| r);
        c.compare(row, "thesis", &text, &numbers(value), &[fp]);
    }
    c.all(row, "error", &[fp - (1.0f64 / 15.0).asin()]);
    c.finish();
}

/// The contraction of the fixed-point iteration: the median ratio of successive thrust
/// changes (the ratios settle at the slope of the map at the fixed point).
fn contraction(r: &FixedPointReport) -> f64 {
    let h = &r.history_n;
    let d: Vec<f64> = h.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    let mut ratios: Vec<f64> = d.windows(2).map(|w| w[1] / w[0]).collect();
    ratios.sort_by(f64::total_cmp);
    ratios[ratios.len() / 2]
}

#[test]
fn doc_validation_fixed_point() {
    let run = |start: f64, tol: f64, ds: f64| {
        thesis_fixed_point(&FixedPointOptions {
            initial_thrust_n: start,
            tolerance_n: tol,
            delta_s_rad: ds,
            ..Default::default()
        })
        .unwrap()
    };
    let printed_ds = FixedPointOptions::default().delta_s_rad;
    let mut c = Check::new("The thesis's fixed-point iteration (Figure 3.5)", "");
    // "12 to |dT| < 1e-8 N (7 to 1e-4 N); contraction about 0.16 per iteration"
    let row = "iterations from 5 N and from 1 N";
    if let Some(text) = c.cell(row, "ours") {
        let n = numbers(&text);
        if n.len() == 5 {
            for start in [5.0, 1.0] {
                let fine = run(start, n[1].value, printed_ds);
                let coarse = run(start, n[3].value, printed_ds);
                let h = &fine.history_n;
                let last = (h[h.len() - 1] - h[h.len() - 2]).abs();
                let computed = [
                    fine.iterations as f64,
                    last,
                    coarse.iterations as f64,
                    n[3].value,
                    contraction(&fine),
                ];
                c.compare(row, "ours", &text, &n, &computed);
            }
        } else {
            c.fail(row, format!("\"{text}\": expected 5 numbers"));
        }
    }
    let t_thesis = 2.1941; // eq 3.38
    // "2.19152 N (-0.12 %; held to 0.2 %)"
    let row = c.key("T with d_S = ");
    let ds = c.nums(&row, "").first().copied().unwrap_or(f64::NAN);
    let r = run(5.0, 1e-8, ds);
    c.outside(&row, "ours", &[r.thrust_n]);
    if let Some(text) = c.cell(&row, "ours") {
        let n = numbers(&inside_parens(&text));
        let pct = rel_pct(r.thrust_n, t_thesis);
        c.compare(&row, "ours", &text, &n[..1.min(n.len())], &[pct]);
        if n.len() != 2 || pct.abs() >= n[1].value {
            c.fail(&row, format!("\"{text}\": {pct} % is not within the bound"));
        }
    }
    // "2.19365 N (within 5e-4 N of 2.1941)"
    let row = c.key("T with Table 3.1's d_S = ");
    let ds = c.nums(&row, "").last().copied().unwrap_or(f64::NAN);
    let r = run(5.0, 1e-8, ds);
    c.outside(&row, "ours", &[r.thrust_n]);
    if let Some(text) = c.cell(&row, "ours") {
        let n = numbers(&inside_parens(&text));
        if n.len() != 2 || (r.thrust_n - n[1].value).abs() >= n[0].value {
            c.fail(
                &row,
                format!("\"{text}\": T = {} is not within the bound", r.thrust_n),
            );
        }
    }
    // "0.16766, -0.05203 (2e-4)" against "0.1677, -0.052"
    let row = "alpha, delta_HT";
    let r = run(5.0, 1e-8, printed_ds);
    c.outside(row, "ours", &[r.alpha_rad, r.delta_ht_rad]);
    let thesis = c.nums(row, "thesis");
    if let Some(text) = c.cell(row, "ours") {
        let n = numbers(&inside_parens(&text));
        let errs = [r.alpha_rad - thesis[0], r.delta_ht_rad - thesis[1]];
        if n.len() != 1 || errs.iter().any(|e| e.abs() >= n[0].value) {
            c.fail(
                row,
                format!("\"{text}\": errors {errs:?} not within the bound"),
            );
        }
    }
    c.finish();
}

#[test]
fn doc_validation_turn() {
    let ac = aircraft();
    let cond = TrimCondition::turn(Turn {
        airspeed_mps: V,
        altitude_m: 100.0,
        turn_rate_radps: 0.2,
    });
    let free = trimmed(&ac, &cond, &TrimOptions::default());
    let banked = trimmed(
        &ac,
        &cond,
        &TrimOptions {
            lateral: LateralConstraint::Bank(0.3),
            ..Default::default()
        },
    );
    let values = |p: &TrimPoint| {
        let s = p.controls.surfaces;
        [
            ("T", p.controls.thrust_n),
            ("alpha", p.alpha_rad),
            ("beta", p.beta_rad),
            ("delta_HT", s.delta_ht_rad),
            ("delta_VT", s.delta_vt_rad),
            ("delta_S", s.delta_s_rad),
            ("bank", p.bank_rad),
            ("theta", p.pitch_rad),
        ]
    };
    let mut c = Check::new("The turn of eq 3.48", "quantity");
    for (p, col) in [
        (&free, "ours, beta = 0 (default)"),
        (&banked, "ours, bank 0.3 given"),
    ] {
        for (row, x) in values(p) {
            c.outside(row, col, &[x]);
            // "(-5.0 %)": against the thesis's eq 3.48 value
            let Some(text) = c.cell(row, col) else {
                continue;
            };
            if inside_parens(&text).contains('%') {
                let t = numbers(&outside_parens(&c.cell(row, "thesis eq 3.48").unwrap()));
                c.inside(row, col, &[rel_pct(x, t[0].value)]);
            } else {
                c.inside(row, col, &[]);
            }
        }
    }
    c.finish();
}

// ------------------------------------------------------------------------------------------
// Linear analysis from the printed derivatives.

#[test]
fn doc_validation_linear_longitudinal() {
    let sys = lon(false);
    let m = longitudinal_modes(&sys).unwrap();
    let (sp, ph) = (mode(&m, ModeKind::ShortPeriod), mode(&m, ModeKind::Phugoid));
    let u = sys.transfer_function_by_label("delta_ht", "u").unwrap();
    let w = sys.transfer_function_by_label("delta_ht", "w").unwrap();
    let th = sys.transfer_function_by_label("delta_ht", "theta").unwrap();
    let h = lon(true)
        .transfer_function_by_label("delta_ht", "h")
        .unwrap();
    let mut c = Check::new("Longitudinal (Table 4.2)", "quantity");
    c.all(
        "short period, eq 4.42",
        "ours",
        &[sp.eigenvalue.re, sp.eigenvalue.im],
    );
    c.all(
        "phugoid, eq 4.42",
        "ours",
        &[ph.eigenvalue.re, ph.eigenvalue.im],
    );
    c.all("zeta_sp, eq 4.44", "ours", &[sp.damping_ratio()]);
    c.all("omega_n,sp", "ours", &[sp.natural_frequency()]);
    c.all("zeta_ph", "ours", &[ph.damping_ratio()]);
    c.all("omega_n,ph", "ours", &[ph.natural_frequency()]);
    c.all("omega_d,sp (Table 4.4)", "ours", &[sp.damped_frequency()]);
    for (name, tf, eq) in [("u", &u, "4.45"), ("w", &w, "4.46")] {
        c.all(&format!("{name}/dHT gain, eq {eq}"), "ours", &[tf.gain()]);
        let [re, im] = zero_pair(tf);
        c.all(
            &format!("{name}/dHT zeros"),
            "ours",
            &[real_zeros(tf)[0], re, im],
        );
    }
    c.all("theta/dHT gain, eq 4.47", "ours", &[th.gain()]);
    c.all("theta/dHT zeros", "ours", &real_zeros(&th));
    c.all("h/dHT numerator, eq 4.62", "ours", &h.numerator());
    c.all("h/dHT denominator", "ours", &h.denominator());
    c.all("theta/dHT, eq 4.56 numerator", "ours", &th.numerator());
    c.all("theta/dHT, eq 4.56 denominator", "ours", &th.denominator());
    // corrected M_u: "same to 4 figures" as the thesis column
    let row = "with corrected M_u = +1.1492 (I1)";
    let mc = longitudinal_modes(
        &longitudinal_model(
            &thesis::table_4_2(MuConvention::Corrected),
            &thesis::reference_condition(),
            LongitudinalOptions::default(),
        )
        .unwrap(),
    )
    .unwrap();
    let (spc, phc) = (
        mode(&mc, ModeKind::ShortPeriod).eigenvalue,
        mode(&mc, ModeKind::Phugoid).eigenvalue,
    );
    c.says(row, "ours", "same to 4 figures");
    c.all(row, "thesis", &[spc.re, spc.im, phc.re, phc.im]);
    c.finish();
}

#[test]
fn doc_validation_linear_lateral() {
    let sys = lat();
    let m = lateral_modes(&sys).unwrap();
    let dr = mode(&m, ModeKind::DutchRoll);
    let (roll, spiral) = (mode(&m, ModeKind::Roll), mode(&m, ModeKind::Spiral));
    let b = sys
        .transfer_function_by_label("delta_vt", "beta")
        .unwrap()
        .cancel(1e-8);
    let p = sys
        .transfer_function_by_label("delta_vt", "psi")
        .unwrap()
        .cancel(1e-8);
    let f = sys
        .transfer_function_by_label("delta_s", "phi")
        .unwrap()
        .cancel(1e-8);
    let mut c = Check::new("Lateral-directional (Table 4.3)", "quantity");
    c.all(
        "Dutch roll, eq 4.48",
        "ours",
        &[dr.eigenvalue.re, dr.eigenvalue.im],
    );
    c.all("roll", "ours", &[roll.eigenvalue.re]);
    c.all("spiral", "ours", &[spiral.eigenvalue.re]);
    c.all(
        "heading",
        "ours",
        &[mode(&m, ModeKind::Heading).eigenvalue.norm()],
    );
    c.all("zeta_dr, eq 4.52", "ours", &[dr.damping_ratio()]);
    c.all("omega_n,dr", "ours", &[dr.natural_frequency()]);
    c.all("T_s (= -1/s)", "ours", &[spiral.time_constant()]);
    c.all("T_r", "ours", &[roll.time_constant()]);
    c.all("beta/dVT gain, eq 4.53", "ours", &[b.gain()]);
    c.all("beta/dVT zeros", "ours", &real_zeros(&b));
    c.all("psi/dVT gain, eq 4.54", "ours", &[p.gain()]);
    c.all("psi/dVT zeros", "ours", &real_zeros(&p));
    c.all("phi/dS gain, eq 4.55", "ours", &[f.gain()]);
    c.all("phi/dS zeros", "ours", &zero_pair(&f));
    c.finish();
}

#[test]
fn doc_validation_root_locus() {
    let g456 =
        TransferFunction::from_coefficients(&printed::EQ_4_56_NUM, &printed::EQ_4_56_DEN).unwrap();
    let g462 =
        TransferFunction::from_coefficients(&printed::EQ_4_62_NUM, &printed::EQ_4_62_DEN).unwrap();
    let g42 = lon(false)
        .transfer_function_by_label("delta_ht", "theta")
        .unwrap();
    let (l456, l42, l462) = (thesis_loop(&g456), thesis_loop(&g42), thesis_loop(&g462));
    let cross = |l: &TransferFunction| imaginary_axis_crossings(l).unwrap()[0];
    let brk = |l: &TransferFunction| real_axis_break_points(l).unwrap()[0];
    let col = "ours (exact)";
    let mut c = Check::new("Root locus", "quantity");
    let row = c.key("pitch loop (TF 4.56): short period enters the RHP");
    let x = cross(&l456);
    c.all(&row, col, &[x.gain, x.s.im]);
    c.all("same, from Table 4.2", col, &[cross(&l42).gain]);
    let row = c.key("pitch loop: phugoid meets the real axis");
    let x = brk(&l456);
    c.all(&row, col, &[x.gain, x.s.re]);
    c.all("same, from Table 4.2 #2", col, &[brk(&l42).gain]);
    let row = c.key("altitude loop (TF 4.62)");
    let x = cross(&l462);
    c.all(&row, col, &[x.gain, x.s.im]);
    c.finish();
}

#[test]
fn doc_validation_derivative_formulas() {
    let inp = thesis::derivative_inputs_printed();
    let s = inp.longitudinal().unwrap();
    let d = *s.get();
    let b = *s
        .to_body(thesis::ALPHA_E_RAD, MuConvention::AsPrinted)
        .unwrap()
        .get();
    let bc = *s
        .to_body(thesis::ALPHA_E_RAD, MuConvention::Corrected)
        .unwrap()
        .get();
    let l = *inp.lateral().unwrap().get();
    let r = *thesis::c1_1()
        .to_body(thesis::ALPHA_E_RAD, MuConvention::AsPrinted)
        .unwrap()
        .get();
    let mut c = Check::new("Derivative formulas", "derivative");
    let rows: [(&str, Vec<f64>); 13] = [
        (
            "C1.1 X_u, Z_u, X_w, Z_w, M_w",
            vec![d.x_u, d.z_u, d.x_w, d.z_w, d.m_w],
        ),
        ("C1.1 X_q, Z_q, M_q", vec![d.x_q, d.z_q, d.m_q]),
        ("C1.1 X_d, Z_d", vec![d.x_delta_ht, d.z_delta_ht]),
        ("C1.1 M_d", vec![d.m_delta_ht]),
        (
            "Table 4.2 X_u, X_w, X_q, X_d",
            vec![b.x_u, b.x_w, b.x_q, b.x_delta_ht],
        ),
        (
            "Table 4.2 Z_u, Z_w, Z_q, Z_d",
            vec![b.z_u, b.z_w, b.z_q, b.z_delta_ht],
        ),
        ("Table 4.2 M_u as printed / corrected", vec![b.m_u, bc.m_u]),
        ("Table 4.2 M_w, M_q", vec![b.m_w, b.m_q]),
        ("Table 4.3 Y_beta, Y_dVT", vec![l.y_beta, l.y_delta_vt]),
        ("Table 4.3 L_dS", vec![l.l_delta_s]),
        (
            "Table 4.3 Y_r, L_b, L_p, L_r",
            vec![l.y_r, l.l_beta, l.l_p, l.l_r],
        ),
        (
            "Table 4.3 N_b, N_p, N_r, N_dVT",
            vec![l.n_beta, l.n_p, l.n_r, l.n_delta_vt],
        ),
        // "X_q,b 0.00964, X_d,b 0.56213, ..."
        (
            "Table 4.2 from the printed C1.1 by the exact rotation",
            vec![r.x_q, r.x_delta_ht],
        ),
    ];
    for (row, values) in rows {
        c.all(row, "ours", &values);
    }
    c.finish();
}

// ------------------------------------------------------------------------------------------
// Our model against the thesis tables.

/// Derivatives by name: longitudinal in stability axes, lateral in body axes.
struct Set(Vec<(&'static str, f64)>);

impl Set {
    fn new(lon: &LongitudinalDerivatives, lat: &LateralDerivatives) -> Set {
        Set(lon.named().into_iter().chain(lat.named()).collect())
    }
    fn get(&self, name: &str) -> f64 {
        self.0
            .iter()
            .find(|(n, _)| *n == name)
            .unwrap_or_else(|| panic!("no derivative {name}"))
            .1
    }
}

/// The formulas with the terms they neglect (1-3 of docs/validation.md), as in
/// `crates/mav-linear/tests/nonlinear.rs`.
fn with_named_terms(
    ac: &Craft,
    p: &TrimPoint,
    lon: &LongitudinalDerivatives,
    lat: &LateralDerivatives,
) -> (LongitudinalDerivatives, LateralDerivatives) {
    let di = derivative_inputs_at_trim(ac, p, TailFactor::Consistent).unwrap();
    let alpha = p.alpha_rad;
    let spec = ac.aero().spec();
    let out = ac.outputs(0.0, &p.state, &p.controls).unwrap();
    let (v, rho) = (out.air.airspeed_mps, out.density_kgpm3);
    let duct = ac.aero().duct_flow(v, alpha, rho, p.controls.thrust_n);
    let (s, c) = alpha.sin_cos();
    let nd = di.tail_factor;
    let (area, span) = (di.wing_area_m2, di.span_m);
    let (m, iyy) = (di.mass_kg, di.iyy_kgm2);
    let dcl = nd * (di.cl_ht * c - di.tail_stator_drag * s);
    let dcd = nd * (di.tail_stator_drag * c + di.cl_ht * s);
    let (fx, fz) = (-dcd * area / nd, -dcl * area / nd);
    let cm_ht = spec
        .horizontal_tail
        .moment
        .as_ref()
        .unwrap()
        .eval(p.controls.surfaces.delta_ht_rad)
        .unwrap()
        .value;
    let mt = cm_ht * area * span;
    let du = rho * duct.exit_mps * c - 2.0 * duct.dynamic_pressure_pa / v;
    let dw = -rho * duct.exit_mps * s;
    let k = di.qbar_pa * area / (m * v);
    let lon = LongitudinalDerivatives {
        x_u: lon.x_u + fx * du / m,
        z_u: lon.z_u + fz * du / m,
        m_u: lon.m_u + mt * du / iyy,
        x_w: lon.x_w + fx * dw / m - dcl * k,
        z_w: lon.z_w + fz * dw / m + dcd * k,
        m_w: lon.m_w + mt * dw / iyy,
        ..*lon
    };
    let lat = LateralDerivatives {
        y_beta: lat.y_beta - di.cd_wb * di.qbar_pa * area / m,
        ..*lat
    };
    (lon, lat)
}

#[test]
fn doc_validation_our_model() {
    let ac = aircraft();
    let p = trimmed(
        &ac,
        &TrimCondition::level(Level {
            airspeed_mps: V,
            altitude_m: 100.0,
        }),
        &TrimOptions::default(),
    );
    let lin = linearize_trim(&ac, &p, &LinearizeOptions::default()).unwrap();
    let num_lon = *lin
        .longitudinal_derivatives()
        .unwrap()
        .to_stability(p.alpha_rad)
        .unwrap()
        .get();
    let num_lat = *lin.lateral_derivatives().unwrap().get();
    let formulas = |tail| {
        let di = derivative_inputs_at_trim(&ac, &p, tail).unwrap();
        (
            *di.longitudinal().unwrap().get(),
            *di.lateral().unwrap().get(),
        )
    };
    let (tt_lon, tt_lat) = formulas(TailFactor::ThesisTables);
    let (c_lon, c_lat) = formulas(TailFactor::Consistent);
    let (k_lon, k_lat) = with_named_terms(&ac, &p, &c_lon, &c_lat);
    let (tt, cc, num, corr) = (
        Set::new(&tt_lon, &tt_lat),
        Set::new(&c_lon, &c_lat),
        Set::new(&num_lon, &num_lat),
        Set::new(&k_lon, &k_lat),
    );

    let mut c = Check::new("Our model against the thesis tables", "derivative");
    let keys: Vec<String> = c.table.rows.iter().map(|(k, _)| k.clone()).collect();
    for row in &keys {
        // "X_u (stab.)", "Y_beta (body)", "Y_dS, L_dVT, N_dS"
        let names: Vec<&str> = outside_parens(row)
            .split(',')
            .map(|n| n.trim().to_owned())
            .map(|n| -> &'static str {
                cc.0.iter()
                    .map(|(k, _)| *k)
                    .find(|k| *k == n)
                    .unwrap_or_else(|| panic!("{DOC}: unknown derivative \"{n}\" in \"{row}\""))
            })
            .collect();
        for name in names {
            c.all(row, "ours TT", &[tt.get(name)]);
            c.all(row, "ours C", &[cc.get(name)]);
            // "0 (abs < 1e-7)": the bound in parentheses, else the number
            let text = c.cell(row, "ours num.").unwrap_or_default();
            if inside_parens(&text).contains('<') {
                c.inside(row, "ours num.", &[num.get(name)]);
            } else {
                c.all(row, "ours num.", &[num.get(name)]);
            }
            let (x, y) = (num.get(name), corr.get(name));
            let text = c.cell(row, "num. vs C + terms").unwrap_or_default();
            if text == "-" {
                // zero in both: nothing to compare, and nothing printed
                if x.abs() >= 1e-7 {
                    c.fail(row, format!("\"-\" printed, but num. = {x}"));
                }
            } else {
                c.round_off(row, "num. vs C + terms", (x - y).abs() / x.abs());
            }
        }
    }
    c.finish();

    // the modes
    let th_lon = longitudinal_modes(&lon(false)).unwrap();
    let th_lat = lateral_modes(&lat()).unwrap();
    let n_lon =
        longitudinal_modes(&lin.longitudinal(LongitudinalOptions::default()).unwrap()).unwrap();
    let n_lat = lateral_modes(&lin.lateral().unwrap()).unwrap();
    let c_body = Axes::new(c_lon)
        .to_body(p.alpha_rad, MuConvention::Corrected)
        .unwrap();
    let a_lon = longitudinal_modes(
        &longitudinal_model(&c_body, &lin.reference, LongitudinalOptions::default()).unwrap(),
    )
    .unwrap();
    let a_lat = lateral_modes(
        &lateral_model(
            &Axes::new(c_lat),
            &lin.reference,
            LateralOptions {
                exact_kinematics: true,
            },
        )
        .unwrap(),
    )
    .unwrap();
    let mut c = Check::new("Our model against the thesis tables", "mode");
    let oscillatory = |m: &DynamicMode| {
        [
            m.eigenvalue.re,
            m.eigenvalue.im,
            m.damping_ratio(),
            m.natural_frequency(),
        ]
    };
    for (row, k, th, nm, an) in [
        (
            "short period",
            ModeKind::ShortPeriod,
            &th_lon,
            &n_lon,
            &a_lon,
        ),
        ("phugoid", ModeKind::Phugoid, &th_lon, &n_lon, &a_lon),
        ("Dutch roll", ModeKind::DutchRoll, &th_lat, &n_lat, &a_lat),
    ] {
        let (t, n, a) = (mode(th, k), mode(nm, k), mode(an, k));
        c.all(row, "thesis", &oscillatory(t));
        c.all(row, "ours num.", &oscillatory(n));
        c.all(row, "ours C", &oscillatory(a));
        let wn = rel_pct(n.natural_frequency(), t.natural_frequency());
        let zeta = rel_pct(n.damping_ratio(), t.damping_ratio());
        c.all(row, "num. vs thesis", &[wn, zeta]);
    }
    for (row, k) in [("roll", ModeKind::Roll), ("spiral", ModeKind::Spiral)] {
        let (t, n, a) = (mode(&th_lat, k), mode(&n_lat, k), mode(&a_lat, k));
        let real = |m: &DynamicMode| [m.eigenvalue.re, m.time_constant()];
        c.all(row, "thesis", &real(t));
        c.all(row, "ours num.", &real(n));
        c.all(row, "ours C", &real(a));
        c.all(
            row,
            "num. vs thesis",
            &[rel_pct(n.time_constant(), t.time_constant())],
        );
    }
    c.finish();
}
