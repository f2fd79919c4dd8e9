//! CSV output: a header line, then one line per row with every value in 17
//! significant digits (`{:.16e}`), enough for any `f64` to parse back to
//! itself exactly.

use std::fmt::Write as _;
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

/// Writes `header` and `rows` to `path`. Every row must have as many values
/// as the header has names (an `InvalidInput` error otherwise, naming the
/// row). `-0` is written as `0`.
pub fn write<R: AsRef<[f64]>>(
    path: &Path,
    header: &[String],
    rows: impl IntoIterator<Item = R>,
) -> io::Result<()> {
    let mut w = BufWriter::new(File::create(path)?);
    write_to(&mut w, header, rows)?;
    w.flush()
}

/// Writes `header` and `rows` as CSV to `w`; see [`write`].
pub fn write_to<R: AsRef<[f64]>>(
    w: &mut impl Write,
    header: &[String],
    rows: impl IntoIterator<Item = R>,
) -> io::Result<()> {
    writeln!(w, "{}", header.join(","))?;
    let mut line = String::with_capacity(header.len() * 24);
    for (k, row) in rows.into_iter().enumerate() {
        let row = row.as_ref();
        if row.len() != header.len() {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!(
                    "CSV row {k} has {} values for {} columns",
                    row.len(),
                    header.len()
                ),
            ));
        }
        line.clear();
        for (i, v) in row.iter().enumerate() {
            if i > 0 {
                line.push(',');
            }
            // `+ 0.0` turns -0 (e.g. sin of an angle of -0) into 0. Writing
            // to a String cannot fail.
            let _ = write!(line, "{:.16e}", v + 0.0);
        }
        writeln!(w, "{line}")?;
    }
    Ok(())
}

/// `names` as an owned header.
pub fn header(names: &[&str]) -> Vec<String> {
    names.iter().map(|s| s.to_string()).collect()
}

/// A column name from free text: lower case, runs of characters other than
/// ASCII letters and digits replaced by one `_` (`"yellow hinge"` →
/// `"yellow_hinge"`).
pub fn column_name(text: &str) -> String {
    let mut name = String::with_capacity(text.len());
    for c in text.chars() {
        if c.is_ascii_alphanumeric() {
            name.push(c.to_ascii_lowercase());
        } else if !name.ends_with('_') {
            name.push('_');
        }
    }
    name.trim_matches('_').to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seventeen_digits_that_round_trip() {
        let values = [
            0.1 + 0.2,
            1e-300,
            5.7e6 + 1.0 / 3.0,
            -2.5e-17,
            123456789012345678.0,
            -0.0,
        ];
        let mut out = Vec::new();
        write_to(&mut out, &header(&["a", "b", "c", "d", "e", "f"]), [values]).unwrap();
        let text = String::from_utf8(out).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("a,b,c,d,e,f"));
        let fields: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(lines.next(), None);
        for (field, v) in fields.iter().zip(values) {
            assert_eq!(field.parse::<f64>(), Ok(v));
            let mantissa = field.split('e').next().unwrap().trim_start_matches('-');
            assert_eq!(mantissa.chars().filter(char::is_ascii_digit).count(), 17);
        }
        assert_eq!(fields[0], "3.0000000000000004e-1");
        assert_eq!(fields[5], "0.0000000000000000e0");
    }

    #[test]
    fn ragged_rows_are_refused() {
        let mut out = Vec::new();
        let e = write_to(&mut out, &header(&["a", "b"]), [vec![1.0, 2.0], vec![3.0]]).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::InvalidInput);
        assert!(
            e.to_string().contains("row 1 has 1 values for 2 columns"),
            "{e}"
        );
    }

    #[test]
    fn column_names() {
        assert_eq!(column_name("yellow hinge"), "yellow_hinge");
        assert_eq!(column_name(" Arm-2 (elbow) "), "arm_2_elbow");
    }
}
