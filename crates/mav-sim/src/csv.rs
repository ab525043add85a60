//! The workspace's one CSV writer, over the `csv` crate: a header line of column names (each
//! with its unit, `altitude_m`, `q_radps`), then one row per record, every row as long as the
//! header. The `csv` crate does the record structure and RFC 4180 quoting (a field with a
//! comma, a double quote or a line break is quoted, inner quotes doubled) and buffers the
//! output (one `write` system call per 8 KiB, not one per cell).
//!
//! Numbers are formatted here, per column, in one of two ways:
//!
//! ```text
//! Cell::Fixed(v, d)  d decimals, v·10^d rounded half away from zero: 100.010, 0.000
//!                    (never -0.000: a value that rounds to zero is written unsigned)
//! Cell::Number(v)    the shortest text that reads back to the same bits: positional for
//!                    1e-5 <= |v| < 1e16 (2.5665589294863), exponent otherwise (9.8e-20)
//! both               NaN is an empty cell (no value), ±inf is inf / -inf, -0 is 0
//! ```
//!
//! ```text
//! t_s,mode,altitude_m
//! 0.000,climb,100.000
//! 0.010,climb,100.010
//! ```

use std::io::{self, Write};

/// One cell of a row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cell<'a> {
    /// A number, shortest round trip (see the [module docs](self)).
    Number(f64),
    /// A number with a fixed number of decimals (at most [`MAX_DECIMALS`]).
    Fixed(f64, u8),
    /// A count or an identifier (a seed, say), exact.
    Unsigned(u64),
    /// A flag, written `true` / `false`.
    Flag(bool),
    /// Text (quoted when it needs it).
    Text(&'a str),
    /// No value: an empty cell.
    Empty,
}

/// The most decimals of a [`Cell::Fixed`] (more are written as this many).
pub const MAX_DECIMALS: u8 = 12;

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
    out: csv::Writer<W>,
    columns: usize,
    field: Vec<u8>,
}

impl<W: Write> CsvWriter<W> {
    /// Starts a table: writes the header line.
    ///
    /// # Errors
    /// The writer's.
    pub fn new(w: W, header: &[&str]) -> io::Result<Self> {
        let mut out = csv::WriterBuilder::new()
            .buffer_capacity(1 << 13)
            .from_writer(w);
        out.write_record(header)?;
        Ok(Self {
            out,
            columns: header.len(),
            field: Vec::with_capacity(32),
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
        for c in cells {
            self.field.clear();
            match *c {
                Cell::Number(v) => shortest(&mut self.field, v),
                Cell::Fixed(v, d) => fixed(&mut self.field, v, d),
                Cell::Unsigned(v) => write!(self.field, "{v}")?,
                Cell::Flag(v) => self
                    .field
                    .extend_from_slice(if v { b"true" } else { b"false" }),
                Cell::Text(t) => self.field.extend_from_slice(t.as_bytes()),
                Cell::Empty => {}
            }
            self.out.write_field(&self.field)?;
        }
        self.out.write_record(None::<&[u8]>)?;
        Ok(())
    }

    /// Flushes the buffer and gives the writer back.
    ///
    /// # Errors
    /// The writer's.
    pub fn finish(self) -> io::Result<W> {
        self.out
            .into_inner()
            .map_err(|e| io::Error::other(e.error().to_string()))
    }
}

/// `v` as the shortest text that reads back to the same bits ([module docs](self)).
fn shortest(out: &mut Vec<u8>, v: f64) {
    let a = v.abs();
    // Writing into a Vec cannot fail.
    let _ = if v.is_nan() {
        Ok(())
    } else if v.is_infinite() {
        write!(out, "{}", if v > 0.0 { "inf" } else { "-inf" })
    } else if v == 0.0 {
        write!(out, "0")
    } else if (1e-5..1e16).contains(&a) {
        write!(out, "{v}")
    } else {
        write!(out, "{v:e}")
    };
}

/// Powers of ten up to [`MAX_DECIMALS`], exact in `f64`.
const POW10: [f64; MAX_DECIMALS as usize + 1] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12,
];

/// "00" "01" ... "99".
const PAIRS: &[u8; 200] = b"0001020304050607080910111213141516171819\
2021222324252627282930313233343536373839\
4041424344454647484950515253545556575859\
6061626364656667686970717273747576777879\
8081828384858687888990919293949596979899";

/// `v` with `decimals` decimals ([module docs](self)).
fn fixed(out: &mut Vec<u8>, v: f64, decimals: u8) {
    let d = usize::from(decimals.min(MAX_DECIMALS));
    if !v.is_finite() {
        return shortest(out, v);
    }
    let scaled = (v * POW10[d]).round();
    // Below 2^53 every integer is exact: digits by integer division, no float formatting.
    if scaled.abs() >= 9.0e15 {
        let _ = write!(out, "{v:.d$}");
        return;
    }
    let n = scaled as i64;
    // Filled from the right, two digits at a time: d decimals, the point, the integer part
    // (at least one digit), the sign.
    let mut buf = [0u8; 40];
    let mut pos = buf.len();
    let m = n.unsigned_abs();
    let p = 10u64.pow(u32::from(decimals.min(MAX_DECIMALS)));
    let (mut int, mut frac) = (m / p, m % p);
    let mut left = d;
    while left >= 2 {
        pos -= 2;
        let k = 2 * (frac % 100) as usize;
        buf[pos..pos + 2].copy_from_slice(&PAIRS[k..k + 2]);
        frac /= 100;
        left -= 2;
    }
    if left == 1 {
        pos -= 1;
        buf[pos] = b'0' + frac as u8;
    }
    if d > 0 {
        pos -= 1;
        buf[pos] = b'.';
    }
    while int >= 10 {
        pos -= 2;
        let k = 2 * (int % 100) as usize;
        buf[pos..pos + 2].copy_from_slice(&PAIRS[k..k + 2]);
        int /= 100;
    }
    if int > 0 || pos == buf.len() || buf[pos] == b'.' {
        pos -= 1;
        buf[pos] = b'0' + int as u8;
    }
    if n < 0 {
        pos -= 1;
        buf[pos] = b'-';
    }
    out.extend_from_slice(&buf[pos..]);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(header: &[&str], rows: &[&[Cell<'_>]]) -> String {
        let mut w = CsvWriter::new(Vec::new(), header).unwrap();
        for r in rows {
            w.row(r).unwrap();
        }
        String::from_utf8(w.finish().unwrap()).unwrap()
    }

    #[test]
    fn analytic_header_rows_and_round_trip_numbers() {
        let t = text(
            &["t_s", "mode"],
            &[
                &[0.1.into(), "climb".into()],
                &[Cell::Number(-2.5e-20), Cell::Text("x")],
                &[Cell::Empty, Cell::Number(3.0)],
                &[Cell::Unsigned(u64::MAX), Cell::Flag(true)],
                &[Cell::Number(-0.0), Cell::Number(f64::NAN)],
                &[
                    Cell::Number(f64::NEG_INFINITY),
                    Cell::Number(2.5665589294863),
                ],
            ],
        );
        assert_eq!(
            t,
            "t_s,mode\n0.1,climb\n-2.5e-20,x\n,3\n18446744073709551615,true\n0,\n-inf,2.5665589294863\n"
        );
        for v in [9.801445887639457e-20, 1.0e16, 1e-5, 0.1 + 0.2, f64::MAX] {
            let mut s = Vec::new();
            shortest(&mut s, v);
            let back: f64 = std::str::from_utf8(&s).unwrap().parse().unwrap();
            assert_eq!(back.to_bits(), v.to_bits(), "{v}");
        }
    }

    /// Fixed decimals against the standard library's exact decimal rounding, over values
    /// that are not within 1e-6 of a rounding tie (where rounding v·10^d in binary and the
    /// exact decimal expansion may differ in the last digit); never `-0`.
    #[test]
    fn analytic_fixed_decimals_match_std_and_never_print_minus_zero() {
        let mut checked = 0;
        for k in -20_000i32..20_000 {
            let v = f64::from(k) * 0.012_345_678_9 + 1e-7 * f64::from(k % 7);
            for d in [0u8, 1, 3, 6] {
                let frac = (v * 10f64.powi(i32::from(d))).abs().fract();
                if (frac - 0.5).abs() < 1e-6 {
                    continue;
                }
                let mut s = Vec::new();
                fixed(&mut s, v, d);
                let ours = String::from_utf8(s).unwrap();
                let std = format!("{v:.*}", usize::from(d));
                let std = match std.strip_prefix('-') {
                    Some(rest) if rest.bytes().all(|b| b == b'0' || b == b'.') => rest.to_owned(),
                    _ => std,
                };
                assert_eq!(ours, std, "{v} at {d} decimals");
                checked += 1;
            }
        }
        assert!(checked > 150_000);
        for (v, d, want) in [
            (-0.0004, 3, "0.000"),
            (-0.0, 2, "0.00"),
            (0.005, 3, "0.005"),
            (-2.5, 0, "-3"),
            (123.0, 0, "123"),
            (1e20, 1, "100000000000000000000.0"),
            (f64::NAN, 3, ""),
        ] {
            let mut s = Vec::new();
            fixed(&mut s, v, d);
            assert_eq!(String::from_utf8(s).unwrap(), want, "{v} at {d}");
        }
    }

    /// RFC 4180: a field with a comma, a quote or a line break is quoted, inner quotes
    /// doubled.
    #[test]
    fn analytic_text_that_needs_it_is_quoted() {
        let t = text(
            &["mode", "n"],
            &[
                &["Leg(1, 2)".into(), 1.0.into()],
                &["say \"hi\"".into(), 2.0.into()],
                &["two\nlines".into(), 3.0.into()],
            ],
        );
        assert_eq!(
            t,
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
