//! Two pieces of work side by side on native builds, one after the other in the browser.
//!
//! The page's module has no threads (wasm32 without shared memory), and a native caller may run
//! where a thread cannot be started; both get the same results, computed in turn. Only work that
//! is large enough to pay for starting a thread (tens of microseconds) should come here.

/// Runs `a` on this thread and `b` on another one (native builds), and returns both results. In
/// the browser, or when no thread can be started, `b` runs after `a` on this thread. A panic in
/// either is passed on to the caller.
pub(crate) fn join<A, B: Send>(a: impl FnOnce() -> A, b: impl Fn() -> B + Sync) -> (A, B) {
    if cfg!(target_arch = "wasm32") {
        let ra = a();
        return (ra, b());
    }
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
    fn a_panic_on_the_other_thread_reaches_the_caller() {
        let caught = std::panic::catch_unwind(|| join(|| 1, || -> u8 { panic!("inner") }));
        assert!(caught.is_err());
    }
}
