//! The workspace's one CSV writer: a header line of column names, then one row per record.
//! Numbers are written with Rust's `Display` for `f64`, which reads back to the same bits
//! (positional notation, no exponent); counts exactly; text as it is, or quoted as RFC 4180
//! says when it holds a comma, a double quote or a line break (`"a ""b"", c"`). Buffered:
//! one `write` system call per 8 KiB, not one per cell.
//!
//! ```text
//! t_s,altitude_m,mode
//! 0,100,Climb
//! 0.01,100.00999,Climb
//! ```

use std::io::{self, BufWriter, Write};

/// One cell of a row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cell<'a> {
    /// A number.
    Number(f64),
    /// A count or an identifier (a seed, say), exact.
    Unsigned(u64),
    /// A flag, written `true` / `false`.
    Flag(bool),
    /// Text (quoted when it needs it).
    Text(&'a str),
    /// No value: an empty cell.
    Empty,
}

impl From<f64> for Cell<'_> {
    fn from(v: f64) -> Self {
        Cell::Number(v)
    }
}

impl<'a> From<&'a str> for Cell<'a> {
    fn from(v: &'a str) -> Self {
        Cell::Text(v)
    }
}

/// A buffered CSV writer with a fixed number of columns.
#[derive(Debug)]
pub struct CsvWriter<W: Write> {
    out: BufWriter<W>,
    columns: usize,
}

impl<W: Write> CsvWriter<W> {
    /// Starts a table: writes the header line.
    ///
    /// # Errors
    /// The writer's.
    pub fn new(w: W, header: &[&str]) -> io::Result<Self> {
        let mut out = BufWriter::with_capacity(1 << 13, w);
        write_line(&mut out, header.iter().map(|h| Cell::Text(h)))?;
        Ok(Self {
            out,
            columns: header.len(),
        })
    }

    /// Writes one row.
    ///
    /// # Errors
    /// The writer's, or [`io::ErrorKind::InvalidInput`] for a row whose length is not the
    /// header's.
    pub fn row(&mut self, cells: &[Cell<'_>]) -> io::Result<()> {
        if cells.len() != self.columns {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!(
                    "a row of {} cells in a table of {} columns",
                    cells.len(),
                    self.columns
                ),
            ));
        }
        write_line(&mut self.out, cells.iter().copied())
    }

    /// Flushes the buffer and gives the writer back.
    ///
    /// # Errors
    /// The writer's.
    pub fn finish(self) -> io::Result<W> {
        self.out
            .into_inner()
            .map_err(io::IntoInnerError::into_error)
    }
}

fn write_line<'a, W: Write>(out: &mut W, cells: impl Iterator<Item = Cell<'a>>) -> io::Result<()> {
    for (i, c) in cells.enumerate() {
        if i > 0 {
            out.write_all(b",")?;
        }
        match c {
            Cell::Number(v) => write!(out, "{v}")?,
            Cell::Unsigned(v) => write!(out, "{v}")?,
            Cell::Flag(v) => write!(out, "{v}")?,
            Cell::Text(t) if t.contains([',', '"', '\n', '\r']) => {
                out.write_all(b"\"")?;
                for (k, part) in t.split('"').enumerate() {
                    if k > 0 {
                        out.write_all(b"\"\"")?;
                    }
                    out.write_all(part.as_bytes())?;
                }
                out.write_all(b"\"")?;
            }
            Cell::Text(t) => out.write_all(t.as_bytes())?,
            Cell::Empty => {}
        }
    }
    out.write_all(b"\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_header_rows_and_round_trip_numbers() {
        let mut w = CsvWriter::new(Vec::new(), &["t_s", "mode"]).unwrap();
        w.row(&[0.1.into(), "Climb".into()]).unwrap();
        w.row(&[Cell::Number(-2.5e-20), Cell::Text("x")]).unwrap();
        w.row(&[Cell::Empty, Cell::Number(3.0)]).unwrap();
        w.row(&[Cell::Unsigned(u64::MAX), Cell::Flag(true)])
            .unwrap();
        let text = String::from_utf8(w.finish().unwrap()).unwrap();
        assert_eq!(
            text,
            "t_s,mode\n0.1,Climb\n-0.000000000000000000025,x\n,3\n18446744073709551615,true\n"
        );
    }

    /// RFC 4180: a field with a comma, a quote or a line break is quoted, inner quotes
    /// doubled.
    #[test]
    fn analytic_text_that_needs_it_is_quoted() {
        let mut w = CsvWriter::new(Vec::new(), &["mode", "n"]).unwrap();
        w.row(&["Leg(1, 2)".into(), 1.0.into()]).unwrap();
        w.row(&["say \"hi\"".into(), 2.0.into()]).unwrap();
        w.row(&["two\nlines".into(), 3.0.into()]).unwrap();
        let text = String::from_utf8(w.finish().unwrap()).unwrap();
        assert_eq!(
            text,
            "mode,n\n\"Leg(1, 2)\",1\n\"say \"\"hi\"\"\",2\n\"two\nlines\",3\n"
        );
    }

    #[test]
    fn bad_input_row_of_the_wrong_length_is_rejected() {
        let mut w = CsvWriter::new(Vec::new(), &["a", "b"]).unwrap();
        let e = w.row(&[1.0.into()]).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::InvalidInput);
        assert!(e.to_string().contains("1 cells in a table of 2 columns"));
    }
}
