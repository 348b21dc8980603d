//! Line-oriented input with every line bounded: a line longer than the limit is skipped to
//! its end without being kept (only its first bytes, to quote), and a line that is not UTF-8
//! is reported as such, so that neither a file with no newline nor binary junk in a text
//! file can exhaust memory or refuse the lines around it. candump logs are read with it, and
//! so is `excavator eval`'s standard input.

use std::io::{self, BufRead};

/// How much of a line an error message quotes, characters.
pub const QUOTE_CHARS: usize = 40;

/// One line read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Line {
    /// A whole line, without its `\n` (or `\r\n`).
    Text(String),
    /// Longer than the limit: its length in bytes (to its newline or the end) and its first
    /// bytes, decoded lossily, for the message.
    TooLong { bytes: u64, start: String },
    /// Not UTF-8: the byte offset in the line of the first invalid byte, and that byte.
    NotText { offset: usize, byte: u8 },
}

impl Line {
    /// Why a line that is not [`Line::Text`] cannot be used, for a `file:line: message`.
    pub fn problem(&self, limit: usize) -> Option<String> {
        match self {
            Line::Text(_) => None,
            Line::TooLong { bytes, start } => Some(format!(
                "the line is {bytes} bytes long, more than the {limit} a line may have; it starts {} (not used)",
                quote(start)
            )),
            Line::NotText { offset, byte } => Some(format!(
                "the line is not UTF-8 text (byte 0x{byte:02x} at byte {}): binary data? (not used)",
                offset + 1
            )),
        }
    }
}

/// `text` quoted for a message, cut after [`QUOTE_CHARS`] characters (with `…`).
pub fn quote(text: &str) -> String {
    match text.char_indices().nth(QUOTE_CHARS) {
        None => format!("{text:?}"),
        Some((end, _)) => format!("{:?}…", &text[..end]),
    }
}

/// The lines of a reader, each at most `limit` bytes (without its newline), numbered from 1.
/// After `max_total` bytes the reader is not read further and [`BoundedLines::truncated`]
/// says so.
pub struct BoundedLines<R> {
    reader: R,
    limit: usize,
    max_total: u64,
    total: u64,
    number: usize,
    buf: Vec<u8>,
    done: bool,
    truncated: bool,
}

impl<R: BufRead> BoundedLines<R> {
    pub fn new(reader: R, limit: usize) -> BoundedLines<R> {
        BoundedLines::with_total(reader, limit, u64::MAX)
    }

    /// As [`BoundedLines::new`], reading at most `max_total` bytes in all.
    pub fn with_total(reader: R, limit: usize, max_total: u64) -> BoundedLines<R> {
        BoundedLines { reader, limit, max_total, total: 0, number: 0, buf: Vec::new(), done: false, truncated: false }
    }

    /// The number of the last line returned (0 before the first).
    pub fn line_number(&self) -> usize {
        self.number
    }

    /// Bytes read so far.
    pub fn bytes_read(&self) -> u64 {
        self.total
    }

    /// Whether reading stopped at `max_total` bytes with more to read.
    pub fn truncated(&self) -> bool {
        self.truncated
    }

    /// The next line, with its number; `None` at the end.
    pub fn next_line(&mut self) -> io::Result<Option<(usize, Line)>> {
        if self.done {
            return Ok(None);
        }
        self.buf.clear();
        let mut length: u64 = 0;
        let mut any = false;
        let mut ended = false;
        loop {
            if self.total >= self.max_total {
                // At the cap: only whether there is more matters.
                let more = !self.reader.fill_buf()?.is_empty();
                if more {
                    self.truncated = true;
                }
                self.done = true;
                break;
            }
            let chunk = self.reader.fill_buf()?;
            if chunk.is_empty() {
                self.done = true;
                break;
            }
            let room = usize::try_from(self.max_total - self.total).unwrap_or(usize::MAX);
            let chunk = &chunk[..chunk.len().min(room)];
            any = true;
            let (piece, used) = match chunk.iter().position(|&b| b == b'\n') {
                Some(i) => {
                    ended = true;
                    (&chunk[..i], i + 1)
                }
                None => (chunk, chunk.len()),
            };
            length += piece.len() as u64;
            // One byte past the limit tells a long line from one exactly at it.
            let keep = (self.limit + 1).saturating_sub(self.buf.len()).min(piece.len());
            self.buf.extend_from_slice(&piece[..keep]);
            self.reader.consume(used);
            self.total += used as u64;
            if ended {
                break;
            }
        }
        if !any {
            return Ok(None);
        }
        self.number += 1;
        if length <= self.limit as u64 && self.buf.last() == Some(&b'\r') {
            self.buf.pop();
            length -= 1;
        }
        if length > self.limit as u64 {
            let start = String::from_utf8_lossy(&self.buf[..self.buf.len().min(4 * QUOTE_CHARS)]).into_owned();
            return Ok(Some((self.number, Line::TooLong { bytes: length, start })));
        }
        let bytes = std::mem::take(&mut self.buf);
        Ok(Some((
            self.number,
            match String::from_utf8(bytes) {
                Ok(text) => Line::Text(text),
                Err(e) => {
                    let offset = e.utf8_error().valid_up_to();
                    Line::NotText { offset, byte: e.as_bytes()[offset] }
                }
            },
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn all(input: &[u8], limit: usize) -> Vec<(usize, Line)> {
        let mut lines = BoundedLines::new(input, limit);
        let mut out = Vec::new();
        while let Some(l) = lines.next_line().unwrap() {
            out.push(l);
        }
        out
    }

    #[test]
    fn lines_are_split_and_numbered_as_lines_does() {
        let text = b"a\r\nbb\n\nccc";
        let got = all(text, 10);
        let want: Vec<(usize, Line)> =
            ["a", "bb", "", "ccc"].iter().enumerate().map(|(i, s)| (i + 1, Line::Text((*s).into()))).collect();
        assert_eq!(got, want);
        assert_eq!(all(b"x\n", 10), [(1, Line::Text("x".into()))]);
        assert!(all(b"", 10).is_empty());
    }

    #[test]
    fn a_long_line_is_skipped_and_quoted_in_part() {
        let mut input = vec![b'x'; 100_000];
        input.extend_from_slice(b"\nok\n");
        let got = all(&input, 64);
        assert!(matches!(&got[0], (1, Line::TooLong { bytes: 100_000, start }) if start.len() <= 4 * QUOTE_CHARS));
        assert_eq!(got[1], (2, Line::Text("ok".into())));
        let message = got[0].1.problem(64).unwrap_or_default();
        assert!(message.len() < 200, "{message}");
        // A line exactly at the limit is a line.
        assert_eq!(all(&[b'y'; 64], 64), [(1, Line::Text("y".repeat(64)))]);
    }

    #[test]
    fn binary_junk_is_reported_on_its_own_line() {
        let got = all(b"good\n\xff\xfe junk\nalso good\n", 64);
        assert_eq!(got[0].1, Line::Text("good".into()));
        assert_eq!(got[1], (2, Line::NotText { offset: 0, byte: 0xff }));
        assert_eq!(got[2].1, Line::Text("also good".into()));
    }

    #[test]
    fn reading_stops_at_the_total() {
        let mut lines = BoundedLines::with_total(&b"aaaa\nbbbb\ncccc\n"[..], 64, 10);
        let mut n = 0;
        while lines.next_line().unwrap().is_some() {
            n += 1;
        }
        assert_eq!((n, lines.truncated()), (2, true));
    }

    #[test]
    fn quotes_are_cut_at_a_character() {
        assert_eq!(quote("abc"), "\"abc\"");
        let long = "é".repeat(100);
        assert!(quote(&long).ends_with('…'));
        assert_eq!(quote(&long).chars().count(), QUOTE_CHARS + 3);
    }
}
