//! CSV from a column schema ([`super::schema`]) through the `csv` crate:
//! RFC 4180 quoting (a seat named `foam, soft` stays one field), numbers at
//! full precision (the shortest text that reads back to the same `f64`),
//! enums in their serde spelling, missing values empty.

use super::schema::Column;
use crate::error::{Error, Result};

/// Render `rows` through `cols` as CSV with a header row of the column keys.
/// `prefix` columns (key, value) are written first on every row (e.g. the
/// machine and task of a fleet report).
///
/// # Errors
/// Only if the CSV writer fails (it writes to memory).
pub fn csv<R>(cols: &[Column<R>], rows: &[R]) -> Result<String> {
    csv_prefixed(&[], cols, rows.iter().map(|r| (Vec::new(), r)), true)
}

/// [`csv`] with extra leading columns: `prefix_keys` in the header (when
/// `header`), and each row's prefix values.
///
/// # Errors
/// As [`csv`].
pub fn csv_prefixed<'r, R: 'r>(
    prefix_keys: &[&str],
    cols: &[Column<R>],
    rows: impl IntoIterator<Item = (Vec<String>, &'r R)>,
    header: bool,
) -> Result<String> {
    let err = |e: ::csv::Error| Error::input(format!("writing CSV: {e}"));
    let mut w = ::csv::WriterBuilder::new()
        .terminator(::csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    if header {
        w.write_record(
            prefix_keys
                .iter()
                .copied()
                .chain(cols.iter().map(|c| c.key)),
        )
        .map_err(err)?;
    }
    for (prefix, r) in rows {
        let vals = prefix
            .into_iter()
            .chain(cols.iter().map(|c| (c.value)(r).raw()));
        w.write_record(vals).map_err(err)?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| Error::input(format!("writing CSV: {e}")))?;
    String::from_utf8(bytes).map_err(|e| Error::input(format!("writing CSV: {e}")))
}
