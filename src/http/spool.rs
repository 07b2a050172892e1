//! The answer of a streamed request, decoupled from its reading: a task reads the request
//! and computes the answer's pieces as fast as they come, and puts them here; the response
//! body takes them out as fast as the client reads. A client that sends its whole body before
//! it reads (Python's `urllib` and `requests`, most simple clients) therefore gets every
//! answer: while it is still sending, the pieces wait here.
//!
//! The pieces wait in memory up to a small bound (held against the memory budget), then in
//! an unnamed temporary file (in `TMPDIR`) up to `file_limit` bytes; past that the task waits
//! for the client to read (the stream's backpressure, as before). Order is kept: a piece goes
//! to memory only while the file holds nothing unread, and the reader takes memory first.
//! The file is written and read in pieces of at most a chunk's answer (tens of kB, to the page
//! cache), inline: too short to hand to the blocking pool.

use std::collections::VecDeque;
use std::fs::File;
use std::sync::{Arc, Mutex, MutexGuard};

use bytes::Bytes;
use futures_util::stream::{self, Stream, StreamExt};
use tokio::sync::Notify;

use crate::http::budget::Held;

/// Most bytes read from the file at once.
const READ_PIECE: usize = 256 * 1024;

#[derive(Default)]
struct State {
    memory: VecDeque<Bytes>,
    memory_bytes: usize,
    file: Option<File>,
    /// Bytes written to the file, and read from it.
    written: u64,
    read: u64,
    /// The writer has put its last piece.
    done: bool,
    /// The reader is gone (the client went away): the writer stops.
    gone: bool,
}

struct Shared {
    state: Mutex<State>,
    /// A piece was put (or the end): the reader may go on.
    put: Notify,
    /// A piece was taken (or the reader left): the writer may go on.
    taken: Notify,
}

impl Shared {
    fn lock(&self) -> MutexGuard<'_, State> {
        self.state
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }
}

/// Marks the reader gone when the response body is dropped.
struct Reader(Arc<Shared>);

impl Drop for Reader {
    fn drop(&mut self) {
        self.0.lock().gone = true;
        self.0.taken.notify_one();
    }
}

/// Drives `pieces` on a task of its own and answers them, in order, as a stream: up to
/// `memory_limit` bytes wait in memory (`held` against the budget, given back at the end),
/// then up to `file_limit` bytes in a temporary file. Dropping the stream stops the task
/// (and so `pieces`) at its next piece.
pub fn spool<S>(
    pieces: S,
    memory_limit: usize,
    file_limit: u64,
    held: Held,
) -> impl Stream<Item = Result<Bytes, std::io::Error>> + Send + 'static
where
    S: Stream<Item = Bytes> + Send + 'static,
{
    let shared = Arc::new(Shared {
        state: Mutex::new(State::default()),
        put: Notify::new(),
        taken: Notify::new(),
    });
    tokio::spawn(write(pieces, Arc::clone(&shared), memory_limit, file_limit));
    let reader = Reader(shared);
    // Fused: hyper may poll a body once more after its end.
    stream::unfold((reader, held), |(reader, held)| async move {
        read(&reader.0).await.map(|piece| (piece, (reader, held)))
    })
    .fuse()
}

/// What became of a piece.
enum Put {
    /// It is in the spool.
    Done,
    /// It must wait for the reader to take some (or for the file to be writable again).
    Wait,
}

/// Puts `piece` in memory (while the file holds nothing unread and it fits, or memory is
/// empty) or at the file's end (within `file_limit`, or alone however large).
fn put_piece(st: &mut State, piece: &Bytes, memory_limit: usize, file_limit: u64) -> Put {
    use std::os::unix::fs::FileExt;
    let unread = st.written - st.read;
    if unread == 0 && (st.memory_bytes + piece.len() <= memory_limit || st.memory.is_empty()) {
        st.memory_bytes += piece.len();
        st.memory.push_back(piece.clone());
        return Put::Done;
    }
    if unread + piece.len() as u64 > file_limit.max(piece.len() as u64) {
        return Put::Wait;
    }
    if st.file.is_none() {
        match tempfile::tempfile() {
            Ok(f) => st.file = Some(f),
            Err(e) => {
                tracing::warn!(error = %e, "no spool file: the answer waits for its reader");
                return Put::Wait;
            }
        }
    }
    let at = st.written;
    match st.file.as_ref().map(|f| f.write_all_at(piece, at)) {
        Some(Ok(())) => {
            st.written += piece.len() as u64;
            metrics::counter!("spool_file_bytes_total").increment(piece.len() as u64);
            Put::Done
        }
        _ => {
            tracing::warn!("the spool file could not be written: the answer waits for its reader");
            Put::Wait
        }
    }
}

async fn write<S>(pieces: S, shared: Arc<Shared>, memory_limit: usize, file_limit: u64)
where
    S: Stream<Item = Bytes> + Send,
{
    let mut pieces = std::pin::pin!(pieces);
    while let Some(piece) = pieces.next().await {
        loop {
            // Under the lock: put the piece, or learn that it must wait. No await in here.
            let put = {
                let mut st = shared.lock();
                if st.gone {
                    return;
                }
                put_piece(&mut st, &piece, memory_limit, file_limit)
            };
            match put {
                Put::Done => {
                    shared.put.notify_one();
                    break;
                }
                Put::Wait => shared.taken.notified().await,
            }
        }
    }
    shared.lock().done = true;
    shared.put.notify_one();
}

/// The next piece, in order; `None` at the end.
async fn read(shared: &Shared) -> Option<Result<Bytes, std::io::Error>> {
    use std::os::unix::fs::FileExt;
    loop {
        {
            let mut st = shared.lock();
            if let Some(piece) = st.memory.pop_front() {
                st.memory_bytes -= piece.len();
                drop(st);
                shared.taken.notify_one();
                return Some(Ok(piece));
            }
            if st.read < st.written {
                let n = usize::try_from(st.written - st.read)
                    .unwrap_or(READ_PIECE)
                    .min(READ_PIECE);
                let mut buf = vec![0; n];
                let at = st.read;
                if let Some(Err(e)) = st.file.as_ref().map(|f| f.read_exact_at(&mut buf, at)) {
                    return Some(Err(e));
                }
                st.read += n as u64;
                if st.read == st.written {
                    // Drained: the file is used again from its start.
                    st.read = 0;
                    st.written = 0;
                    if let Some(f) = &st.file {
                        let _ = f.set_len(0);
                    }
                }
                drop(st);
                shared.taken.notify_one();
                return Some(Ok(Bytes::from(buf)));
            }
            if st.done {
                return None;
            }
        }
        shared.put.notified().await;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::time::Duration;

    fn pieces(n: usize) -> Vec<Bytes> {
        (0..n)
            .map(|i| Bytes::from(format!("{i:05}:{}\n", "x".repeat(i % 37))))
            .collect()
    }

    #[tokio::test]
    async fn every_piece_comes_out_in_order_through_memory_and_file() {
        let all = pieces(2000);
        let expected: Vec<u8> = all.iter().flat_map(|b| b.to_vec()).collect();
        // A tiny memory bound: most pieces go through the file, and back to memory when the
        // file is drained.
        let out = spool(stream::iter(all), 200, 1 << 20, Held::none());
        // Read slowly at first, so that the writer runs ahead into the file.
        let mut got = Vec::new();
        let mut out = std::pin::pin!(out);
        let mut k = 0;
        while let Some(piece) = out.next().await {
            got.extend_from_slice(&piece.unwrap());
            k += 1;
            if k < 50 {
                tokio::time::sleep(Duration::from_millis(1)).await;
            }
        }
        assert_eq!(got, expected);
    }

    #[tokio::test]
    async fn past_the_file_limit_the_writer_waits_for_the_reader() {
        let made = Arc::new(AtomicUsize::new(0));
        let m = Arc::clone(&made);
        let src = stream::iter(0..1000).map(move |_| {
            m.fetch_add(1, Ordering::SeqCst);
            Bytes::from(vec![b'a'; 100])
        });
        // 100 bytes in memory, 1 000 in the file: about 11 pieces ahead of a reader that
        // reads nothing.
        let out = spool(src, 100, 1000, Held::none());
        tokio::time::sleep(Duration::from_millis(50)).await;
        let ahead = made.load(Ordering::SeqCst);
        assert!((10..=13).contains(&ahead), "{ahead}");
        // Reading lets it go on to the end.
        let n = out
            .fold(0, |n, p| async move { n + p.unwrap().len() })
            .await;
        assert_eq!(n, 100_000);
    }

    #[tokio::test]
    async fn a_reader_that_goes_away_stops_the_writer() {
        let made = Arc::new(AtomicUsize::new(0));
        let m = Arc::clone(&made);
        let src = stream::iter(0..1_000_000).map(move |_| {
            m.fetch_add(1, Ordering::SeqCst);
            Bytes::from_static(b"0123456789")
        });
        let out = spool(src, 100, 1000, Held::none());
        drop(out);
        tokio::time::sleep(Duration::from_millis(50)).await;
        let seen = made.load(Ordering::SeqCst);
        tokio::time::sleep(Duration::from_millis(50)).await;
        assert_eq!(made.load(Ordering::SeqCst), seen);
        assert!(seen < 1000, "{seen}");
    }
}
