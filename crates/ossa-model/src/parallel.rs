//! Two independent jobs at once where there are threads (rayon), one after the other where
//! there are not (the web build): a large file's load parses its clip while the skeleton is
//! built, and frees what it read while the caller goes on.

/// Runs `a` and `b`, in parallel when the `parallel` feature is on, and returns both results.
pub fn join<A, B, RA, RB>(a: A, b: B) -> (RA, RB)
where
    A: FnOnce() -> RA + Send,
    B: FnOnce() -> RB + Send,
    RA: Send,
    RB: Send,
{
    #[cfg(feature = "parallel")]
    {
        rayon::join(a, b)
    }
    #[cfg(not(feature = "parallel"))]
    {
        (a(), b())
    }
}

/// Drops `value` on a worker thread when there is one (freeing 10^5 nodes of parsed JSON took
/// a seventh of a large file's load), here otherwise.
pub fn drop_in_background<T: Send + 'static>(value: T) {
    #[cfg(feature = "parallel")]
    rayon::spawn(move || drop(value));
    #[cfg(not(feature = "parallel"))]
    drop(value);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn join_returns_both_results_in_order() {
        let data = [1, 2, 3];
        let (sum, len) = join(|| data.iter().sum::<i32>(), || data.len());
        assert_eq!((sum, len), (6, 3));
    }

    #[test]
    fn a_value_dropped_in_the_background_is_dropped() {
        let (tx, rx) = std::sync::mpsc::channel::<()>();
        // The sender is dropped with the value, which closes the channel.
        drop_in_background(tx);
        let got = rx.recv_timeout(std::time::Duration::from_secs(10));
        assert_eq!(got, Err(std::sync::mpsc::RecvTimeoutError::Disconnected));
    }
}
