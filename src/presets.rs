//! One registry for the built-in presets: seats (`profiles/seats/*.toml`),
//! terrains (`terrain/*.toml`) and vehicles (`terrain/vehicles/*.toml`).
//!
//! Each kind is a table of (name, TOML text) compiled into the binary; a
//! name is looked up trimmed and case-insensitively, and an unknown name is
//! an [`Error::Unknown`] listing the valid ones. Where a kind also accepts a
//! file (terrains, vehicles), [`Presets::resolve`] falls back to an existing
//! path, so the rule "built-in name first, then file" is the same for all.

use crate::error::{Error, Result};
use std::path::Path;

/// Built-in presets of one kind.
#[derive(Debug, Clone, Copy)]
pub struct Presets {
    /// What the presets are, for messages ("seat", "terrain preset").
    what: &'static str,
    /// Folder of the preset files in the repository, for provenance labels.
    dir: &'static str,
    /// (name, TOML text), in listing order.
    entries: &'static [(&'static str, &'static str)],
}

/// Where a name resolved to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Resolved<'a> {
    /// A built-in preset: its canonical name and TOML text.
    Builtin {
        name: &'static str,
        text: &'static str,
    },
    /// An existing file of that path.
    File(&'a Path),
}

impl Presets {
    /// A registry (compile-time table).
    pub const fn new(
        what: &'static str,
        dir: &'static str,
        entries: &'static [(&'static str, &'static str)],
    ) -> Presets {
        Presets { what, dir, entries }
    }

    /// Names in listing order.
    pub fn names(&self) -> Vec<&'static str> {
        self.entries.iter().map(|(n, _)| *n).collect()
    }

    /// The built-in preset `name` (trimmed, case-insensitive): its canonical
    /// name and TOML text.
    pub fn builtin(&self, name: &str) -> Option<(&'static str, &'static str)> {
        let key = name.trim();
        self.entries
            .iter()
            .find(|(n, _)| n.eq_ignore_ascii_case(key))
            .copied()
    }

    /// The repository path of a built-in preset, e.g. `terrain/asphalt.toml`.
    pub fn origin(&self, name: &str) -> String {
        format!("{}/{name}.toml", self.dir)
    }

    /// The built-in preset `name`, or [`Error::Unknown`] listing the names.
    ///
    /// # Errors
    /// [`Error::Unknown`].
    pub fn get(&self, name: &str) -> Result<(&'static str, &'static str)> {
        self.builtin(name).ok_or_else(|| self.unknown(name))
    }

    /// A built-in preset by name, else an existing file of that path.
    ///
    /// # Errors
    /// [`Error::Unknown`] listing the built-in names.
    pub fn resolve<'a>(&self, name: &'a str) -> Result<Resolved<'a>> {
        if let Some((name, text)) = self.builtin(name) {
            return Ok(Resolved::Builtin { name, text });
        }
        let p = Path::new(name);
        if p.is_file() {
            return Ok(Resolved::File(p));
        }
        Err(self.unknown(name))
    }

    fn unknown(&self, name: &str) -> Error {
        Error::Unknown {
            what: self.what.into(),
            name: name.into(),
            valid: self.names().iter().map(|s| s.to_string()).collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TABLE: Presets = Presets::new("thing", "things", &[("a-one", "x = 1"), ("b", "x = 2")]);

    #[test]
    fn lookup_is_trimmed_and_case_insensitive() {
        assert_eq!(TABLE.get(" A-One ").unwrap(), ("a-one", "x = 1"));
        assert_eq!(TABLE.get("b").unwrap().1, "x = 2");
        assert_eq!(TABLE.names(), vec!["a-one", "b"]);
        assert_eq!(TABLE.origin("b"), "things/b.toml");
    }

    #[test]
    fn unknown_lists_every_valid_name() {
        match TABLE.get("c") {
            Err(Error::Unknown { what, name, valid }) => {
                assert_eq!((what.as_str(), name.as_str()), ("thing", "c"));
                assert_eq!(valid, vec!["a-one".to_string(), "b".to_string()]);
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn resolve_prefers_builtin_then_file() {
        assert!(matches!(
            TABLE.resolve("B").unwrap(),
            Resolved::Builtin { name: "b", .. }
        ));
        let f = std::env::temp_dir().join(format!("wbv-presets-{}.toml", std::process::id()));
        crate::output::atomic_write_bytes(&f, b"x = 3").unwrap();
        let s = f.to_str().unwrap();
        assert_eq!(TABLE.resolve(s).unwrap(), Resolved::File(Path::new(s)));
        std::fs::remove_file(&f).unwrap();
        assert!(matches!(TABLE.resolve(s), Err(Error::Unknown { .. })));
    }
}
