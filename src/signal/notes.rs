//! How a log was read, as the free-form notes of an analysis
//! (`input.notes` in the JSON): which column became which axis, in which
//! units and sign, and where the time base came from. Shared by the CLI
//! and the Python bindings so both report the same notes.

use super::{CsvSource, Source};

impl CsvSource {
    /// One note per axis column, the single-column assumption if made, and
    /// the time base.
    pub fn reading_notes(&self) -> Vec<String> {
        let info = self.info();
        let mut notes = Vec::new();
        for (i, c) in info.axes.iter().enumerate() {
            if let Some(c) = c {
                notes.push(format!(
                    "{} from column {} `{}` ({}{})",
                    ["x", "y", "z"][i],
                    c.index + 1,
                    c.header,
                    c.units.name(),
                    if c.scale < 0.0 { ", sign flipped" } else { "" }
                ));
            }
        }
        if info.assumed_z {
            notes.push("single unnamed data column taken as z (vertical)".into());
        }
        match &info.time_column {
            Some((i, h)) => notes.push(format!("time from column {} `{h}`", i + 1)),
            None => notes.push(format!("no time column; --rate {} Hz", self.sample_rate())),
        }
        notes
    }
}
