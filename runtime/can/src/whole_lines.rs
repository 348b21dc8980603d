//! A writer that passes its output on in whole lines through a buffer of fixed size: a log
//! cut short (a killed process, a full disk) ends at a line boundary, and a busy bus never
//! grows the buffer. The buffer is allocated once, so writing a line allocates nothing.

use std::io::{self, Write};

/// The candump log's buffer, bytes: about 1 600 frames, 1.5 s of the PC05's bus.
pub const LOG_BUFFER: usize = 64 * 1024;

pub struct WholeLines<W: Write> {
    out: W,
    buf: Vec<u8>,
    capacity: usize,
}

impl<W: Write> WholeLines<W> {
    pub fn new(out: W, capacity: usize) -> WholeLines<W> {
        let capacity = capacity.max(1);
        WholeLines { out, buf: Vec::with_capacity(capacity), capacity }
    }

    /// Hands on every complete line buffered, keeping the unfinished one.
    fn pass_lines(&mut self) -> io::Result<()> {
        let Some(last) = self.buf.iter().rposition(|b| *b == b'\n') else { return Ok(()) };
        let result = self.out.write_all(&self.buf[..=last]);
        // Dropped on an error too: the caller stops writing, and the buffer stays bounded.
        self.buf.drain(..=last);
        result
    }
}

impl<W: Write> Write for WholeLines<W> {
    fn write(&mut self, data: &[u8]) -> io::Result<usize> {
        if self.buf.len() + data.len() > self.capacity {
            self.pass_lines()?;
        }
        if self.buf.len() + data.len() > self.capacity {
            // One line longer than the buffer: out as it is (memory stays bounded).
            let result = self.out.write_all(&self.buf).and_then(|()| self.out.write_all(data));
            self.buf.clear();
            return result.map(|()| data.len());
        }
        self.buf.extend_from_slice(data);
        Ok(data.len())
    }

    fn flush(&mut self) -> io::Result<()> {
        let result = self.out.write_all(&self.buf);
        self.buf.clear();
        result.and_then(|()| self.out.flush())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sink that records each write it is handed.
    #[derive(Default)]
    struct Writes(Vec<Vec<u8>>);

    impl Write for Writes {
        fn write(&mut self, data: &[u8]) -> io::Result<usize> {
            self.0.push(data.to_vec());
            Ok(data.len())
        }
        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn signals_only_whole_lines_reach_the_file_before_the_end() {
        let mut w = WholeLines::new(Writes::default(), 16);
        for _ in 0..10 {
            w.write_all(b"abc").unwrap();
            w.write_all(b"def\n").unwrap();
        }
        w.write_all(b"unfinished").unwrap();
        assert!(w.buf.len() <= 16);
        assert!(!w.out.0.is_empty());
        for chunk in &w.out.0 {
            assert_eq!(chunk.last(), Some(&b'\n'), "{:?}", String::from_utf8_lossy(chunk));
        }
        w.flush().unwrap();
        let all: Vec<u8> = w.out.0.concat();
        assert_eq!(all, [b"abcdef\n".repeat(10), b"unfinished".to_vec()].concat());
    }

    #[test]
    fn signals_a_line_longer_than_the_buffer_passes_whole_and_the_buffer_stays_bounded() {
        let mut w = WholeLines::new(Writes::default(), 8);
        w.write_all(b"ab\n").unwrap();
        w.write_all(&[b'x'; 100]).unwrap();
        w.write_all(b"\n").unwrap();
        assert!(w.buf.capacity() <= 8, "the buffer grew to {}", w.buf.capacity());
        w.flush().unwrap();
        assert_eq!(w.out.0.concat(), [b"ab\n".to_vec(), vec![b'x'; 100], b"\n".to_vec()].concat());
    }
}
