//! Collects a run's samples on a second thread.
//!
//! A run records 12 000 samples of 584 bytes: 7 MB of fresh memory, whose first touch
//! costs a page fault each (about 2.5 µs a page on the virtual machines this is measured
//! on, 1 700 pages: a quarter of the default run's time). The loop writes each sample into
//! a chunk whose pages, once the chunk is recycled, are already mapped; full chunks go to a
//! collector thread, which appends them to the recording (taking the faults and the copy
//! on the other core) and sends the emptied chunk back to be filled again.

use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread;

/// Samples per chunk: 256 × 584 B = 150 kB, 37 pages for the loop to fault in for each
/// chunk it has to allocate before recycled ones come back. (1024-sample chunks, with a
/// quarter of the hand-overs, were no faster in 25 interleaved cold runs.)
const CHUNK: usize = 256;

/// Chunks in flight at once: enough that the loop does not wait for the collector in the
/// usual case (it waits, rather than dropping samples, when the collector falls behind).
const IN_FLIGHT: usize = 4;

/// The loop's end of the collector.
pub struct Recorder<T> {
    chunk: Vec<T>,
    full: SyncSender<Vec<T>>,
    empty: Receiver<Vec<T>>,
}

impl<T: Copy + Send> Recorder<T> {
    /// Adds one sample.
    #[inline]
    pub fn push(&mut self, sample: T) {
        self.chunk.push(sample);
        if self.chunk.len() == CHUNK {
            self.hand_over();
        }
    }

    #[cold]
    fn hand_over(&mut self) {
        let next = self.empty.try_recv().unwrap_or_else(|_| Vec::with_capacity(CHUNK));
        let full = std::mem::replace(&mut self.chunk, next);
        // The collector ends only when this end is dropped, so the send cannot fail while
        // it runs; if the collector died (it can only panic), `record` reports its panic.
        let _ = self.full.send(full);
    }
}

/// Runs `body` with a recorder whose samples end, in order, in the returned vector
/// (reserved for `expected` samples); `body`'s own result comes with it.
pub fn record<T: Copy + Send, R>(expected: usize, body: impl FnOnce(&mut Recorder<T>) -> R) -> (R, Vec<T>) {
    let (full_tx, full_rx) = sync_channel::<Vec<T>>(IN_FLIGHT);
    let (empty_tx, empty_rx) = sync_channel::<Vec<T>>(IN_FLIGHT);
    thread::scope(|scope| {
        let collector = scope.spawn(move || {
            let mut all = Vec::new();
            // Reserved up front when it can be (no reallocation and copy as it grows); a
            // caller asking for more than can be had gets a growing vector, not an abort.
            let _ = all.try_reserve_exact(expected);
            for mut chunk in full_rx {
                all.extend_from_slice(&chunk);
                chunk.clear();
                // The loop may have finished and dropped its end: the chunk is then freed.
                let _ = empty_tx.try_send(chunk);
            }
            all
        });
        let mut recorder = Recorder { chunk: Vec::with_capacity(CHUNK), full: full_tx, empty: empty_rx };
        let result = body(&mut recorder);
        let Recorder { chunk: last, full, .. } = recorder;
        drop(full);
        let mut all = collector.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        all.extend_from_slice(&last);
        (result, all)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_sample_arrives_in_order_for_any_count_around_the_chunk_size() {
        for n in [0, 1, CHUNK - 1, CHUNK, CHUNK + 1, 10 * CHUNK + 7, (IN_FLIGHT + 3) * CHUNK] {
            let ((), all) = record(n, |r| (0..n).for_each(|i| r.push(i)));
            assert_eq!(all, (0..n).collect::<Vec<_>>(), "n = {n}");
        }
    }

    #[test]
    fn the_body_result_comes_back_and_a_short_run_keeps_what_it_recorded() {
        let (result, all) = record(100, |r| {
            for i in 0..300u32 {
                if i == 257 {
                    return Err(i);
                }
                r.push(i);
            }
            Ok(())
        });
        assert_eq!(result, Err(257));
        assert_eq!(all, (0..257).collect::<Vec<_>>());
    }
}
