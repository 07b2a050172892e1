//! The spool against its promises: order through memory and file, the file failing, the
//! head's verdict before and after the body's end, a writer held back or stopped.

use super::*;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;

fn room(memory: usize, file: u64) -> Room {
    Room {
        memory,
        file,
        budget: None,
        make_file: tempfile::tempfile,
    }
}

/// 1 000 pieces of 100 bytes, and how many the writer has taken so far.
fn counted_pieces() -> (impl Stream<Item = Bytes> + Send + 'static, Arc<AtomicUsize>) {
    let made = Arc::new(AtomicUsize::new(0));
    let m = Arc::clone(&made);
    let src = stream::iter(0..1000).map(move |_| {
        m.fetch_add(1, Ordering::SeqCst);
        Bytes::from(vec![b'a'; 100])
    });
    (src, made)
}

/// The bytes of an answer read to its end.
async fn read_all(body: impl Stream<Item = Result<Bytes, std::io::Error>>) -> usize {
    body.fold(0, |n, p| async move { n + p.unwrap().len() })
        .await
}

/// A file that cannot be written (a full disk's answer to every write).
fn unwritable() -> std::io::Result<File> {
    File::open("/dev/null")
}

/// A room whose file fails, and a budget of `budget` bytes behind it.
fn full_disk(memory: usize, budget: usize) -> (Room, Arc<Budget>) {
    let b = Arc::new(Budget::new(budget, Duration::from_millis(10)));
    let room = Room {
        memory,
        file: 1 << 20,
        budget: Some(b.clone()),
        make_file: unwritable,
    };
    (room, b)
}

#[tokio::test]
async fn with_the_file_failing_the_pieces_wait_in_memory_against_the_budget_in_order() {
    let all = pieces(2000);
    let expected: Vec<u8> = all.iter().flat_map(|b| b.to_vec()).collect();
    let (room, budget) = full_disk(200, 1 << 20);
    let spooled = spool(
        |read: BodyRead| {
            read.done();
            stream::iter(all)
        },
        room,
        Held::none(),
    );
    // The writer runs ahead of a reader that has not begun: all of it in the budget.
    tokio::time::sleep(Duration::from_millis(50)).await;
    let held = budget.in_use();
    assert!(held > expected.len() / 2, "{held} of {}", expected.len());
    let got: Vec<u8> = spooled
        .body
        .fold(Vec::new(), |mut v, p| async move {
            v.extend_from_slice(&p.unwrap());
            v
        })
        .await;
    assert_eq!(got, expected);
    assert_eq!(budget.in_use(), 0, "every piece gave its share back");
    assert_eq!(*spooled.ready.borrow(), Head::Go);
}

#[tokio::test]
async fn no_room_before_the_body_ends_refuses_the_answer_after_reading_the_rest() {
    let (src, made) = counted_pieces();
    // 100 bytes in memory, no file, 1 000 of budget: room for about 11 pieces.
    let (room, _) = full_disk(100, 1000);
    let mut spooled = spool(|_| src, room, Held::none());
    let head = *spooled
        .ready
        .wait_for(|h| *h != Head::Waiting)
        .await
        .unwrap();
    assert_eq!(head, Head::Refuse);
    // The rest was read (and dropped) before the verdict.
    assert_eq!(made.load(Ordering::SeqCst), 1000);
}

#[tokio::test]
async fn no_room_after_the_body_ends_waits_for_the_reader() {
    let (src, _) = counted_pieces();
    let (room, _) = full_disk(100, 1000);
    let spooled = spool(
        |read: BodyRead| {
            read.done();
            src
        },
        room,
        Held::none(),
    );
    tokio::time::sleep(Duration::from_millis(20)).await;
    assert_eq!(*spooled.ready.borrow(), Head::Go);
    let n = read_all(spooled.body).await;
    assert_eq!(n, 100_000);
}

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
    let out = spool(|_| stream::iter(all), room(200, 1 << 20), Held::none()).body;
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
    let (src, made) = counted_pieces();
    // 100 bytes in memory, 1 000 in the file: about 11 pieces ahead of a reader that
    // reads nothing.
    let out = spool(
        |read: BodyRead| {
            read.done();
            src
        },
        room(100, 1000),
        Held::none(),
    )
    .body;
    tokio::time::sleep(Duration::from_millis(50)).await;
    let ahead = made.load(Ordering::SeqCst);
    assert!((10..=13).contains(&ahead), "{ahead}");
    // Reading lets it go on to the end.
    let n = read_all(out).await;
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
    let out = spool(
        |read: BodyRead| {
            read.done();
            src
        },
        room(100, 1000),
        Held::none(),
    );
    drop(out);
    tokio::time::sleep(Duration::from_millis(50)).await;
    let seen = made.load(Ordering::SeqCst);
    tokio::time::sleep(Duration::from_millis(50)).await;
    assert_eq!(made.load(Ordering::SeqCst), seen);
    assert!(seen < 1000, "{seen}");
}

#[tokio::test]
async fn an_answer_started_before_the_body_ends_waits_for_its_reader() {
    // The body never ends here; the caller starts the answer, then nothing is refused.
    let (src, _) = counted_pieces();
    let (room, _) = full_disk(100, 1000);
    let spooled = spool(|_| src, room, Held::none());
    assert_eq!(spooled.start(), Head::Go);
    let n = read_all(spooled.body).await;
    assert_eq!(n, 100_000);
}

#[tokio::test]
async fn a_refusal_stands_against_a_late_start() {
    let (src, _) = counted_pieces();
    let (room, _) = full_disk(100, 1000);
    let mut spooled = spool(|_| src, room, Held::none());
    spooled
        .ready
        .wait_for(|h| *h != Head::Waiting)
        .await
        .unwrap();
    assert_eq!(spooled.start(), Head::Refuse);
}
