//! Time columns of logs: numeric stamps in s, ms, us or ns, and calendar
//! date-times (ISO 8601, `2024-05-01T10:00:00.000Z`, or with a space,
//! `2024-05-01 10:00:00.000`, as data loggers and spreadsheets write them).
//!
//! Date-times become seconds since 1970-01-01 (proleptic Gregorian calendar,
//! ISO 8601:2019 4.3.4); an offset (`Z`, `+02:00`, `-0500`) is applied, a
//! stamp without one is read as it stands (local time; a daylight-saving
//! jump then shows up as a gap or a time reversal, both reported).

use crate::error::{Error, Result};

/// Units of a numeric time column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimeUnit {
    Seconds,
    Milliseconds,
    Microseconds,
    Nanoseconds,
}

impl TimeUnit {
    /// Factor converting a value in these units to seconds.
    pub fn to_s(self) -> f64 {
        match self {
            TimeUnit::Seconds => 1.0,
            TimeUnit::Milliseconds => 1e-3,
            TimeUnit::Microseconds => 1e-6,
            TimeUnit::Nanoseconds => 1e-9,
        }
    }

    /// Canonical spelling (`s`, `ms`, `us`, `ns`).
    pub fn name(self) -> &'static str {
        match self {
            TimeUnit::Seconds => "s",
            TimeUnit::Milliseconds => "ms",
            TimeUnit::Microseconds => "us",
            TimeUnit::Nanoseconds => "ns",
        }
    }

    /// Parse a unit (`s`, `sec`, `seconds`, `ms`, `msec`, `us`, `µs`, `ns`, ...).
    pub fn parse(s: &str) -> Option<TimeUnit> {
        let n = s.trim().to_ascii_lowercase().replace(['µ', 'μ'], "u");
        match n.as_str() {
            "s" | "sec" | "secs" | "second" | "seconds" => Some(TimeUnit::Seconds),
            "ms" | "msec" | "millis" | "milliseconds" => Some(TimeUnit::Milliseconds),
            "us" | "usec" | "micros" | "microseconds" => Some(TimeUnit::Microseconds),
            "ns" | "nsec" | "nanos" | "nanoseconds" => Some(TimeUnit::Nanoseconds),
            _ => None,
        }
    }
}

impl std::str::FromStr for TimeUnit {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        TimeUnit::parse(s).ok_or_else(|| Error::Unknown {
            what: "time units".into(),
            name: s.into(),
            valid: vec!["s".into(), "ms".into(), "us".into(), "ns".into()],
        })
    }
}

/// How the cells of a time column are read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimeFormat {
    /// A number in the given units.
    Numeric(TimeUnit),
    /// A calendar date and time of day.
    DateTime,
    /// A time of day `hh:mm:ss[.fff]` (seconds since midnight; crossing
    /// midnight reads as a time reversal and is reported).
    TimeOfDay,
}

impl TimeFormat {
    /// Short description for notes (`s`, `ms`, `date-time`).
    pub fn name(self) -> &'static str {
        match self {
            TimeFormat::Numeric(u) => u.name(),
            TimeFormat::DateTime => "date-time",
            TimeFormat::TimeOfDay => "time of day",
        }
    }
}

/// Days from 1970-01-01 to the civil date (Hinnant's `days_from_civil`).
fn days_from_civil(y: i64, m: u32, d: u32) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (m as i64 + 9) % 12;
    let doy = (153 * mp + 2) / 5 + d as i64 - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

fn digits(s: &[u8], n: usize) -> Option<u32> {
    if s.len() < n || !s[..n].iter().all(u8::is_ascii_digit) {
        return None;
    }
    Some(s[..n].iter().fold(0, |v, &c| v * 10 + (c - b'0') as u32))
}

/// Parse `hh:mm:ss[.fff]` into seconds since midnight; `None` otherwise.
pub fn parse_time_of_day(s: &[u8]) -> Option<f64> {
    let h = digits(s, 2)?;
    if s.get(2) != Some(&b':') {
        return None;
    }
    let m = digits(&s[3..], 2)?;
    if s.get(5) != Some(&b':') {
        return None;
    }
    let sec = digits(&s[6..], 2)?;
    let mut v = sec as f64;
    let rest = &s[8..];
    match rest {
        [] => {}
        [b'.' | b',', f @ ..] if !f.is_empty() && f.len() <= 9 => {
            v += digits(f, f.len())? as f64 / 10f64.powi(f.len() as i32);
        }
        _ => return None,
    }
    if h > 23 || m > 59 || v >= 61.0 {
        return None;
    }
    Some(h as f64 * 3600.0 + m as f64 * 60.0 + v)
}

/// Parse `YYYY-MM-DD[T| ]hh:mm[:ss[.fff]][Z|±hh[:]mm]` into seconds since
/// 1970-01-01 (UTC when an offset is given). Also accepts `/` as the date
/// separator (`2024/05/01 10:00:00`). `None` if `s` is not such a stamp.
pub fn parse_datetime(s: &[u8]) -> Option<f64> {
    let y = digits(s, 4)?;
    let sep = *s.get(4)?;
    if !(sep == b'-' || sep == b'/') || s.get(7) != Some(&sep) {
        return None;
    }
    let mo = digits(&s[5..], 2)?;
    let d = digits(&s[8..], 2)?;
    if !(1..=12).contains(&mo) || !(1..=31).contains(&d) {
        return None;
    }
    let rest = &s[10..];
    let (&t, rest) = rest.split_first()?;
    if !(t == b'T' || t == b' ') {
        return None;
    }
    let h = digits(rest, 2)?;
    if rest.get(2) != Some(&b':') {
        return None;
    }
    let mi = digits(&rest[3..], 2)?;
    let mut i = 5;
    let mut sec = 0.0;
    if rest.get(i) == Some(&b':') {
        let ss = digits(&rest[i + 1..], 2)?;
        i += 3;
        sec = ss as f64;
        if matches!(rest.get(i), Some(b'.') | Some(b',')) {
            let start = i + 1;
            let mut j = start;
            while j < rest.len() && rest[j].is_ascii_digit() {
                j += 1;
            }
            if j == start || j - start > 9 {
                return None;
            }
            let frac = digits(&rest[start..], j - start)? as f64;
            sec += frac / 10f64.powi((j - start) as i32);
            i = j;
        }
    }
    if h > 23 || mi > 59 || sec >= 61.0 {
        return None;
    }
    let offset = match &rest[i..] {
        [] => 0,
        [b'Z'] | [b'z'] => 0,
        [sign @ (b'+' | b'-'), tz @ ..] => {
            let oh = digits(tz, 2)? as i64;
            let om = match &tz[2..] {
                [] => 0,
                [b':', m @ ..] if m.len() == 2 => digits(m, 2)? as i64,
                m if m.len() == 2 => digits(m, 2)? as i64,
                _ => return None,
            };
            let o = oh * 3600 + om * 60;
            if *sign == b'+' {
                o
            } else {
                -o
            }
        }
        _ => return None,
    };
    let days = days_from_civil(y as i64, mo, d);
    let whole = days * 86_400 + h as i64 * 3600 + mi as i64 * 60 - offset;
    Some(whole as f64 + sec)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn datetimes() {
        // 2024-05-01T00:00:00Z = 1714521600 (date -u -d 2024-05-01 +%s)
        assert_eq!(
            parse_datetime(b"2024-05-01T00:00:00Z"),
            Some(1_714_521_600.0)
        );
        assert_eq!(
            parse_datetime(b"2024-05-01 10:00:00.250"),
            Some(1_714_521_600.0 + 36_000.25)
        );
        assert_eq!(
            parse_datetime(b"2024-05-01T12:00:00+02:00"),
            Some(1_714_521_600.0 + 36_000.0)
        );
        assert_eq!(
            parse_datetime(b"2024/05/01 10:00"),
            Some(1_714_521_600.0 + 36_000.0)
        );
        assert_eq!(parse_datetime(b"1970-01-01T00:00:00"), Some(0.0));
        // 2000-03-01 (leap year 2000): 951868800
        assert_eq!(parse_datetime(b"2000-03-01T00:00:00"), Some(951_868_800.0));
        for bad in [
            &b"2024-13-01 10:00"[..],
            b"2024-05-01",
            b"10:00:00",
            b"0.002",
            b"2024-05-01 25:00",
            b"2024-05-01 10:00:00.1234567890",
            b"2024-05-01 10:00:00 junk",
        ] {
            assert_eq!(
                parse_datetime(bad),
                None,
                "{}",
                String::from_utf8_lossy(bad)
            );
        }
    }

    #[test]
    fn times_of_day() {
        assert_eq!(parse_time_of_day(b"10:00:00.002"), Some(36_000.002));
        assert_eq!(parse_time_of_day(b"00:00:01"), Some(1.0));
        assert_eq!(parse_time_of_day(b"10:00"), None);
        assert_eq!(parse_time_of_day(b"1.5"), None);
    }

    #[test]
    fn time_units() {
        assert_eq!(TimeUnit::parse("ms"), Some(TimeUnit::Milliseconds));
        assert_eq!(TimeUnit::parse("µs"), Some(TimeUnit::Microseconds));
        assert_eq!(TimeUnit::parse("Seconds"), Some(TimeUnit::Seconds));
        assert_eq!(TimeUnit::parse("h"), None);
    }
}
