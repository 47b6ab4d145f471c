//! Text encoding of a log: UTF-8 (with or without byte order mark) passes
//! through; UTF-16 LE/BE with a byte order mark (what spreadsheet programs
//! write as "Unicode text") is transcoded to UTF-8 on the fly, in a fixed
//! buffer. UTF-16 without a mark and UTF-32 are recognised and refused with
//! the encoding named (The Unicode Standard 15.0, 3.10 and 23.8).

use crate::error::{Error, Fix, Result};
use std::io::Read;
use std::path::Path;

/// Encoding of the input as detected from its first bytes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Encoding {
    Utf8,
    Utf16Le,
    Utf16Be,
}

impl Encoding {
    /// Name for notes (`UTF-8`, `UTF-16LE`, `UTF-16BE`).
    pub fn name(self) -> &'static str {
        match self {
            Encoding::Utf8 => "UTF-8",
            Encoding::Utf16Le => "UTF-16LE",
            Encoding::Utf16Be => "UTF-16BE",
        }
    }
}

fn read_up_to_once(r: &mut dyn Read, buf: &mut [u8]) -> std::io::Result<usize> {
    loop {
        match r.read(buf) {
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            other => return other,
        }
    }
}

/// Sniff the encoding and return a reader yielding UTF-8 (a UTF-8 BOM is
/// left in place; the header reader strips it).
///
/// # Errors
/// [`Error::Io`] on a read failure; [`Error::Input`] (with
/// [`Fix::ResaveUtf8`]) for UTF-32 or BOM-less UTF-16.
pub fn decode(
    path: &Path,
    mut inner: Box<dyn Read + Send>,
) -> Result<(Box<dyn Read + Send>, Encoding)> {
    // one buffer-sized read (repeated only until 4 bytes are in), so a
    // reader handing out whole lines is not asked for tiny pieces
    let mut buf = vec![0u8; 8192];
    let mut n = 0;
    while n < 4 {
        let k = read_up_to_once(&mut inner, &mut buf[n..]).map_err(|e| Error::io(path, e))?;
        if k == 0 {
            break;
        }
        n += k;
    }
    buf.truncate(n);
    let mut h4 = [0u8; 4];
    h4[..n.min(4)].copy_from_slice(&buf[..n.min(4)]);
    let head = &h4[..n.min(4)];
    let refuse = |enc: &str| {
        Error::Input {
            path: Some(path.to_path_buf()),
            message: format!(
                "the file is {enc} text; only UTF-8 and UTF-16 with a byte order mark are read"
            ),
        }
        .with_fixes(vec![Fix::ResaveUtf8])
    };
    if head.starts_with(&[0xFF, 0xFE, 0, 0]) {
        return Err(refuse("UTF-32LE"));
    }
    if head.starts_with(&[0, 0, 0xFE, 0xFF]) {
        return Err(refuse("UTF-32BE"));
    }
    let rest = std::io::Cursor::new(buf).chain(inner);
    if head.starts_with(&[0xFF, 0xFE]) {
        return Ok((
            Box::new(Utf16::new(Box::new(rest), false, 2)),
            Encoding::Utf16Le,
        ));
    }
    if head.starts_with(&[0xFE, 0xFF]) {
        return Ok((
            Box::new(Utf16::new(Box::new(rest), true, 2)),
            Encoding::Utf16Be,
        ));
    }
    if n >= 4 && head[1] == 0 && head[3] == 0 && head[0] != 0 {
        return Err(refuse("UTF-16LE (no byte order mark)"));
    }
    if n >= 4 && head[0] == 0 && head[2] == 0 && head[1] != 0 {
        return Err(refuse("UTF-16BE (no byte order mark)"));
    }
    Ok((Box::new(rest), Encoding::Utf8))
}

/// UTF-16 to UTF-8 transcoder over fixed buffers. An unpaired surrogate
/// becomes U+FFFD (it can only sit in text, where the reader reports it as
/// a non-numeric cell).
struct Utf16 {
    inner: Box<dyn Read + Send>,
    big_endian: bool,
    /// Bytes still to skip (the byte order mark).
    skip: usize,
    input: Vec<u8>,
    in_len: usize,
    out: Vec<u8>,
    out_pos: usize,
    high: Option<u16>,
    eof: bool,
}

impl Utf16 {
    fn new(inner: Box<dyn Read + Send>, big_endian: bool, skip: usize) -> Self {
        Utf16 {
            inner,
            big_endian,
            skip,
            input: vec![0; 1 << 16],
            in_len: 0,
            out: Vec::with_capacity(1 << 17),
            out_pos: 0,
            high: None,
            eof: false,
        }
    }

    fn push_char(&mut self, c: char) {
        let mut b = [0u8; 4];
        self.out.extend_from_slice(c.encode_utf8(&mut b).as_bytes());
    }

    fn refill(&mut self) -> std::io::Result<()> {
        self.out.clear();
        self.out_pos = 0;
        while self.out.is_empty() && !self.eof {
            let k = loop {
                match self.inner.read(&mut self.input[self.in_len..]) {
                    Ok(k) => break k,
                    Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                    Err(e) => return Err(e),
                }
            };
            if k == 0 {
                self.eof = true;
            }
            self.in_len += k;
            let mut i = self.skip.min(self.in_len);
            self.skip -= i;
            while i + 1 < self.in_len {
                let (a, b) = (self.input[i], self.input[i + 1]);
                let u = if self.big_endian {
                    u16::from_be_bytes([a, b])
                } else {
                    u16::from_le_bytes([a, b])
                };
                i += 2;
                match (self.high.take(), u) {
                    (Some(h), 0xDC00..=0xDFFF) => {
                        let c = 0x10000 + (((h as u32) - 0xD800) << 10) + (u as u32 - 0xDC00);
                        self.push_char(char::from_u32(c).unwrap_or('\u{FFFD}'));
                    }
                    (h, 0xD800..=0xDBFF) => {
                        if h.is_some() {
                            self.push_char('\u{FFFD}');
                        }
                        self.high = Some(u);
                    }
                    (h, _) => {
                        if h.is_some() {
                            self.push_char('\u{FFFD}');
                        }
                        self.push_char(char::from_u32(u as u32).unwrap_or('\u{FFFD}'));
                    }
                }
            }
            self.input.copy_within(i..self.in_len, 0);
            self.in_len -= i;
            if self.eof && (self.in_len > 0 || self.high.is_some()) {
                self.in_len = 0;
                self.high = None;
                self.push_char('\u{FFFD}');
            }
        }
        Ok(())
    }
}

impl Read for Utf16 {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        if self.out_pos >= self.out.len() {
            self.refill()?;
        }
        let n = buf.len().min(self.out.len() - self.out_pos);
        buf[..n].copy_from_slice(&self.out[self.out_pos..self.out_pos + n]);
        self.out_pos += n;
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn utf16(text: &str, be: bool) -> Vec<u8> {
        let mut v = if be {
            vec![0xFE, 0xFF]
        } else {
            vec![0xFF, 0xFE]
        };
        for u in text.encode_utf16() {
            v.extend_from_slice(&if be { u.to_be_bytes() } else { u.to_le_bytes() });
        }
        v
    }

    #[test]
    fn transcodes_utf16_both_orders() {
        let text = "time;z [m/s²]\r\n0,0;1,5\r\n𝑥 ok\n";
        for be in [false, true] {
            let (mut r, enc) = decode(
                Path::new("t"),
                Box::new(std::io::Cursor::new(utf16(text, be))),
            )
            .unwrap();
            assert_eq!(
                enc,
                if be {
                    Encoding::Utf16Be
                } else {
                    Encoding::Utf16Le
                }
            );
            let mut s = String::new();
            r.read_to_string(&mut s).unwrap();
            assert_eq!(s, text);
        }
    }

    #[test]
    fn refuses_bomless_utf16_and_utf32() {
        let mut v = Vec::new();
        for u in "time,z\n".encode_utf16() {
            v.extend_from_slice(&u.to_le_bytes());
        }
        let e = decode(Path::new("t"), Box::new(std::io::Cursor::new(v)))
            .err()
            .unwrap();
        assert!(e.to_string().contains("UTF-16LE"), "{e}");
        assert_eq!(e.fixes(), &[Fix::ResaveUtf8]);
        let e = decode(
            Path::new("t"),
            Box::new(std::io::Cursor::new(vec![0xFF, 0xFE, 0, 0, b'a', 0, 0, 0])),
        )
        .err()
        .unwrap();
        assert!(e.to_string().contains("UTF-32LE"), "{e}");
    }

    #[test]
    fn utf8_passes_through() {
        let (mut r, enc) = decode(
            Path::new("t"),
            Box::new(std::io::Cursor::new(b"ab".to_vec())),
        )
        .unwrap();
        assert_eq!(enc, Encoding::Utf8);
        let mut s = String::new();
        r.read_to_string(&mut s).unwrap();
        assert_eq!(s, "ab");
    }
}
