//! What every example shares: its command line and where it writes.
//!
//! ```text
//! --help, -h     prints the example's usage on stdout, exit status 0
//! --out DIR      output directory (examples that write files); default
//!                $CARGO_TARGET_DIR/mav-out/<example>, else target/mav-out/<example>
//! anything else  the example's own options; an unknown argument or a bad value prints the
//!                error and the usage on stderr, exit status 2
//! a failure      once running: `error: <what went wrong>` on stderr, exit status 1
//!                ([`exit_status`])
//! ```
//! Parsing is `lexopt`'s (no allocation-heavy framework, nothing to compile).
//!
//! Everything an example prints on stdout goes through [`outln!`]: when stdout is
//! closed (`cargo run --example kalman_drift | head`), the write fails with a broken pipe
//! and the example ends quietly with exit status 0 instead of panicking in `println!`.

#![allow(dead_code)] // each example uses the part it needs

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::str::FromStr;

pub(crate) use lexopt::Arg::{Long, Short};
pub(crate) use lexopt::Parser;

/// `println!` on stdout that ends the process quietly if stdout is closed ([`write_line`]).
macro_rules! outln {
    () => {
        $crate::common::write_line(format_args!(""))
    };
    ($($arg:tt)*) => {
        $crate::common::write_line(format_args!($($arg)*))
    };
}

pub(crate) use outln;

/// Writes `args` and a newline on stdout. A closed stdout (a broken pipe: the reader of
/// `example | head` has gone) ends the process with status 0 and no message, as a
/// command-line tool's output cut short by its reader should; any other write error ends it
/// with the error on stderr and status 1. Never a panic.
pub(crate) fn write_line(args: std::fmt::Arguments<'_>) {
    let mut out = std::io::stdout().lock();
    let written = out.write_fmt(args).and_then(|()| out.write_all(b"\n"));
    if let Err(e) = written {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        let _ = writeln!(std::io::stderr(), "error: cannot write to stdout: {e}");
        std::process::exit(1);
    }
}

/// The end of an example's `main`: `Ok` is exit status 0; an error is printed on stderr as
/// `error: <text>` ([`error_text`]: the error's `Display`, never its `Debug` form) and is exit
/// status 1.
pub(crate) fn exit_status<E>(result: Result<(), E>) -> ExitCode
where
    E: Into<Box<dyn std::error::Error + Send + Sync>>,
{
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let _ = writeln!(std::io::stderr(), "error: {}", error_text(&*e.into()));
            ExitCode::FAILURE
        }
    }
}

/// An error's `Display` text followed by that of each of its sources the text does not
/// already hold, joined by ": " (`trim: model: ...` once, not twice).
pub(crate) fn error_text(e: &(dyn std::error::Error + 'static)) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        let more = s.to_string();
        if !text.contains(&more) {
            text.push_str(": ");
            text.push_str(&more);
        }
        source = s.source();
    }
    text
}

/// One "thesis claim vs ours" line on stdout at fixed widths (`mav::sim::report::claim_row`),
/// for an example that prints its claims one at a time; [`Claims`] aligns a whole table.
pub(crate) fn claim(what: &str, thesis: &str, ours: &str) {
    outln!("{}", mav::sim::report::claim_row(what, thesis, ours));
}

/// A "claim: thesis / ours" table (`mav::sim::report::Table`), printed aligned once it is
/// complete, so no column overflows into the next.
pub(crate) struct Claims(mav::sim::report::Table);

impl Claims {
    /// An empty table headed "", "thesis", "ours".
    pub(crate) fn new() -> Self {
        Self(mav::sim::report::Table::new(&["", "thesis", "ours"]))
    }

    /// Adds one claim.
    pub(crate) fn add(&mut self, what: &str, thesis: &str, ours: &str) {
        self.0.row(&[what, thesis, ours]);
    }

    /// Prints the table and a blank line on stdout and empties it.
    pub(crate) fn print(&mut self) {
        outln!("{}\n", self.0);
        self.0 = mav::sim::report::Table::new(&["", "thesis", "ours"]);
    }
}

/// Parses the process's arguments with `parse`; on an error prints it with `usage` on
/// stderr and exits with status 2.
pub(crate) fn parse_args<T>(
    usage: &str,
    parse: impl FnOnce(&mut Parser) -> Result<T, lexopt::Error>,
) -> T {
    let mut p = Parser::from_env();
    match parse(&mut p) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("error: {e}\n\n{usage}");
            std::process::exit(2)
        }
    }
}

/// Prints `usage` on stdout and exits with status 0 (`--help`).
pub(crate) fn help(usage: &str) -> ! {
    outln!("{usage}");
    std::process::exit(0)
}

/// The next value of the option just read, parsed as `T`.
///
/// # Errors
/// A missing value or one that does not parse, naming the option and the value.
pub(crate) fn value<T>(p: &mut Parser, option: &str) -> Result<T, lexopt::Error>
where
    T: FromStr,
    T::Err: std::fmt::Display,
{
    let raw = p.value()?;
    let text = raw.to_string_lossy().into_owned();
    text.parse()
        .map_err(|e: T::Err| lexopt::Error::Custom(format!("{option} {text:?}: {e}").into()))
}

/// The next value of the option just read, which must be one of `allowed`; the error names
/// the option, the value and the choices in words.
///
/// # Errors
/// A missing value or one that is not in `allowed`.
pub(crate) fn choice(
    p: &mut Parser,
    option: &str,
    allowed: &[&'static str],
) -> Result<&'static str, lexopt::Error> {
    let text: String = value(p, option)?;
    allowed.iter().copied().find(|&a| a == text).ok_or_else(|| {
        lexopt::Error::Custom(
            format!("{option} \"{text}\": not one of {}", allowed.join(", ")).into(),
        )
    })
}

/// A positive finite number option.
///
/// # Errors
/// As [`value`], and a value that is not finite and `> 0`.
pub(crate) fn positive(p: &mut Parser, option: &str) -> Result<f64, lexopt::Error> {
    let v: f64 = value(p, option)?;
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(lexopt::Error::Custom(
            format!("{option} must be a positive number, got {v}").into(),
        ))
    }
}

/// A finite number option (a gain, which may be zero or negative but not NaN or infinite).
///
/// # Errors
/// As [`value`], and a value that is not finite.
pub(crate) fn finite(p: &mut Parser, option: &str) -> Result<f64, lexopt::Error> {
    let v: f64 = value(p, option)?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(lexopt::Error::Custom(
            format!("{option} must be a finite number, got {v}").into(),
        ))
    }
}

/// The output directory: `--out DIR` if given, else `$CARGO_TARGET_DIR/mav-out/<example>`,
/// else `target/mav-out/<example>` under the workspace root.
pub(crate) fn out_dir(example: &str, out: Option<PathBuf>) -> PathBuf {
    if let Some(dir) = out {
        return dir;
    }
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(t) if !t.is_empty() => PathBuf::from(t).join("mav-out").join(example),
        _ => mav::sim::report::out_dir(example),
    }
}

/// The usage block of an example that takes only `--out` and `--help`.
pub(crate) fn usage_out_only(example: &str, what: &str) -> String {
    format!(
        "{what}\n\nUsage: cargo run --release --example {example} -- [--out DIR]\n\n\
         Options:\n  --out DIR   output directory (default $CARGO_TARGET_DIR/mav-out/{example},\n              \
         else target/mav-out/{example})\n  -h, --help  this text"
    )
}

/// Parses a command line of only `--out DIR` and `--help`; returns the output directory.
pub(crate) fn out_only(example: &str, what: &str) -> PathBuf {
    let usage = usage_out_only(example, what);
    let out = parse_args(&usage, |p| {
        let mut out = None;
        while let Some(arg) = p.next()? {
            match arg {
                Long("out") => out = Some(PathBuf::from(p.value()?)),
                Short('h') | Long("help") => help(&usage),
                _ => return Err(arg.unexpected()),
            }
        }
        Ok(out)
    });
    out_dir(example, out)
}

/// Parses a command line of only `--help`.
pub(crate) fn no_options(example: &str, what: &str) {
    let usage = format!(
        "{what}\n\nUsage: cargo run --release --example {example}\n\nOptions:\n  -h, --help  this text"
    );
    parse_args(&usage, |p| match p.next()? {
        None => Ok(()),
        Some(Short('h') | Long("help")) => help(&usage),
        Some(arg) => Err(arg.unexpected()),
    });
}
