//! The fused row parser (`wbv::signal::fast`) against the general one: on
//! every file of the test corpus and on generated comma, `;` with decimal
//! comma, tab and blank-separated logs with and without a time column, the
//! two must give the same samples (same f64 bits), the same rate, notes,
//! gaps (with their file lines) and row counts — or the same error, worded
//! and located alike. Odd lines (exponents, quotes, NaN, empty cells,
//! comments, blank lines, values beyond the bound) are placed after the
//! look-ahead so the fused parser is running when it meets them.
//! `RowParser::FusedParallel` (the back half of every large buffered slab
//! parsed in pieces on a helper thread) must give the same again, with the
//! odd line in either half.

use std::io::Write;
use std::path::{Path, PathBuf};
use wbv::signal::{Block, CsvOptions, CsvSource, RowParser, Source};

/// Everything a reader hands out, in comparable form.
#[derive(Debug, PartialEq)]
struct Outcome {
    rate_bits: u64,
    samples: [Vec<u64>; 3],
    rows: u64,
    notes: Vec<String>,
    gaps: String,
}

/// Read a whole file with one parser; the error as its full Debug text.
fn read(path: &Path, opts: &CsvOptions, parser: RowParser) -> (Result<Outcome, String>, u64) {
    let file = std::fs::File::open(path).unwrap();
    let mut src = match CsvSource::from_reader_with(path, Box::new(file), opts, parser) {
        Ok(s) => s,
        Err(e) => return (Err(format!("{e} | {e:?}")), 0),
    };
    let mut samples: [Vec<u64>; 3] = Default::default();
    let mut b = Block::default();
    loop {
        match src.next_block(&mut b) {
            Ok(true) => {
                for (a, out) in samples.iter_mut().enumerate() {
                    if b.present[a] {
                        out.extend(b.channels[a].iter().map(|v| v.to_bits()));
                    }
                }
            }
            Ok(false) => break,
            Err(e) => return (Err(format!("{e} | {e:?}")), src.fused_rows()),
        }
    }
    let fused = src.fused_rows();
    (
        Ok(Outcome {
            rate_bits: src.sample_rate().to_bits(),
            samples,
            rows: src.rows_read(),
            notes: src.reading_notes(),
            gaps: format!("{:?}", src.gaps()),
        }),
        fused,
    )
}

/// Same outcome with both parsers; returns the fused parser's row count.
#[track_caller]
fn same(path: &Path, opts: &CsvOptions) -> u64 {
    let (general, g_fused) = read(path, opts, RowParser::General);
    let (fused, n) = read(path, opts, RowParser::Fused);
    let (parallel, n_par) = read(path, opts, RowParser::FusedParallel);
    assert_eq!(g_fused, 0, "the general parser alone never fuses");
    assert_eq!(fused, general, "{} with {opts:?}", path.display());
    assert_eq!(
        parallel,
        general,
        "two threads: {} with {opts:?}",
        path.display()
    );
    assert_eq!(n_par, n, "two threads accept the same lines");
    n
}

fn option_sets() -> Vec<CsvOptions> {
    vec![
        CsvOptions::default(),
        CsvOptions {
            rate: Some(100.0),
            ..Default::default()
        },
        CsvOptions {
            rate: Some(500.0),
            ignore_time: true,
            ..Default::default()
        },
        CsvOptions {
            rate: Some(100.0),
            resample: true,
            ..Default::default()
        },
        CsvOptions {
            rate: Some(100.0),
            max_accel_m_s2: Some(1.0),
            no_unit_check: true,
            ..Default::default()
        },
    ]
}

#[test]
fn every_corpus_file_reads_alike() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus");
    let mut files = Vec::new();
    for sub in ["csv", "formats"] {
        for e in std::fs::read_dir(root.join(sub)).unwrap() {
            files.push(e.unwrap().path());
        }
    }
    files.sort();
    assert!(files.len() >= 15, "corpus missing: {files:?}");
    let mut fused = 0;
    for f in &files {
        for o in option_sets() {
            fused += same(f, &o);
        }
    }
    // negative control: the corpus does exercise the fused parser
    assert!(fused > 1000, "fused parser read only {fused} corpus rows");
}

/// A generated log: `n` rows, optional time column (`ms` or s), the
/// delimiter, decimal comma, and odd lines at given rows (a data line
/// replaces the row, a blank or comment line goes in before it).
struct Gen {
    delim: &'static str,
    comma: bool,
    time: Option<&'static str>,
    n: usize,
    odd: Vec<(usize, String)>,
    /// An unused column between y and z (the fused parser's straight-line
    /// path declines layouts with skipped columns, so without it the rows
    /// go through that path).
    other: bool,
    /// CR LF line ends.
    crlf: bool,
}

impl Gen {
    fn write(&self, dir: &Path, name: &str) -> PathBuf {
        let p = dir.join(name);
        let mut w = std::io::BufWriter::new(std::fs::File::create(&p).unwrap());
        let d = self.delim;
        writeln!(w, "# generated for tests/fast_parser.rs").unwrap();
        let other = if self.other {
            format!("other{d}")
        } else {
            String::new()
        };
        let head = match self.time {
            Some(t) => format!("{t}{d}acc_x[g]{d}acc_y{d}{other}acc_z"),
            None => format!("acc_x[g]{d}acc_y{d}{other}acc_z"),
        };
        let eol = if self.crlf { "\r\n" } else { "\n" };
        write!(w, "{head}{eol}").unwrap();
        let mut st = 0x2545_F491_4F6C_DD1Du64;
        for i in 0..self.n {
            if let Some((_, line)) = self.odd.iter().find(|(r, _)| *r == i) {
                write!(w, "{line}{eol}").unwrap();
                // a data line replaces the row; a blank or comment line is put in before it
                if !(line.trim().is_empty() || line.starts_with('#')) {
                    continue;
                }
            }
            st ^= st << 13;
            st ^= st >> 7;
            st ^= st << 17;
            let r = |k: u64| ((st >> k) % 200_000) as f64 / 100_000.0 - 1.0;
            let mut cells = vec![format!("{:.5}", 0.1 * r(3)), format!("{:.4}", r(11))];
            if self.other {
                cells.push(format!("{}", st % 7));
            }
            cells.push(format!("{:.6}", 9.81 + r(23)));
            let mut line = match self.time {
                Some(t) if t.contains("ms") => format!("{}{d}", 2 * i),
                Some(_) => format!("{:.3}{d}", i as f64 * 0.002),
                None => String::new(),
            };
            line.push_str(&cells.join(d));
            if self.comma {
                line = line.replace('.', ",");
            }
            write!(w, "{line}{eol}").unwrap();
        }
        w.flush().unwrap();
        p
    }
}

fn layouts() -> Vec<(&'static str, &'static str, bool)> {
    vec![
        ("comma", ",", false),
        ("semicolon", ";", true),
        ("tab", "\t", false),
        ("tabcomma", "\t", true),
        ("blanks", "  ", false),
    ]
}

#[test]
fn generated_layouts_read_alike_with_and_without_time() {
    let dir = tempfile::tempdir().unwrap();
    let rate = CsvOptions {
        rate: Some(500.0),
        ..Default::default()
    };
    for (name, d, comma) in layouts() {
        for time in [None, Some("time_ms"), Some("time")] {
            for (other, crlf) in [(true, false), (false, false), (false, true)] {
                let g = Gen {
                    delim: d,
                    comma,
                    time,
                    n: 5000,
                    odd: vec![(1800, String::new()), (2500, "# a comment".into())],
                    other,
                    crlf,
                };
                let p = g.write(dir.path(), &format!("{name}.txt"));
                let n = same(&p, &rate);
                // every row but the detection's first one goes through the fused parser
                assert_eq!(n, 4999, "{name} {time:?} other={other} crlf={crlf}");
            }
        }
    }
}

/// The odd lines a log can have, each at row 3000 (after the look-ahead).
/// Odd lines to put at data row `row` (time column in ms: 2 ms steps).
fn odd_lines(d: &str, comma: bool, time: bool, row: usize) -> Vec<(&'static str, String)> {
    let t_ms = 2 * row;
    let t = if time {
        format!("{t_ms}{d}")
    } else {
        String::new()
    };
    let dec = |s: &str| if comma { s.replace('.', ",") } else { s.into() };
    let mut v = vec![
        (
            "exponent",
            format!("{t}{}", dec(&format!("1.5e-2{d}0.1{d}3{d}9.81"))),
        ),
        (
            "nan",
            format!("{t}{}", dec(&format!("NaN{d}0.1{d}3{d}9.81"))),
        ),
        (
            "inf",
            format!("{t}{}", dec(&format!("0.0{d}-inf{d}3{d}9.81"))),
        ),
        (
            "text",
            format!("{t}{}", dec(&format!("0.0{d}abc{d}3{d}9.81"))),
        ),
        (
            "beyond the bound",
            format!("{t}{}", dec(&format!("60.0{d}0.1{d}3{d}9.81"))),
        ),
        ("truncated", format!("{t}{}", dec(&format!("0.0{d}0.1")))),
        (
            "long mantissa",
            format!(
                "{t}{}",
                dec(&format!("0.0{d}0.12345678901234567891{d}3{d}9.81"))
            ),
        ),
        (
            "plus sign",
            format!("{t}{}", dec(&format!("+0.5{d}-.25{d}3{d}9.81"))),
        ),
        (
            "padded",
            format!("{t}{}", dec(&format!(" 0.5 {d} 0.25 {d}3{d} 9.81 "))),
        ),
        (
            "trailing text",
            format!("{t}{}", dec(&format!("0.5{d}0.25{d}3{d}9.81 # note"))),
        ),
    ];
    if d != "  " {
        v.push((
            "empty cell",
            format!("{t}{}", dec(&format!("0.0{d}{d}3{d}9.81"))),
        ));
        v.push((
            "quoted",
            format!("{t}{}", dec(&format!("\"0.5\"{d}0.1{d}3{d}9.81"))),
        ));
        v.push((
            "quoted skip",
            format!("{t}{}", dec(&format!("0.5{d}0.1{d}\"3{d}4\"{d}9.81"))),
        ));
        v.push((
            "extra fields",
            format!("{t}{}", dec(&format!("0.5{d}0.1{d}3{d}9.81{d}x{d}\"y\""))),
        ));
    }
    if time {
        v.push((
            "time backwards",
            format!("10{d}{}", dec(&format!("0.5{d}0.1{d}3{d}9.81"))),
        ));
        v.push((
            "time jump",
            format!("{}{d}{}", t_ms + 100, dec(&format!("0.5{d}0.1{d}3{d}9.81"))),
        ));
        v.push((
            "time exponent",
            format!(
                "{}e3{d}{}",
                t_ms as f64 / 1000.0,
                dec(&format!("0.5{d}0.1{d}3{d}9.81"))
            ),
        ));
    }
    v
}

#[test]
fn odd_lines_mid_file_give_the_same_rows_or_the_same_error() {
    let dir = tempfile::tempdir().unwrap();
    let mut errors = 0;
    for (name, d, comma) in layouts() {
        for time in [false, true] {
            // after the look-ahead (1024 rows), the buffered slab is rows
            // 1024..4000: row 3000 is in its back half (parsed on the
            // helper thread by `RowParser::FusedParallel`), row 1500 in the first
            // with the unused column (byte-by-byte scan), and without it,
            // CR LF (straight-line path; odd lines then have an extra cell)
            for (((what, line), at_row), other) in [3000, 1500]
                .into_iter()
                .flat_map(|row| {
                    odd_lines(d, comma, time, row)
                        .into_iter()
                        .map(move |o| (o, row))
                })
                .flat_map(|o| [(o.clone(), true), (o, false)])
            {
                let g = Gen {
                    delim: d,
                    comma,
                    time: time.then_some("time_ms"),
                    n: 4000,
                    odd: vec![(at_row, line)],
                    other,
                    crlf: !other,
                };
                let p = g.write(dir.path(), "odd.txt");
                for o in [
                    CsvOptions {
                        rate: Some(500.0),
                        ..Default::default()
                    },
                    CsvOptions {
                        rate: Some(500.0),
                        resample: true,
                        ..Default::default()
                    },
                ] {
                    let (general, _) = read(&p, &o, RowParser::General);
                    let (fused, n) = read(&p, &o, RowParser::Fused);
                    assert_eq!(
                        read(&p, &o, RowParser::FusedParallel).0,
                        general,
                        "two threads"
                    );
                    let (parallel, n_par) = read(&p, &o, RowParser::FusedParallel);
                    assert_eq!(fused, general, "{name} time={time} {what} {o:?}");
                    assert_eq!(
                        parallel, general,
                        "two threads: {name} time={time} {what} at {at_row} {o:?}"
                    );
                    assert_eq!(n_par, n, "{name} {what} at {at_row}");
                    assert!(n as usize > at_row - 1000, "{name} {what}: fused {n}");
                    if let Err(e) = &general {
                        errors += 1;
                        // located at the odd line (file line = row + 3), or
                        // for a time jump resampled across, the row after it
                        let at = if what == "time jump" && o.resample {
                            at_row + 4
                        } else {
                            at_row + 3
                        };
                        assert!(e.contains(&format!("line: {at},")), "{what}: {e}");
                    }
                }
            }
        }
    }
    // negative control: most odd lines are errors, so messages were compared
    assert!(errors > 40, "only {errors} errors compared");
}

#[test]
fn resampled_gaps_keep_their_file_lines() {
    let dir = tempfile::tempdir().unwrap();
    // a 5-step gap at row 3000 and another at 3500, with a comment and a blank line before
    let mut odd = vec![(2990, "# comment".to_string()), (2995, String::new())];
    for (row, skip) in [(3000usize, 5usize), (3500, 8)] {
        odd.push((row, format!("{},0.1,0.2,3,9.81", 2 * (row + skip))));
    }
    let g = Gen {
        other: true,
        crlf: false,
        delim: ",",
        comma: false,
        time: Some("time_ms"),
        n: 4000,
        odd,
    };
    // rows after each gap continue from its time
    let p = g.write(dir.path(), "gaps.csv");
    let text = std::fs::read_to_string(&p).unwrap();
    let mut out = String::new();
    let mut shift = 0usize;
    let mut row = 0usize;
    for (i, line) in text.lines().enumerate() {
        match line.split_once(',') {
            Some((t, rest)) if i >= 2 => {
                let t: usize = t.parse().unwrap();
                match row {
                    3000 => shift = 5,
                    3500 => shift = 8,
                    _ => out.push_str(&format!("{},{rest}\n", t + 2 * shift)),
                }
                if row == 3000 || row == 3500 {
                    out.push_str(line);
                    out.push('\n');
                }
                row += 1;
            }
            _ => {
                out.push_str(line);
                out.push('\n');
            }
        }
    }
    std::fs::write(&p, out).unwrap();
    let o = CsvOptions {
        rate: Some(500.0),
        resample: true,
        ..Default::default()
    };
    let (general, _) = read(&p, &o, RowParser::General);
    let (fused, n) = read(&p, &o, RowParser::Fused);
    assert_eq!(fused, general);
    assert!(n > 3900, "fused {n}");
    let gaps = general.unwrap().gaps;
    // file line = row + 3 (comment, header) + 2 (comment and blank line put in)
    assert!(gaps.contains("(3005,") && gaps.contains("(3505,"), "{gaps}");
}
