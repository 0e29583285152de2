//! An ordered parallel pipeline: items are produced on every worker thread
//! and consumed one at a time, in order, by whichever worker finds the next
//! one ready — the shape of every node file writer (chunks of nodes are
//! computed and encoded in parallel, and written in order).
//!
//! There is no barrier between batches: a worker that has produced an item
//! takes the next one straight away, and the writing happens in between on
//! whichever thread holds the consumer. Only a bounded window of items is in
//! flight, so memory does not grow with the item count even when the
//! consumer (a slow disk) falls behind. Buffers are recycled, so their pages
//! are faulted in once, not for every item.
//!
//! Nothing here waits on work that no thread is doing, so the pipeline may be
//! run from inside a rayon pool that is busy with other jobs (`convert` runs
//! one file per worker): a worker blocks only while every item of the window
//! is claimed by a running producer or is being consumed. That holds as long
//! as producing and consuming do not themselves wait on rayon jobs (no
//! `par_iter` inside them): a worker waiting for its jobs could pick up
//! another worker of the same pipeline on its stack, and that one could wait
//! for the item the first is holding.

use std::collections::BTreeMap;
use std::sync::{Condvar, Mutex, MutexGuard, PoisonError};

/// What the workers share: the claims, the finished items, the spare buffers.
struct Queue<T, E> {
    /// The next item index to hand to a producer.
    next_claim: usize,
    /// The number of items consumed so far: the next one to consume.
    next_consume: usize,
    /// Produced items not yet consumed, by index.
    ready: BTreeMap<usize, T>,
    /// Buffers of consumed items, for reuse.
    spare: Vec<T>,
    /// Why the pipeline stopped early, if it did: no more items are claimed.
    stopped: Option<Stop<E>>,
}

/// Why a pipeline stopped before its last item.
enum Stop<E> {
    /// The consumer's first error, returned to the caller.
    Failed(E),
    /// A producer or the consumer panicked; rayon carries the panic to the caller.
    Panicked,
}

/// Items in flight per worker thread by default: enough that a worker does
/// not wait for the consumer, few enough that memory stays a few chunks.
pub const ITEMS_PER_THREAD: usize = 3;

/// The default window of [`ordered`]: [`ITEMS_PER_THREAD`] per thread of the current pool.
pub fn default_window() -> usize {
    ITEMS_PER_THREAD * rayon::current_num_threads()
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Produces items `0..count` in parallel on the current rayon pool and
/// consumes them in index order, at most `window` items in flight.
///
/// `produce(i, state, item)` fills `item` (a recycled buffer: clear it
/// first) for index `i`, with a per-worker `state` from `init`. `consume(i,
/// item)` takes them in order, one at a time; its first error stops the
/// pipeline and is returned. A panic in either is propagated.
pub fn ordered<T, S, E>(
    count: usize,
    window: usize,
    init: impl Fn() -> S + Sync,
    produce: impl Fn(usize, &mut S, &mut T) + Sync,
    consume: impl FnMut(usize, &mut T) -> Result<(), E> + Send,
) -> Result<(), E>
where
    T: Default + Send,
    E: Send,
{
    let window = window.max(1);
    let queue = Mutex::new(Queue {
        next_claim: 0,
        next_consume: 0,
        ready: BTreeMap::new(),
        spare: Vec::new(),
        stopped: None,
    });
    let advanced = Condvar::new();
    let consumer = Mutex::new(consume);

    // Consumes every ready item in order, if no other thread is doing so.
    let drain = || loop {
        let Ok(mut consume) = consumer.try_lock() else {
            // The holder looks for ready items again after it lets go.
            return;
        };
        loop {
            let (i, mut item) = {
                let mut q = lock(&queue);
                let i = q.next_consume;
                match q.ready.remove(&i) {
                    Some(item) if q.stopped.is_none() => (i, item),
                    _ => break,
                }
            };
            let result = stop_on_panic(&queue, &advanced, || consume(i, &mut item));
            let mut q = lock(&queue);
            q.next_consume += 1;
            q.spare.push(item);
            if let Err(e) = result {
                q.stopped.get_or_insert(Stop::Failed(e));
            }
            advanced.notify_all();
        }
        drop(consume);
        // An item may have been left ready while the consumer was held.
        let q = lock(&queue);
        if q.stopped.is_some() || !q.ready.contains_key(&q.next_consume) {
            return;
        }
    };

    let worker = || {
        let mut state = init();
        loop {
            let (i, mut item) = {
                let mut q = lock(&queue);
                loop {
                    if q.stopped.is_some() || q.next_claim >= count {
                        return;
                    }
                    if q.next_claim < q.next_consume + window {
                        break;
                    }
                    q = advanced.wait(q).unwrap_or_else(PoisonError::into_inner);
                }
                let i = q.next_claim;
                q.next_claim += 1;
                (i, q.spare.pop().unwrap_or_default())
            };
            stop_on_panic(&queue, &advanced, || produce(i, &mut state, &mut item));
            lock(&queue).ready.insert(i, item);
            drain();
        }
    };

    let threads = rayon::current_num_threads().clamp(1, count.max(1));
    rayon::scope(|s| {
        for _ in 0..threads {
            s.spawn(|_| worker());
        }
    });
    match queue
        .into_inner()
        .unwrap_or_else(PoisonError::into_inner)
        .stopped
    {
        Some(Stop::Failed(e)) => Err(e),
        _ => Ok(()),
    }
}

/// Runs `f`; if it panics, stops the pipeline first, so no worker waits
/// for an item that will not come.
fn stop_on_panic<T, E, R>(
    queue: &Mutex<Queue<T, E>>,
    advanced: &Condvar,
    f: impl FnOnce() -> R,
) -> R {
    let guard = PanicStops(queue, advanced);
    let result = f();
    std::mem::forget(guard);
    result
}

/// Stops the pipeline when dropped, which [`stop_on_panic`] lets happen only in a panic.
struct PanicStops<'a, T, E>(&'a Mutex<Queue<T, E>>, &'a Condvar);

impl<T, E> Drop for PanicStops<'_, T, E> {
    fn drop(&mut self) {
        lock(self.0).stopped.get_or_insert(Stop::Panicked);
        self.1.notify_all();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// Items come out in order and complete, whatever the window and thread count.
    #[test]
    fn consumes_every_item_in_order() {
        for threads in [1, 2, 4] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            for window in [1, 2, 7] {
                let mut seen = Vec::new();
                pool.install(|| {
                    ordered(
                        100,
                        window,
                        || (),
                        |i, _, item: &mut Vec<usize>| {
                            item.clear();
                            item.extend([i, i * i]);
                        },
                        |i, item| {
                            assert_eq!(item[..], [i, i * i]);
                            seen.push(i);
                            Ok::<(), ()>(())
                        },
                    )
                })
                .unwrap();
                assert_eq!(seen, (0..100).collect::<Vec<_>>());
            }
        }
    }

    /// No more than `window` items are ever produced and not yet consumed.
    #[test]
    fn keeps_the_window() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(4)
            .build()
            .unwrap();
        let (claimed, consumed, worst) = (
            AtomicUsize::new(0),
            AtomicUsize::new(0),
            AtomicUsize::new(0),
        );
        pool.install(|| {
            ordered(
                200,
                3,
                || (),
                |_, _, _: &mut ()| {
                    let in_flight = claimed.fetch_add(1, Ordering::SeqCst) + 1
                        - consumed.load(Ordering::SeqCst);
                    worst.fetch_max(in_flight, Ordering::SeqCst);
                },
                |_, _| {
                    std::thread::sleep(std::time::Duration::from_micros(50));
                    consumed.fetch_add(1, Ordering::SeqCst);
                    Ok::<(), ()>(())
                },
            )
        })
        .unwrap();
        assert_eq!(consumed.into_inner(), 200);
        assert!(worst.into_inner() <= 3);
    }

    /// The consumer's first error stops the pipeline and is returned.
    #[test]
    fn stops_at_the_first_error() {
        let mut consumed = 0;
        let result = ordered(
            1000,
            4,
            || (),
            |_, _, _: &mut ()| {},
            |i, _| {
                consumed += 1;
                if i == 10 {
                    Err(i)
                } else {
                    Ok(())
                }
            },
        );
        assert_eq!(result, Err(10));
        assert_eq!(consumed, 11);
    }

    /// A panicking producer does not leave the others waiting: the panic reaches the caller.
    #[test]
    fn a_producer_panic_is_propagated() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            pool.install(|| {
                ordered(
                    100,
                    2,
                    || (),
                    |i, _, _: &mut ()| assert!(i != 5, "item 5"),
                    |_, _| Ok::<(), ()>(()),
                )
            })
        }));
        assert!(result.is_err());
    }

    /// Run inside a pool whose every thread runs a pipeline of its own, none waits forever.
    #[test]
    fn nests_in_a_busy_pool() {
        use rayon::prelude::*;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let sums: Vec<usize> = pool.install(|| {
            (0..8)
                .into_par_iter()
                .map(|job| {
                    let mut sum = 0;
                    ordered(
                        50,
                        2,
                        || (),
                        |i, _, item: &mut usize| *item = i + job,
                        |_, item| {
                            sum += *item;
                            Ok::<(), ()>(())
                        },
                    )
                    .unwrap();
                    sum
                })
                .collect()
        });
        assert_eq!(sums, (0..8).map(|j| 1225 + 50 * j).collect::<Vec<_>>());
    }
}
