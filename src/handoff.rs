//! Two threads in a pipeline and the idle time between them.
//!
//! `wbv analyze` reads a log on one thread and weights it on another. The
//! reader is the slower stage (parsing text costs more than the IIR
//! filters), so the weighting thread waits for blocks about a quarter of the
//! time. [`Handoff`] is the queue between the two with a second lane: the
//! producer may *offer* [`Task`]s (parts of its own work, such as the back
//! pieces of a slab of lines), which the consumer runs only while it has no
//! item to take, and which the producer takes back ([`SpareHands::reclaim`])
//! and runs itself when nobody has started them. No third thread, so no
//! third busy thread on two cores, and no spinning: both sides block on one
//! mutex and two condition variables.
//!
//! Items keep their order (the consumer's filters are sequential); tasks are
//! taken by the consumer newest first and reclaimed by the producer oldest
//! first, so the two ends of an offered batch are worked from opposite ends
//! and meet in the middle.

use std::collections::VecDeque;
use std::sync::{Condvar, Mutex, MutexGuard};

/// A piece of work another thread may run (or its owner, if nobody did).
pub type Task = Box<dyn FnOnce() + Send>;

/// Spare capacity on another thread.
pub trait SpareHands: Send + Sync {
    /// Offer `task`; it may start on the other thread at any moment.
    fn offer(&self, task: Task);
    /// Take back the oldest offered task nobody has started (`None`: every
    /// offered task has started or been taken back). A task taken back is
    /// the caller's to run (or drop).
    fn reclaim(&self) -> Option<Task>;
}

/// What the consumer gets next from [`Handoff::next`].
pub enum Next<T> {
    /// The next item, in the order pushed.
    Item(T),
    /// An offered task to run while no item is queued.
    Task(Task),
    /// The producer finished and every item was taken.
    End,
}

/// A bounded single-producer single-consumer queue with a lane of offered
/// tasks (see the [module docs](self)).
pub struct Handoff<T> {
    state: Mutex<State<T>>,
    /// The consumer waits here for an item, a task or the end.
    work: Condvar,
    /// The producer waits here for room in the queue.
    room: Condvar,
    capacity: usize,
}

struct State<T> {
    items: VecDeque<T>,
    tasks: VecDeque<Task>,
    /// No more items will come.
    finished: bool,
    /// The consumer is gone: items are refused (tasks stay to be reclaimed).
    abandoned: bool,
}

impl<T> std::fmt::Debug for Handoff<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Handoff")
            .field("capacity", &self.capacity)
            .finish()
    }
}

impl<T: Send> Handoff<T> {
    /// A queue holding at most `capacity` items (at least one).
    pub fn new(capacity: usize) -> Handoff<T> {
        Handoff {
            state: Mutex::new(State {
                items: VecDeque::with_capacity(capacity.max(1)),
                tasks: VecDeque::new(),
                finished: false,
                abandoned: false,
            }),
            work: Condvar::new(),
            room: Condvar::new(),
            capacity: capacity.max(1),
        }
    }

    fn lock(&self) -> MutexGuard<'_, State<T>> {
        // a panic elsewhere cannot leave the state half-updated (every
        // update is a single push, pop or flag), so a poisoned lock is usable
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Producer: queue `item`, waiting while the queue is full. Gives the
    /// item back when the consumer has [abandoned](Handoff::abandon) the queue.
    pub fn push(&self, item: T) -> Result<(), T> {
        let mut s = self.lock();
        while s.items.len() >= self.capacity && !s.abandoned {
            s = self.room.wait(s).unwrap_or_else(|e| e.into_inner());
        }
        if s.abandoned {
            return Err(item);
        }
        s.items.push_back(item);
        drop(s);
        self.work.notify_one();
        Ok(())
    }

    /// Producer: no more items (the consumer gets [`Next::End`] once the
    /// queue is empty).
    pub fn finish(&self) {
        self.lock().finished = true;
        self.work.notify_one();
    }

    /// Consumer: the next item; while none is queued, the newest offered
    /// task; while neither, wait. [`Next::End`] after [`Handoff::finish`]
    /// once the queue is empty.
    pub fn next(&self) -> Next<T> {
        let mut s = self.lock();
        loop {
            if let Some(item) = s.items.pop_front() {
                drop(s);
                self.room.notify_one();
                return Next::Item(item);
            }
            if let Some(task) = s.tasks.pop_back() {
                return Next::Task(task);
            }
            if s.finished {
                return Next::End;
            }
            s = self.work.wait(s).unwrap_or_else(|e| e.into_inner());
        }
    }

    /// Consumer: take no more items; a waiting or later [`Handoff::push`]
    /// fails, so the producer stops. Offered tasks stay for the producer to
    /// reclaim.
    pub fn abandon(&self) {
        let mut s = self.lock();
        s.abandoned = true;
        s.items.clear();
        drop(s);
        self.room.notify_all();
    }
}

impl<T: Send> SpareHands for Handoff<T> {
    fn offer(&self, task: Task) {
        self.lock().tasks.push_back(task);
        self.work.notify_one();
    }

    fn reclaim(&self) -> Option<Task> {
        self.lock().tasks.pop_front()
    }
}

/// A thread of its own whose only work is offered tasks (the reader's
/// helper when no consumer lends its hands, as in [`crate::signal::RowParser::FusedParallel`]).
/// The thread ends when this is dropped.
pub struct HelperThread {
    hands: std::sync::Arc<Handoff<()>>,
    handle: Option<std::thread::JoinHandle<()>>,
}

impl std::fmt::Debug for HelperThread {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("HelperThread").finish()
    }
}

impl HelperThread {
    /// Start the thread; `None` when the system has none to give.
    pub fn spawn(name: &str) -> Option<HelperThread> {
        let hands = std::sync::Arc::new(Handoff::<()>::new(1));
        let h = hands.clone();
        let handle = std::thread::Builder::new()
            .name(name.into())
            .spawn(move || {
                while let Next::Task(task) = h.next() {
                    task();
                }
            })
            .ok()?;
        Some(HelperThread {
            hands,
            handle: Some(handle),
        })
    }

    /// Its hands, to offer work to.
    pub fn hands(&self) -> std::sync::Arc<dyn SpareHands> {
        self.hands.clone()
    }
}

impl Drop for HelperThread {
    fn drop(&mut self) {
        self.hands.finish();
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::Arc;

    #[test]
    fn items_in_order_then_end() {
        let q = Arc::new(Handoff::new(2));
        let p = q.clone();
        let producer = std::thread::spawn(move || {
            for i in 0..1000 {
                p.push(i).unwrap();
            }
            p.finish();
        });
        let mut got = Vec::new();
        loop {
            match q.next() {
                Next::Item(i) => got.push(i),
                Next::Task(_) => panic!("no task was offered"),
                Next::End => break,
            }
        }
        producer.join().unwrap();
        assert_eq!(got, (0..1000).collect::<Vec<_>>());
    }

    #[test]
    fn tasks_wait_behind_items_newest_first_and_reclaim_takes_the_oldest() {
        let q = Handoff::new(4);
        let log = Arc::new(Mutex::new(Vec::new()));
        for k in 0..3 {
            let l = log.clone();
            q.offer(Box::new(move || l.lock().unwrap().push(k)));
        }
        q.push(10).unwrap();
        // an item first, however many tasks are offered
        assert!(matches!(q.next(), Next::Item(10)));
        // the producer takes back the oldest, the consumer the newest
        q.reclaim().unwrap()();
        match q.next() {
            Next::Task(t) => t(),
            _ => panic!("a task is offered"),
        }
        assert_eq!(*log.lock().unwrap(), vec![0, 2]);
        q.reclaim().unwrap()();
        assert!(q.reclaim().is_none());
        assert_eq!(*log.lock().unwrap(), vec![0, 2, 1]);
        q.finish();
        assert!(matches!(q.next(), Next::End));
    }

    #[test]
    fn an_abandoned_queue_refuses_items_and_frees_a_waiting_producer() {
        let q = Arc::new(Handoff::new(1));
        q.push(1).unwrap();
        let p = q.clone();
        // the queue is full: this push waits until the consumer abandons it
        let producer = std::thread::spawn(move || p.push(2));
        std::thread::sleep(std::time::Duration::from_millis(20));
        q.abandon();
        assert_eq!(producer.join().unwrap(), Err(2));
        assert_eq!(q.push(3), Err(3));
        // tasks can still be reclaimed
        q.offer(Box::new(|| {}));
        assert!(q.reclaim().is_some());
    }

    #[test]
    fn debug_names_the_type() {
        assert_eq!(
            format!("{:?}", Handoff::<u8>::new(3)),
            "Handoff { capacity: 3 }"
        );
        let h = HelperThread::spawn("test-debug").unwrap();
        assert_eq!(format!("{h:?}"), "HelperThread");
    }

    #[test]
    fn a_helper_thread_runs_what_is_offered_and_stops_when_dropped() {
        let helper = HelperThread::spawn("test-helper").unwrap();
        let hands = helper.hands();
        let ran = Arc::new(AtomicUsize::new(0));
        let (tx, rx) = std::sync::mpsc::channel();
        for _ in 0..50 {
            let (r, tx) = (ran.clone(), tx.clone());
            hands.offer(Box::new(move || {
                r.fetch_add(1, Ordering::SeqCst);
                let _ = tx.send(());
            }));
        }
        drop(tx);
        // every task runs exactly once, on the helper or here
        let mut here = 0;
        while let Some(t) = hands.reclaim() {
            t();
            here += 1;
        }
        assert_eq!(rx.iter().count(), 50);
        assert_eq!(ran.load(Ordering::SeqCst), 50);
        assert!(here <= 50);
        // dropping it ends and joins the thread (which held the other handle)
        assert_eq!(std::sync::Arc::strong_count(&hands), 3);
        drop(helper);
        assert_eq!(std::sync::Arc::strong_count(&hands), 1);
    }
}
