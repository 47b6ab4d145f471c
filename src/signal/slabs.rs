//! [`FastRow::parse_lines`] over a slab of buffered lines with spare hands:
//! the back half of a slab, cut at line ends into pieces, is offered to
//! another thread ([`crate::handoff::SpareHands`]) while this thread parses
//! the front half, then takes back (and parses) every piece nobody started.
//! The rows, lines and bytes used are those of one sequential pass: a piece
//! counts only when everything before it was used to its end.
//!
//! The hands are those of `wbv analyze`'s weighting thread, which takes a
//! piece only while it has no block to weight (so the two cores share the
//! parsing without a third busy thread), or a helper thread of the parser's
//! own ([`super::RowParser::FusedParallel`], for reading alone).

use super::fast::FastRow;
use crate::handoff::{HelperThread, SpareHands};
use std::sync::mpsc::{channel, Sender};
use std::sync::Arc;

/// Slabs at least this long are shared; below it the hand-over costs more
/// than it saves.
pub const PARALLEL_SLAB_BYTES: usize = 64 * 1024;

/// Length of one offered piece. Measured on the 8-hour 1 kHz log (1 MiB
/// slabs): 64 KiB pieces (eight per slab's back half) let the weighting
/// thread pick up parsing in the gaps between blocks at a cost of about a
/// microsecond per hand-over.
pub const PIECE_BYTES: usize = 64 * 1024;

/// A parsed row: file line, time (s, or NaN without a time column), x/y/z m/s^2.
pub type SlabRow = (u64, f64, [f64; 3]);

/// One parsed piece: its index, its buffers back, bytes and lines used.
type Piece = (usize, Vec<u8>, Vec<SlabRow>, usize, u64);

/// See the [module docs](self).
pub struct SlabParser {
    plan: Arc<FastRow>,
    hands: Option<Arc<dyn SpareHands>>,
    /// A thread of our own, started on first need when allowed.
    own: Option<HelperThread>,
    allow_own: bool,
    /// The last slab parsed on this thread alone, or a piece of the last
    /// shared one, stopped before its end (see [`SlabParser::parse`]).
    stopped_early: bool,
    /// Buffers of finished pieces, reused.
    spare: Vec<(Vec<u8>, Vec<SlabRow>)>,
    /// Results by piece index, scratch.
    done: Vec<Option<Piece>>,
    offered: u64,
}

impl std::fmt::Debug for SlabParser {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SlabParser")
            .field("hands", &self.hands.is_some())
            .field("own_thread", &self.own.is_some())
            .finish()
    }
}

impl SlabParser {
    /// A slab parser running `plan`; `own_thread` allows a helper thread of
    /// its own (started at the first slab of at least
    /// [`PARALLEL_SLAB_BYTES`]) when no hands are lent.
    pub fn new(plan: &FastRow, own_thread: bool) -> SlabParser {
        SlabParser {
            plan: Arc::new(plan.clone()),
            hands: None,
            own: None,
            allow_own: own_thread,
            stopped_early: false,
            spare: Vec::new(),
            done: Vec::new(),
            offered: 0,
        }
    }

    /// Pieces offered to other hands so far (whoever ran them).
    pub fn offered(&self) -> u64 {
        self.offered
    }

    /// Offer the back pieces of large slabs to `hands` from now on.
    pub fn lend(&mut self, hands: Arc<dyn SpareHands>) {
        self.hands = Some(hands);
    }

    fn hands(&mut self) -> Option<Arc<dyn SpareHands>> {
        if self.hands.is_none() && self.allow_own {
            match HelperThread::spawn("wbv-parse") {
                Some(h) => {
                    self.hands = Some(h.hands());
                    self.own = Some(h);
                }
                // no thread to be had: parse on this thread only
                None => self.allow_own = false,
            }
        }
        self.hands.clone()
    }

    /// Parse the plain data lines at the start of `slab` (complete lines,
    /// the first numbered `first_line`) into `out` with the parser's plan;
    /// returns the bytes and lines used, as [`FastRow::parse_lines`].
    pub fn parse(&mut self, slab: &[u8], first_line: u64, out: &mut Vec<SlabRow>) -> (usize, u64) {
        // after a shared slab stopped early (the later pieces' rows were
        // thrown away), slabs go whole on this thread until one is used to
        // its end: odd lines every few rows would otherwise cost half a slab
        // of wasted parsing each
        let cuts = if slab.len() >= PARALLEL_SLAB_BYTES && !self.stopped_early {
            piece_ends(slab)
        } else {
            Vec::new()
        };
        let hands = if cuts.len() > 1 { self.hands() } else { None };
        let Some(hands) = hands else {
            let r = self.plan.parse_lines(slab, first_line, out);
            self.stopped_early = r.0 < slab.len();
            return r;
        };
        let front = cuts[0];
        let (tx, rx) = channel::<Piece>();
        for i in 1..cuts.len() {
            let (mut bytes, rows) = self.spare.pop().unwrap_or_default();
            bytes.clear();
            bytes.extend_from_slice(&slab[cuts[i - 1]..cuts[i]]);
            hands.offer(piece_task(self.plan.clone(), i, bytes, rows, tx.clone()));
        }
        // only the tasks hold senders now: if one is lost (dropped unrun),
        // the receiver below learns it instead of waiting for ever
        drop(tx);
        self.offered += (cuts.len() - 1) as u64;
        let (used_front, lines_front) = self.plan.parse_lines(&slab[..front], first_line, out);
        // every piece nobody started is ours, oldest (nearest the front) first
        while let Some(task) = hands.reclaim() {
            task();
        }
        let pieces = cuts.len() - 1;
        self.done.clear();
        self.done.resize_with(cuts.len(), || None);
        for piece in rx.iter().take(pieces) {
            let i = piece.0;
            self.done[i] = Some(piece);
        }
        // assemble in order while every earlier part was used whole; a
        // piece that never came back (its task lost) is parsed here
        let mut used = used_front;
        let mut lines = lines_front;
        let mut whole = used_front == front;
        for i in 1..cuts.len() {
            let got = self.done[i].take();
            if whole {
                let base = first_line + lines;
                let (u, l) = match &got {
                    Some((_, _, rows, u, l)) => {
                        out.extend(rows.iter().map(|&(n, t, v)| (n + base, t, v)));
                        (*u, *l)
                    }
                    None => self
                        .plan
                        .parse_lines(&slab[cuts[i - 1]..cuts[i]], base, out),
                };
                used += u;
                lines += l;
                whole = cuts[i - 1] + u == cuts[i];
            }
            if let Some((_, bytes, rows, _, _)) = got {
                self.spare.push((bytes, rows));
            }
        }
        self.stopped_early = !whole;
        (used, lines)
    }
}

/// The task that parses one piece and sends it back.
fn piece_task(
    plan: Arc<FastRow>,
    i: usize,
    bytes: Vec<u8>,
    mut rows: Vec<SlabRow>,
    tx: Sender<Piece>,
) -> crate::handoff::Task {
    Box::new(move || {
        rows.clear();
        let (used, lines) = plan.parse_lines(&bytes, 0, &mut rows);
        let _ = tx.send((i, bytes, rows, used, lines));
    })
}

/// Where the parts of a shared slab end (each just after a `\n`): the
/// front half first, then the back half in pieces of about
/// [`PIECE_BYTES`]; the last is the slab's end (a slab ends with `\n`).
/// One part only when the slab has no line end past its middle.
fn piece_ends(slab: &[u8]) -> Vec<usize> {
    let mut cuts = Vec::new();
    let mut at = slab.len() / 2;
    while at < slab.len() {
        match memchr::memchr(b'\n', &slab[at..]) {
            Some(k) if at + k + 1 < slab.len() => {
                cuts.push(at + k + 1);
                at = at + k + 1 + PIECE_BYTES;
            }
            _ => break,
        }
    }
    cuts.push(slab.len());
    cuts
}

#[cfg(test)]
mod tests {
    use super::super::fast::tests_support::{slab, two_columns};
    use super::*;
    use crate::handoff::{Handoff, Next};

    #[test]
    fn pieces_cover_the_slab_at_line_ends() {
        let s = slab(20_000, &[]);
        let cuts = piece_ends(&s);
        assert!(cuts.len() > 2, "{}", cuts.len());
        assert_eq!(*cuts.last().unwrap(), s.len());
        let mut prev = 0;
        for &c in &cuts {
            assert!(c > prev);
            assert_eq!(s[c - 1], b'\n');
            prev = c;
        }
        assert!(cuts[0] >= s.len() / 2 && cuts[0] < s.len() / 2 + 40);
        for w in cuts[..cuts.len() - 1].windows(2) {
            assert!(w[1] - w[0] >= PIECE_BYTES && w[1] - w[0] < PIECE_BYTES + 40);
        }
        // a slab of the line reader (1 MiB): the front half and eight pieces
        let big = slab(64_000, &[]);
        let big = &big[..memchr::memrchr(b'\n', &big[..1 << 20]).unwrap() + 1];
        assert_eq!(piece_ends(big).len(), 9);
        // no line end past the middle: one part
        let mut one = vec![b'1'; 1000];
        one[10] = b'\n';
        *one.last_mut().unwrap() = b'\n';
        assert_eq!(piece_ends(&one), vec![1000]);
    }

    fn same_rows(a: &[SlabRow], b: &[SlabRow]) {
        assert_eq!(a.len(), b.len());
        for (a, b) in a.iter().zip(b) {
            assert_eq!(
                (a.0, a.1.to_bits(), a.2[2].to_bits()),
                (b.0, b.1.to_bits(), b.2[2].to_bits())
            );
        }
    }

    #[test]
    fn shared_pieces_give_the_rows_of_one_pass() {
        let p = two_columns();
        let n = 20_000; // about 330 KiB: a front half and three pieces
        for odd in [None, Some(1000), Some(10_001), Some(14_000), Some(19_999)] {
            let odd: Vec<(usize, &str)> = odd.map(|r| (r, "# here")).into_iter().collect();
            let s = slab(n, &odd);
            let mut one = Vec::new();
            let r1 = p.parse_lines(&s, 5, &mut one);
            let mut sp = SlabParser::new(&p, true);
            let mut two = Vec::new();
            let r2 = sp.parse(&s, 5, &mut two);
            assert_eq!(r2, r1, "{odd:?}");
            same_rows(&one, &two);
            assert!(sp.own.is_some(), "the helper thread ran");
            assert_eq!(
                format!("{sp:?}"),
                "SlabParser { hands: true, own_thread: true }"
            );
            // a slab not used to its end: the next one is not shared
            assert_eq!(sp.stopped_early, r1.0 < s.len(), "{odd:?}");
            let mut again = Vec::new();
            assert_eq!(sp.parse(&s, 5, &mut again), r1);
            same_rows(&one, &again);
            // a whole slab lets sharing resume
            let whole = slab(n, &[]);
            let mut rest = Vec::new();
            assert_eq!(sp.parse(&whole, 1, &mut rest), (whole.len(), n as u64));
            assert!(!sp.stopped_early);
        }
        // a slab below PARALLEL_SLAB_BYTES is parsed here alone
        let small = slab(6000, &[]);
        let small = &small[..memchr::memrchr(b'\n', &small[..60_000]).unwrap() + 1];
        let rows = memchr::memchr_iter(b'\n', small).count() as u64;
        assert!(small.len() < PARALLEL_SLAB_BYTES);
        let mut sp = SlabParser::new(&p, true);
        let mut out = Vec::new();
        assert_eq!(sp.parse(small, 1, &mut out), (small.len(), rows));
        assert_eq!((sp.offered(), sp.own.is_some()), (0, false));
        // negative control: no thread without permission
        let mut sp = SlabParser::new(&p, false);
        let s = slab(n, &[]);
        let mut out = Vec::new();
        assert_eq!(sp.parse(&s, 1, &mut out), (s.len(), n as u64));
        assert!(sp.own.is_none());
        assert_eq!(
            format!("{sp:?}"),
            "SlabParser { hands: false, own_thread: false }"
        );
    }

    /// Hands that run every offered task at once, or drop it unrun.
    struct Eager {
        run: bool,
        offered: std::sync::atomic::AtomicUsize,
    }

    impl SpareHands for Eager {
        fn offer(&self, task: crate::handoff::Task) {
            self.offered
                .fetch_add(1, std::sync::atomic::Ordering::SeqCst);
            if self.run {
                task();
            }
        }
        fn reclaim(&self) -> Option<crate::handoff::Task> {
            None
        }
    }

    #[test]
    fn pieces_run_elsewhere_or_lost_still_give_one_pass() {
        let p = two_columns();
        // declined lines in the front half, in a piece, none
        for odd in [None, Some(3000), Some(15_000)] {
            let odd: Vec<(usize, &str)> = odd.map(|r| (r, "0.5,1e-3")).into_iter().collect();
            let s = slab(20_000, &odd);
            let mut one = Vec::new();
            let r1 = p.parse_lines(&s, 1, &mut one);
            for run in [true, false] {
                let hands = Arc::new(Eager {
                    run,
                    offered: Default::default(),
                });
                let mut sp = SlabParser::new(&p, false);
                sp.lend(hands.clone());
                let mut out = Vec::new();
                assert_eq!(sp.parse(&s, 1, &mut out), r1, "run {run} {odd:?}");
                same_rows(&one, &out);
                assert_eq!(
                    hands.offered.load(std::sync::atomic::Ordering::SeqCst),
                    piece_ends(&s).len() - 1
                );
            }
        }
    }

    #[test]
    fn a_consumer_thread_sharing_the_pieces_gives_one_pass() {
        let p = two_columns();
        let s = slab(40_000, &[]);
        let mut one = Vec::new();
        let r1 = p.parse_lines(&s, 1, &mut one);
        let q = Arc::new(Handoff::<()>::new(1));
        let c = q.clone();
        let consumer = std::thread::spawn(move || {
            let mut ran = 0;
            while let Next::Task(t) = c.next() {
                t();
                ran += 1;
            }
            ran
        });
        let mut sp = SlabParser::new(&p, false);
        sp.lend(q.clone());
        for _ in 0..20 {
            let mut out = Vec::new();
            assert_eq!(sp.parse(&s, 1, &mut out), r1);
            same_rows(&one, &out);
        }
        q.finish();
        consumer.join().unwrap();
    }
}
