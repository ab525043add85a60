//! Fuzz target: `mav_hil::LogReader` over arbitrary bytes.
//!
//! Checks: opening and iterating every record never panics; at most one item is an error and
//! it is the last one (the iterator stays finished after it); the records read before it,
//! written again with `LogWriter`, give back the input's bytes after the header exactly (the
//! format has one encoding per record) and read back to the same records.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mav_hil::log::{LogReader, LogWriter, Record};

/// Header: magic, version, flags.
const HEADER_LEN: usize = 10;

fuzz_target!(|data: &[u8]| {
    let Ok(mut reader) = LogReader::new(data) else {
        return;
    };
    let mut records = Vec::new();
    let mut errors = 0usize;
    for item in reader.by_ref() {
        match item {
            Ok(r) => {
                assert_eq!(errors, 0, "a record after an error");
                records.push(r);
            }
            Err(e) => {
                let _ = e.to_string();
                errors += 1;
            }
        }
    }
    assert!(errors <= 1, "{errors} errors");
    assert!(reader.next().is_none(), "the reader resumed after its end");

    let mut w = LogWriter::new(Vec::new()).expect("writing to a Vec");
    for r in &records {
        w.write(r).expect("a record read back writes again");
    }
    let out = w.finish().expect("writing to a Vec");
    let body = &out[HEADER_LEN..];
    assert_eq!(
        body,
        &data[HEADER_LEN..HEADER_LEN + body.len()],
        "re-written records differ from the input"
    );
    if errors == 0 {
        assert_eq!(
            body.len(),
            data.len() - HEADER_LEN,
            "bytes left after the last record"
        );
    }
    let again: Vec<Record> = LogReader::new(&out[..])
        .expect("our own header")
        .collect::<Result<_, _>>()
        .expect("our own records");
    // compare through the bytes: a logged NaN is not equal to itself
    let mut w2 = LogWriter::new(Vec::new()).expect("writing to a Vec");
    for r in &again {
        w2.write(r).expect("a record read back writes again");
    }
    assert_eq!(w2.finish().expect("writing to a Vec"), out);
});
