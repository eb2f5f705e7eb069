//! The prediction's work per sample is independent of every other sample's: it is spread over
//! the machine's cores, in contiguous chunks, the results kept in order.

use std::sync::atomic::{AtomicBool, Ordering};

/// Fewer items than this are done on the calling thread: a thread costs more than they do.
const FEWEST_PER_THREAD: usize = 64;

/// The threads to spread over.
fn threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get()).min(16)
}

/// `f` of each item, in order.
pub(super) fn map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let threads = threads().min(items.len() / FEWEST_PER_THREAD).max(1);
    if threads == 1 {
        return items.iter().map(f).collect();
    }
    let chunk = items.len().div_ceil(threads);
    std::thread::scope(|scope| {
        let f = &f;
        let each: Vec<_> = items.chunks(chunk).map(|c| scope.spawn(move || c.iter().map(f).collect::<Vec<R>>())).collect();
        let mut out = Vec::with_capacity(items.len());
        for handle in each {
            match handle.join() {
                Ok(part) => out.extend(part),
                Err(panic) => std::panic::resume_unwind(panic),
            }
        }
        out
    })
}

/// `f` of each index below `count`, in order.
pub(super) fn map_range<R: Send>(count: usize, f: impl Fn(usize) -> R + Sync) -> Vec<R> {
    let indices: Vec<usize> = (0..count).collect();
    map(&indices, |&i| f(i))
}

/// The largest `f` over the items (0 for none), where every `f` is at least 0; once it passes
/// `enough`, a value past `enough` is returned without looking further.
pub(super) fn max<T: Sync>(items: &[T], enough: f64, f: impl Fn(&T) -> f64 + Sync) -> f64 {
    let threads = threads().min(items.len() / FEWEST_PER_THREAD).max(1);
    let stop = AtomicBool::new(false);
    let worst = |chunk: &[T]| {
        let mut worst: f64 = 0.0;
        for (k, item) in chunk.iter().enumerate() {
            worst = worst.max(f(item));
            if worst > enough {
                stop.store(true, Ordering::Relaxed);
                break;
            }
            if k % 32 == 0 && stop.load(Ordering::Relaxed) {
                break;
            }
        }
        worst
    };
    if threads == 1 {
        return worst(items);
    }
    let chunk = items.len().div_ceil(threads);
    std::thread::scope(|scope| {
        let worst = &worst;
        let each: Vec<_> = items.chunks(chunk).map(|c| scope.spawn(move || worst(c))).collect();
        each.into_iter().map(|h| h.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic))).fold(0.0, f64::max)
    })
}

#[cfg(test)]
mod tests {
    /// A panic on one of the threads the work is spread over is the caller's error, not its
    /// panic and not a result made without it.
    #[test]
    fn a_panic_on_a_worker_thread_is_a_typed_error() {
        let items: Vec<usize> = (0..1000).collect();
        let failed = super::super::caught(|| super::map(&items, |&i| if i == 900 { panic!("sample {i} failed") } else { i }));
        match failed {
            Err(crate::Error::Prediction(what)) => assert!(what.contains("sample 900 failed"), "{what}"),
            other => panic!("{:?}", other.map(|v| v.len())),
        }
        let maxed = super::super::caught(|| super::max(&items, f64::INFINITY, |&i| if i == 10 { panic!("at {i}") } else { i as f64 }));
        assert!(matches!(maxed, Err(crate::Error::Prediction(_))));
        assert_eq!(super::super::caught(|| super::map(&items, |&i| i * 2)).unwrap()[999], 1998);
    }
}
