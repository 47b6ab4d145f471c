//! Aligned text tables from a column schema ([`super::schema`]).
//!
//! Layout: a header line, a unit line (`-` for none), then one line per row.
//! Columns are separated by at least two spaces and no cell holds two
//! consecutive spaces, so a reader can split a line on runs of two or more
//! spaces. Text columns are left-aligned, numbers right-aligned.

use super::schema::{Cell, Column};

/// Render `rows` through `cols` as an aligned text table (ends with a newline).
pub fn table<R>(cols: &[Column<R>], rows: &[R]) -> String {
    let cells: Vec<Vec<Cell>> = rows
        .iter()
        .map(|r| cols.iter().map(|c| (c.value)(r)).collect())
        .collect();
    let texts: Vec<Vec<String>> = cells
        .iter()
        .map(|row| row.iter().map(|c| tidy(&c.text())).collect())
        .collect();
    let units: Vec<&str> = cols
        .iter()
        .map(|c| if c.unit.is_empty() { "-" } else { c.unit })
        .collect();
    let widths: Vec<usize> = (0..cols.len())
        .map(|j| {
            texts
                .iter()
                .map(|r| r[j].chars().count())
                .chain([cols[j].header.chars().count(), units[j].chars().count()])
                .max()
                .unwrap_or(1)
        })
        .collect();
    // a column is numeric when every present cell is a number
    let numeric: Vec<bool> = (0..cols.len())
        .map(|j| {
            cells
                .iter()
                .all(|r| matches!(r[j], Cell::Num { .. } | Cell::Int(_) | Cell::Missing(_)))
        })
        .collect();
    let line = |vals: &[&str]| -> String {
        let mut s = String::new();
        for (j, v) in vals.iter().enumerate() {
            if j > 0 {
                s.push_str("  ");
            }
            let pad = widths[j].saturating_sub(v.chars().count());
            if numeric[j] {
                s.extend(std::iter::repeat_n(' ', pad));
                s.push_str(v);
            } else {
                s.push_str(v);
                if j + 1 < vals.len() {
                    s.extend(std::iter::repeat_n(' ', pad));
                }
            }
        }
        s.truncate(s.trim_end().len());
        s.push('\n');
        s
    };
    let mut out = String::new();
    let headers: Vec<&str> = cols.iter().map(|c| c.header).collect();
    out.push_str(&line(&headers));
    out.push_str(&line(&units));
    for r in &texts {
        let v: Vec<&str> = r.iter().map(String::as_str).collect();
        out.push_str(&line(&v));
    }
    out
}

/// A cell's text with runs of spaces collapsed and an empty text shown as `-`.
fn tidy(s: &str) -> String {
    let t = s.split_whitespace().collect::<Vec<_>>().join(" ");
    if t.is_empty() {
        "-".into()
    } else {
        t
    }
}
