//! Two pieces of work side by side on native builds, one after the other in the browser.
//!
//! The page's module has no threads (wasm32 without shared memory), and a native caller may run
//! where a thread cannot be started; both get the same results, computed in turn. Only work that
//! is large enough to pay for starting a thread (tens of microseconds) should come here.

/// True where [`join`] can run its two pieces of work side by side (native builds); work that only
/// pays on two threads (a speculative half) is skipped where it is false.
pub(crate) const PARALLEL: bool = !cfg!(target_arch = "wasm32");

/// In the browser: `a`, then `b`, on this thread (see the native `join`).
#[cfg(target_arch = "wasm32")]
pub(crate) fn join<A, B: Send>(a: impl FnOnce() -> A, b: impl Fn() -> B + Sync) -> (A, B) {
    let ra = a();
    (ra, b())
}

/// Runs `a` on this thread and `b` on another one, and returns both results; when no thread can
/// be started, `b` runs after `a` on this thread (as it always does in the browser). A panic in
/// either is passed on to the caller.
#[cfg(not(target_arch = "wasm32"))]
pub(crate) fn join<A, B: Send>(a: impl FnOnce() -> A, b: impl Fn() -> B + Sync) -> (A, B) {
    std::thread::scope(|scope| match std::thread::Builder::new().spawn_scoped(scope, &b) {
        Ok(handle) => {
            let ra = a();
            let rb = handle.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic));
            (ra, rb)
        }
        Err(_) => {
            let ra = a();
            (ra, b())
        }
    })
}

/// `f` over every item, in order, the first half of the items on this thread and the second on
/// another (see [`join`]); each half starts from its own `scratch()`, which `f` may use as work
/// space (so the halves share nothing mutable).
pub(crate) fn map_halves<T: Sync, S, R: Send>(
    items: &[T],
    scratch: impl Fn() -> S + Sync,
    f: impl Fn(&mut S, &T) -> R + Sync,
) -> Vec<R> {
    let run = |part: &[T]| {
        let mut s = scratch();
        part.iter().map(|t| f(&mut s, t)).collect::<Vec<R>>()
    };
    if items.len() < 2 {
        return run(items);
    }
    let (left, right) = items.split_at(items.len() / 2);
    let (mut out, rest) = join(|| run(left), || run(right));
    out.extend(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_results_come_back_in_order() {
        let xs: Vec<u64> = (0..10_000).collect();
        let (evens, odds) = join(
            || xs.iter().filter(|&&x| x % 2 == 0).sum::<u64>(),
            || xs.iter().filter(|&&x| x % 2 == 1).sum::<u64>(),
        );
        assert_eq!((evens, odds), (24_995_000, 25_000_000));
    }

    #[test]
    fn halves_come_back_in_order_each_with_its_own_scratch() {
        for n in [0usize, 1, 2, 3, 10, 101] {
            let items: Vec<usize> = (0..n).collect();
            // The scratch counts the items its half has seen: each half starts again from 0.
            let got = map_halves(
                &items,
                || 0usize,
                |seen, &x| {
                    *seen += 1;
                    (x * x, *seen)
                },
            );
            let squares: Vec<usize> = got.iter().map(|g| g.0).collect();
            assert_eq!(squares, items.iter().map(|x| x * x).collect::<Vec<_>>());
            let restarts = got.iter().filter(|g| g.1 == 1).count();
            assert_eq!(restarts, if n >= 2 { 2 } else { n });
        }
    }

    #[test]
    fn a_panic_on_the_other_thread_reaches_the_caller() {
        let caught = std::panic::catch_unwind(|| join(|| 1, || -> u8 { panic!("inner") }));
        assert!(caught.is_err());
    }
}
