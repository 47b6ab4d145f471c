//! How a log was read, as the free-form notes of an analysis
//! (`input.notes` in the JSON): encoding, delimiter, header, which column
//! became which axis in which units and sign, the time base and the sample
//! rate, each with where it came from, and the gaps resampling filled.
//! Shared by the CLI and the Python bindings so both report the same notes.

use super::csv::CsvSource;
use super::encoding::Encoding;
use super::layout::{HeaderKind, Origin};
use super::Source;

impl CsvSource {
    /// How the log was read, one note per setting with where it came from
    /// (complete once the record has been read).
    pub fn reading_notes(&self) -> Vec<String> {
        let l = self.info();
        let mut n = Vec::new();
        if l.encoding != Encoding::Utf8 {
            n.push(format!("text decoded from {}", l.encoding.name()));
        }
        n.push(format!(
            "columns separated by {}{}{}",
            l.delimiter.name(),
            if l.decimal_comma {
                ", decimal comma accepted"
            } else {
                ""
            },
            match l.delimiter_origin {
                Origin::Option => " (as given)",
                Origin::Header => " (sep= line)",
                _ => "",
            }
        ));
        match l.header {
            HeaderKind::Row { line } => n.push(format!("header on line {line}")),
            HeaderKind::Comment { line } => {
                n.push(format!("header taken from the comment on line {line}"))
            }
            HeaderKind::None => n.push("no header row: columns known by number".into()),
        }
        if let Some(u) = l.units_row {
            n.push(format!("units row on line {u}"));
        }
        for (i, c) in l.axes.iter().enumerate() {
            let ax = ["x", "y", "z"][i];
            match c {
                Some(c) => n.push(format!(
                    "{ax} from column {} `{}` ({}{}, units from {}{})",
                    c.index + 1,
                    c.header,
                    c.units.name(),
                    if c.scale < 0.0 { ", sign flipped" } else { "" },
                    c.units_origin.describe(),
                    if c.explicit {
                        ", as named"
                    } else {
                        ", recognised by name"
                    }
                )),
                None if l.excluded[i] => n.push(format!("{ax} excluded as asked")),
                None => {}
            }
        }
        if l.assumed_z {
            n.push("single unnamed data column taken as z (vertical)".into());
        }
        match &l.time {
            Some(t) => n.push(format!(
                "time from column {} `{}` ({}, from {})",
                t.index + 1,
                t.header,
                t.format.name(),
                t.origin.describe()
            )),
            None => n.push("no time column".into()),
        }
        n.push(format!(
            "sample rate {} Hz (from {})",
            self.sample_rate(),
            match self.rate_origin() {
                Origin::Values => "the time stamps".into(),
                o => o.describe(),
            }
        ));
        if let Some(r) = self.rate_note() {
            n.push(r.clone());
        }
        if self.resampling() {
            let g = self.gaps();
            if g.count == 0 {
                n.push("resampled onto a uniform grid; no gaps longer than 1.5 steps".into());
            } else {
                let (len, line, t) = g.longest.unwrap_or_default();
                let listed: Vec<String> = g
                    .first
                    .iter()
                    .map(|(line, t, d)| format!("{d:.4} s before line {line} (t = {t:.3} s)"))
                    .collect();
                n.push(format!(
                    "resampling filled {} gaps, {:.4} s in total, longest {len:.4} s before line {line} (t = {t:.3} s): {}{}",
                    g.count,
                    g.total_s,
                    listed.join("; "),
                    if g.count as usize > listed.len() { "; ..." } else { "" }
                ));
            }
        }
        if let Some((s, line)) = l.metadata_samples {
            if self.finished() && !self.resampling() && s != self.emitted() {
                n.push(format!(
                    "WARNING: metadata line {line} declares {s} samples, the file holds {} (truncated or edited?)",
                    self.emitted()
                ));
            }
        }
        n
    }
}
