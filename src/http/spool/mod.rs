//! The answer of a streamed request, decoupled from its reading: a task reads the request
//! and computes the answer's pieces as fast as they come, and puts them here; the response
//! body takes them out as fast as the client reads. A client that sends its whole body before
//! it reads (Python's `urllib` and `requests`, most simple clients) therefore gets every
//! answer: while it is still sending, the pieces wait here.
//!
//! The pieces wait in memory up to a small bound, then in an unnamed temporary file (in
//! `TMPDIR`) up to `file_limit` bytes; where the file cannot be made or written (a full
//! disk), in memory held against the memory budget. Order is kept: the pieces wait in one
//! queue, each in memory or as a stretch of the file, and the reader takes them in turn.
//!
//! The answer's head waits too ([`Spooled::ready`]): it goes out once the request's body is
//! all read (from then on the client reads, so the writer may wait for it), or as a refusal
//! (503, `Retry-After`) if a piece finds no room before that: such a client would never read
//! while it sends, and an answer begun could only be cut off. A caller that cannot wait for
//! the body's end starts the answer earlier ([`Spooled::start`]). The file is written and read
//! in pieces of at most a chunk's answer (tens of kB, to the page cache), inline: too short
//! to hand to the blocking pool.

use std::collections::VecDeque;
use std::fs::File;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

use bytes::Bytes;
use futures_util::stream::{self, Stream, StreamExt};
use tokio::sync::{watch, Notify};

use crate::http::budget::{Budget, Held};

/// Most bytes read from the file at once.
const READ_PIECE: usize = 256 * 1024;

/// A piece waiting: in memory (within the spool's bound, or with what it holds of the
/// budget) or a stretch of the file.
enum Waiting {
    Memory(Bytes, Option<Held>),
    File { at: u64, len: u64 },
}

#[derive(Default)]
struct State {
    queue: VecDeque<Waiting>,
    /// Bytes in memory within the spool's own bound (not counting those held of the budget).
    memory_bytes: usize,
    file: Option<File>,
    /// The file's written end, and the bytes of it not yet read.
    file_end: u64,
    file_unread: u64,
    /// The file could not be made or written: memory (against the budget) until it drains.
    file_failed: bool,
    /// The writer has put its last piece.
    done: bool,
    /// The reader is gone (the client went away): the writer stops.
    gone: bool,
}

/// Where the answer's head stands.
///
/// `Refuse` is decided once the request's body is read to its end (its items dropped).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Head {
    /// The request's body is still coming, and every piece so far found room.
    Waiting,
    /// The body is all read: the answer may start.
    Go,
    /// A piece found no room in memory, the file or the budget while the body was still
    /// coming: the answer must be refused before it starts.
    Refuse,
}

struct Shared {
    state: Mutex<State>,
    /// A piece was put (or the end): the reader may go on.
    put: Notify,
    /// A piece was taken (or the reader left): the writer may go on.
    taken: Notify,
    /// The head's verdict, decided once.
    head: watch::Sender<Head>,
    /// No room was found before the body's end: the body is read to its end and dropped.
    refused: AtomicBool,
}

impl Shared {
    fn lock(&self) -> MutexGuard<'_, State> {
        self.state
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    /// Decides the head (the first verdict stands).
    fn decide(&self, head: Head) {
        self.head.send_if_modified(|h| {
            let first = *h == Head::Waiting;
            if first {
                *h = head;
            }
            first
        });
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

/// Where the spool may keep pieces: its own memory bound, the file's bound, and the budget
/// for memory past them when the file fails.
#[derive(Clone)]
pub struct Room {
    /// Bytes kept in memory (already held against the budget by the caller).
    pub memory: usize,
    /// Bytes kept in the temporary file.
    pub file: u64,
    /// The budget the memory past those is held against, piece by piece.
    pub budget: Option<Arc<Budget>>,
    /// Makes the file (`tempfile::tempfile`: unnamed, in `TMPDIR`).
    pub make_file: fn() -> std::io::Result<File>,
}

/// A spooled answer: its body, and the verdict on its head.
pub struct Spooled<B> {
    /// The answer's pieces, in order.
    pub body: B,
    /// Resolves to [`Head::Go`] or [`Head::Refuse`].
    pub ready: watch::Receiver<Head>,
    shared: Arc<Shared>,
}

impl<B> Spooled<B> {
    /// Starts the answer before the body's end (a body still coming when the caller can wait
    /// no longer): from here a piece without room waits for the reader. The verdict then, in
    /// case a refusal came first.
    pub fn start(&self) -> Head {
        self.shared.decide(Head::Go);
        *self.ready.borrow()
    }
}

/// The end of a request's body, to tell the spool: the answer's head may go once the body is
/// all read.
#[derive(Clone)]
pub struct BodyRead(Arc<Shared>, Arc<AtomicBool>);

impl BodyRead {
    /// The body is all read.
    pub fn done(&self) {
        if !self.1.swap(true, Ordering::Relaxed) && !self.refused() {
            self.0.decide(Head::Go);
        }
    }

    /// Whether the answer is refused: the body's items are then read and dropped, so that a
    /// client that sends all before it reads receives the refusal.
    pub fn refused(&self) -> bool {
        self.0.refused.load(Ordering::Relaxed)
    }
}

/// Drives `pieces` on a task of its own and answers them, in order, as a stream, keeping
/// what the client has not read yet where `room` allows (`held` against the budget, given
/// back at the end); `pieces` is made with the [`BodyRead`] it is given, which it tells
/// when the request's body is all read. Dropping the stream stops the task (and so `pieces`)
/// at its next piece.
pub fn spool<S>(
    pieces: impl FnOnce(BodyRead) -> S,
    room: Room,
    held: Held,
) -> Spooled<impl Stream<Item = Result<Bytes, std::io::Error>> + Send + 'static>
where
    S: Stream<Item = Bytes> + Send + 'static,
{
    let (head, ready) = watch::channel(Head::Waiting);
    let shared = Arc::new(Shared {
        state: Mutex::new(State::default()),
        put: Notify::new(),
        taken: Notify::new(),
        head,
        refused: AtomicBool::new(false),
    });
    let pieces = pieces(BodyRead(Arc::clone(&shared), Arc::default()));
    tokio::spawn(write(pieces, Arc::clone(&shared), room));
    let reader = Reader(Arc::clone(&shared));
    // Fused: hyper may poll a body once more after its end.
    let body = stream::unfold((reader, held), |(reader, held)| async move {
        read(&reader.0).await.map(|piece| (piece, (reader, held)))
    })
    .fuse();
    Spooled {
        body,
        ready,
        shared,
    }
}

/// What became of a piece.
enum Put {
    /// It is in the spool.
    Done,
    /// It must wait for the reader to take some (or for the file to be writable again).
    Wait,
}

/// Puts `piece` at the queue's end: in memory (within the spool's bound, or alone however
/// large), in the file (within its bound), or, with the file failed, in memory held against
/// the budget.
fn put_piece(st: &mut State, piece: &Bytes, room: &Room) -> Put {
    use std::os::unix::fs::FileExt;
    let len = piece.len();
    if st.memory_bytes + len <= room.memory || st.queue.is_empty() {
        st.memory_bytes += len;
        st.queue.push_back(Waiting::Memory(piece.clone(), None));
        return Put::Done;
    }
    if !st.file_failed && st.file_unread + len as u64 <= room.file.max(len as u64) {
        if st.file.is_none() {
            match (room.make_file)() {
                Ok(f) => st.file = Some(f),
                Err(e) => {
                    tracing::warn!(error = %e, "no spool file: the answer waits in memory, against the budget");
                    st.file_failed = true;
                }
            }
        }
        let at = st.file_end;
        match st.file.as_ref().map(|f| f.write_all_at(piece, at)) {
            Some(Ok(())) => {
                st.file_end += len as u64;
                st.file_unread += len as u64;
                match st.queue.back_mut() {
                    Some(Waiting::File { at: a, len: l }) if *a + *l == at => *l += len as u64,
                    _ => st.queue.push_back(Waiting::File {
                        at,
                        len: len as u64,
                    }),
                }
                metrics::counter!("spool_file_bytes_total").increment(len as u64);
                return Put::Done;
            }
            Some(Err(e)) => {
                tracing::warn!(error = %e, "the spool file could not be written: the answer waits in memory, against the budget");
                st.file_failed = true;
            }
            None => {}
        }
    }
    if let Some(held) = room.budget.as_ref().and_then(|b| b.try_take(len)) {
        st.queue
            .push_back(Waiting::Memory(piece.clone(), Some(held)));
        metrics::counter!("spool_budget_bytes_total").increment(len as u64);
        return Put::Done;
    }
    Put::Wait
}

async fn write<S>(pieces: S, shared: Arc<Shared>, room: Room)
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
                put_piece(&mut st, &piece, &room)
            };
            match put {
                Put::Done => {
                    shared.put.notify_one();
                    break;
                }
                Put::Wait => {
                    if *shared.head.borrow() != Head::Go {
                        // No room while the client still sends: refused before the answer,
                        // once the rest of the body is read (its items dropped, the pieces in
                        // flight too), so that the client is reading when it comes.
                        shared.refused.store(true, Ordering::Relaxed);
                        while pieces.next().await.is_some() {}
                        shared.decide(Head::Refuse);
                        metrics::counter!("spool_refusals_total").increment(1);
                        return;
                    }
                    shared.taken.notified().await;
                }
            }
        }
    }
    shared.lock().done = true;
    // Every piece is in: the answer may start, whatever the body's reader said.
    shared.decide(Head::Go);
    shared.put.notify_one();
}

/// The next piece, in order; `None` at the end.
async fn read(shared: &Shared) -> Option<Result<Bytes, std::io::Error>> {
    use std::os::unix::fs::FileExt;
    loop {
        {
            let mut st = shared.lock();
            match st.queue.pop_front() {
                Some(Waiting::Memory(piece, held)) => {
                    if held.is_none() {
                        st.memory_bytes -= piece.len();
                    }
                    // What it held of the budget goes back with it.
                    drop((st, held));
                    shared.taken.notify_one();
                    return Some(Ok(piece));
                }
                Some(Waiting::File { at, len }) => {
                    let n = usize::try_from(len).unwrap_or(READ_PIECE).min(READ_PIECE);
                    let mut buf = vec![0; n];
                    if let Some(Err(e)) = st.file.as_ref().map(|f| f.read_exact_at(&mut buf, at)) {
                        return Some(Err(e));
                    }
                    if (n as u64) < len {
                        st.queue.push_front(Waiting::File {
                            at: at + n as u64,
                            len: len - n as u64,
                        });
                    }
                    st.file_unread -= n as u64;
                    if st.file_unread == 0 {
                        // Drained: the file is used again from its start (and tried again
                        // if it had failed).
                        st.file_end = 0;
                        st.file_failed = false;
                        if let Some(f) = &st.file {
                            let _ = f.set_len(0);
                        }
                    }
                    drop(st);
                    shared.taken.notify_one();
                    return Some(Ok(Bytes::from(buf)));
                }
                None if st.done => return None,
                None => {}
            }
        }
        shared.put.notified().await;
    }
}

#[cfg(test)]
mod tests;
