//! Low-level text scanning for the log reader: a line reader over a reused
//! buffer, a delimiter splitter (with RFC 4180 quotes) and a fast decimal
//! parser. Kept separate so the hot loop of [`super::csv`] does no allocation.

use std::io::Read;

/// Longest accepted line, bytes (a longer one is reported, not buffered).
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// Reads lines (without the `\n` / `\r\n`) from a byte stream into a reused buffer.
pub struct LineReader {
    inner: Box<dyn Read + Send>,
    buf: Vec<u8>,
    start: usize,
    end: usize,
    eof: bool,
    line_no: u64,
}

/// Outcome of [`LineReader::next_line`] failing.
#[derive(Debug)]
pub enum LineError {
    Io(std::io::Error),
    /// Line number and the limit.
    TooLong(u64),
}

impl LineReader {
    /// Wrap a reader.
    pub fn new(inner: Box<dyn Read + Send>) -> Self {
        LineReader {
            inner,
            buf: vec![0; 1 << 20],
            start: 0,
            end: 0,
            eof: false,
            line_no: 0,
        }
    }

    /// 1-based number of the line last returned.
    pub fn line_no(&self) -> u64 {
        self.line_no
    }

    /// Every complete line now buffered, as one slice that ends just after
    /// a `\n`, with the number of its first line; `None` when the buffer
    /// holds no complete line (then [`LineReader::next_line`] reads on).
    /// Nothing is consumed: call [`LineReader::consume`] with what was used.
    /// Lines keep their `\r` and may exceed [`MAX_LINE_BYTES`]; a caller
    /// leaves such a line to `next_line`, which reports it.
    pub fn buffered_lines(&self) -> Option<(u64, &[u8])> {
        let data = &self.buf[self.start..self.end];
        let last = memchr::memrchr(b'\n', data)?;
        Some((self.line_no + 1, &data[..=last]))
    }

    /// Mark the first `bytes` of [`LineReader::buffered_lines`] (`lines`
    /// whole lines) as read.
    ///
    /// # Panics
    /// If `bytes` is more than is buffered (a contract break).
    pub fn consume(&mut self, bytes: usize, lines: u64) {
        assert!(
            self.start + bytes <= self.end,
            "LineReader::consume past the buffer"
        );
        self.start += bytes;
        self.line_no += lines;
    }

    /// The next line with its 1-based number, or `None` at the end of the input.
    pub fn next_line(&mut self) -> Result<Option<(u64, &[u8])>, LineError> {
        let mut scan_from = self.start;
        loop {
            if let Some(pos) = memchr::memchr(b'\n', &self.buf[scan_from..self.end]) {
                let nl = scan_from + pos;
                let s = self.start;
                self.start = nl + 1;
                self.line_no += 1;
                let mut e = nl;
                if e > s && self.buf[e - 1] == b'\r' {
                    e -= 1;
                }
                if e - s > MAX_LINE_BYTES {
                    return Err(LineError::TooLong(self.line_no));
                }
                return Ok(Some((self.line_no, &self.buf[s..e])));
            }
            if self.eof {
                if self.start < self.end {
                    let s = self.start;
                    let mut e = self.end;
                    self.start = self.end;
                    self.line_no += 1;
                    if self.buf[e - 1] == b'\r' {
                        e -= 1;
                    }
                    if e - s > MAX_LINE_BYTES {
                        return Err(LineError::TooLong(self.line_no));
                    }
                    return Ok(Some((self.line_no, &self.buf[s..e])));
                }
                return Ok(None);
            }
            // need more data: compact, grow if a single line fills the buffer
            // (the limit is on the line's content: a pending `\r` may be
            // the start of its `\r\n`)
            let pending = self.end - self.start;
            if pending > MAX_LINE_BYTES + 1 {
                return Err(LineError::TooLong(self.line_no + 1));
            }
            if self.start > 0 {
                self.buf.copy_within(self.start..self.end, 0);
                self.start = 0;
                self.end = pending;
            }
            if self.end == self.buf.len() {
                let n = (self.buf.len() * 2).min(MAX_LINE_BYTES + 2);
                if n <= self.buf.len() {
                    return Err(LineError::TooLong(self.line_no + 1));
                }
                self.buf.resize(n, 0);
            }
            scan_from = self.end;
            let n = loop {
                match self.inner.read(&mut self.buf[self.end..]) {
                    Ok(n) => break n,
                    Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                    Err(e) => return Err(LineError::Io(e)),
                }
            };
            if n == 0 {
                self.eof = true;
            }
            self.end += n;
        }
    }
}

/// Split `line` at `delim` into `fields` (byte ranges, trimmed of spaces).
/// Double-quoted fields may contain the delimiter; `""` inside quotes is a
/// quote. Ranges of quoted fields exclude the quotes (an escaped quote stays
/// doubled, which only matters for header text).
pub fn split_fields(line: &[u8], delim: u8, fields: &mut Vec<(usize, usize)>) {
    fields.clear();
    if !line.contains(&b'"') {
        let mut s = 0;
        for (i, &b) in line.iter().enumerate() {
            if b == delim {
                fields.push(trim_range(line, s, i));
                s = i + 1;
            }
        }
        fields.push(trim_range(line, s, line.len()));
        return;
    }
    let mut i = 0;
    let n = line.len();
    loop {
        while i < n && (line[i] == b' ' || line[i] == b'\t') && line[i] != delim {
            i += 1;
        }
        if i < n && line[i] == b'"' {
            let s = i + 1;
            i += 1;
            while i < n {
                if line[i] == b'"' {
                    if i + 1 < n && line[i + 1] == b'"' {
                        i += 2;
                        continue;
                    }
                    break;
                }
                i += 1;
            }
            let e = i.min(n);
            fields.push((s, e));
            // skip to the delimiter
            while i < n && line[i] != delim {
                i += 1;
            }
        } else {
            let s = i;
            while i < n && line[i] != delim {
                i += 1;
            }
            fields.push(trim_range(line, s, i));
        }
        if i >= n {
            break;
        }
        i += 1; // past the delimiter
        if i == n {
            fields.push((n, n));
            break;
        }
    }
}

fn trim_range(line: &[u8], mut s: usize, mut e: usize) -> (usize, usize) {
    while s < e && line[s].is_ascii_whitespace() {
        s += 1;
    }
    while e > s && line[e - 1].is_ascii_whitespace() {
        e -= 1;
    }
    (s, e)
}

/// Powers of ten exactly representable in f64.
pub(crate) const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// Parse a decimal number. `decimal_comma` accepts `,` as the decimal mark.
///
/// Fast path (Clinger 1990): for `[+-]digits[.digits]` with at most 19
/// significant digits whose integer mantissa m < 2^53 and at most 22
/// fraction digits, `m / 10^k` is one correctly rounded IEEE division of two
/// exact values, so the result equals the correctly rounded decimal value.
/// Everything else (exponents, long mantissas, `inf`, `nan`) goes through
/// `str::parse::<f64>`, which is correctly rounded too.
pub fn parse_f64(s: &[u8], decimal_comma: bool) -> Option<f64> {
    if s.is_empty() {
        return None;
    }
    let mut i = 0;
    let neg = match s[0] {
        b'-' => {
            i = 1;
            true
        }
        b'+' => {
            i = 1;
            false
        }
        _ => false,
    };
    let mut m: u64 = 0;
    let mut digits = 0u32;
    let mut frac = 0usize;
    let mut seen_point = false;
    let mut any_digit = false;
    while i < s.len() {
        let c = s[i];
        if c.is_ascii_digit() {
            any_digit = true;
            if digits < 19 {
                m = m * 10 + (c - b'0') as u64;
                if m != 0 {
                    digits += 1;
                }
                if seen_point {
                    frac += 1;
                }
            } else {
                return slow(s, decimal_comma);
            }
        } else if (c == b'.' || (decimal_comma && c == b',')) && !seen_point {
            seen_point = true;
        } else {
            return slow(s, decimal_comma);
        }
        i += 1;
    }
    if !any_digit {
        return None;
    }
    if m < (1u64 << 53) && frac < POW10.len() {
        return Some(clinger(m, frac, neg));
    }
    slow(s, decimal_comma)
}

/// `±m / 10^frac` for a mantissa `m < 2^53` and `frac < 23` (Clinger 1990's
/// fast path: one correctly rounded IEEE division of two exact values, so
/// the correctly rounded decimal value). The one conversion step of the
/// general parser and the fused one ([`super::fast`]), so both give the
/// same bits. The sign comes from a multiplication by `-1.0` or `1.0`
/// (exact, so exactly `-v`, also for -0), without a branch on it.
///
/// # Panics
/// If `frac` is 23 or more (callers check).
#[inline(always)]
pub(crate) fn clinger(m: u64, frac: usize, neg: bool) -> f64 {
    debug_assert!(m < (1u64 << 53));
    // m < 2^53 converts exactly through i64 (one instruction; the u64
    // conversion of the x86-64 baseline is a four-instruction sequence)
    let v = (m as i64) as f64 / POW10[frac];
    // the sign bit set by xor (v >= 0, so the same bits as -v, -0 included):
    // LLVM turned the earlier `v * (+-1.0)` into a branch on the sign,
    // mispredicted on half the samples of a vibration signal
    f64::from_bits(v.to_bits() ^ (u64::from(neg) << 63))
}

fn slow(s: &[u8], decimal_comma: bool) -> Option<f64> {
    let text = std::str::from_utf8(s).ok()?;
    if decimal_comma && text.contains(',') {
        text.replace(',', ".").parse().ok()
    } else {
        text.parse().ok()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_parse_matches_std() {
        let cases = [
            "0",
            "-0",
            "1",
            "-1.5",
            "0.1",
            "0.3",
            "123.456",
            "9.80665",
            "-0.000001",
            "1e-3",
            "2.5E2",
            "+4",
            "12345678901234567890",
            "0.12345678901234567890123",
            "inf",
            "-inf",
            "NaN",
            "1.7976931348623157e308",
        ];
        for c in cases {
            let a = parse_f64(c.as_bytes(), false);
            let b: Option<f64> = c.parse().ok();
            match (a, b) {
                (Some(a), Some(b)) if a.is_nan() => assert!(b.is_nan(), "{c}"),
                (a, b) => assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "{c}"),
            }
        }
        assert_eq!(parse_f64(b"0,125", true), Some(0.125));
        assert_eq!(parse_f64(b"0,125", false), None);
        for bad in ["", "-", ".", "abc", "1.2.3", "1,5"] {
            assert_eq!(parse_f64(bad.as_bytes(), false), None, "{bad}");
        }
        // exhaustive-ish: many short decimals round-trip bit-exactly
        for i in 0..20000u64 {
            let s = format!("{}.{:05}", i / 7, (i * 7919) % 100000);
            assert_eq!(
                parse_f64(s.as_bytes(), false).unwrap().to_bits(),
                s.parse::<f64>().unwrap().to_bits(),
                "{s}"
            );
        }
    }

    #[test]
    fn split_plain_and_quoted() {
        let mut f = Vec::new();
        let line = b" a , b,,c ";
        split_fields(line, b',', &mut f);
        let got: Vec<&[u8]> = f.iter().map(|&(s, e)| &line[s..e]).collect();
        assert_eq!(got, vec![&b"a"[..], b"b", b"", b"c"]);
        let line = br#""x, [g]",2,"3""""#;
        split_fields(line, b',', &mut f);
        let got: Vec<&[u8]> = f.iter().map(|&(s, e)| &line[s..e]).collect();
        assert_eq!(got, vec![&b"x, [g]"[..], b"2", b"3\"\""]);
        let line = b"1,2,";
        split_fields(line, b',', &mut f);
        assert_eq!(f.len(), 3);
    }

    #[test]
    fn lines_crlf_and_long() {
        let text = b"a\r\nb\n\nlast".to_vec();
        let mut r = LineReader::new(Box::new(std::io::Cursor::new(text)));
        let mut got = Vec::new();
        while let Some((_, l)) = r.next_line().unwrap() {
            got.push(l.to_vec());
        }
        assert_eq!(
            got,
            vec![b"a".to_vec(), b"b".to_vec(), b"".to_vec(), b"last".to_vec()]
        );
        // The limit does not depend on how the bytes arrive: a line of
        // exactly MAX_LINE_BYTES (+ \r\n) is accepted, one byte more is not,
        // whether read whole or one byte at a time.
        struct OneByte(std::io::Cursor<Vec<u8>>);
        impl Read for OneByte {
            fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
                let n = buf.len().min(1);
                self.0.read(&mut buf[..n])
            }
        }
        for (len, ok) in [(MAX_LINE_BYTES, true), (MAX_LINE_BYTES + 1, false)] {
            let mut text = vec![b'7'; len];
            text.extend_from_slice(b"\r\nx\n");
            for one in [false, true] {
                let c = std::io::Cursor::new(text.clone());
                let mut r = if one {
                    LineReader::new(Box::new(OneByte(c)))
                } else {
                    LineReader::new(Box::new(c))
                };
                match r.next_line() {
                    Ok(Some((1, l))) => assert!(ok && l.len() == len, "{len} {one}"),
                    Err(LineError::TooLong(1)) => assert!(!ok, "{len} {one}"),
                    other => panic!("{len} {one}: {:?}", other.map(|o| o.map(|l| l.0))),
                }
            }
        }
        let long = vec![b'1'; MAX_LINE_BYTES + 10];
        let mut r = LineReader::new(Box::new(std::io::Cursor::new(long)));
        assert!(matches!(r.next_line(), Err(LineError::TooLong(1))));
    }
}
