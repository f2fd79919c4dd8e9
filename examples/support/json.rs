//! JSON output through `serde_json`: pretty-printed (two-space indent), one
//! key per line, numbers in round-trip precision (`300.0`, `1e-8`),
//! non-finite numbers as `null`, and a final newline.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

use serde::Serialize;

/// `value` as pretty JSON text with a final newline.
pub fn to_string(value: &impl Serialize) -> Result<String, serde_json::Error> {
    let mut text = serde_json::to_string_pretty(value)?;
    text.push('\n');
    Ok(text)
}

/// Writes `value` as pretty JSON to `path`.
pub fn write(path: &Path, value: &impl Serialize) -> io::Result<()> {
    let mut w = BufWriter::new(File::create(path)?);
    serde_json::to_writer_pretty(&mut w, value)?;
    writeln!(w)?;
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Figures {
        name: &'static str,
        t_end: f64,
        rtol: f64,
        drift: f64,
        rows: usize,
    }

    #[test]
    fn layout_and_numbers() {
        let text = to_string(&Figures {
            name: "rk4",
            t_end: 300.0,
            rtol: 1e-8,
            drift: f64::NAN,
            rows: 601,
        })
        .unwrap();
        assert_eq!(
            text,
            "{\n  \"name\": \"rk4\",\n  \"t_end\": 300.0,\n  \"rtol\": 1e-8,\n  \"drift\": null,\n  \"rows\": 601\n}\n"
        );
        let v = 5.7e6 + 1.0 / 3.0;
        let back: f64 = serde_json::from_str(&to_string(&v).unwrap()).unwrap();
        assert_eq!(back, v);
    }
}
