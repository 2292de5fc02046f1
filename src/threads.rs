//! Scoped threads whose results come back in input order, for the stages
//! that split independent work over the cores (KB parsing, KB lints) and
//! must print the same output whatever the scheduling.

/// Runs `work` on every part, each on its own scoped thread, and returns
/// the results in the order of `parts`. A panic in a worker is resumed on
/// the calling thread, as if the work had run there.
pub(crate) fn map_in_order<T: Sync, R: Send>(parts: &[T], work: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let work = &work;
    std::thread::scope(|scope| {
        let handles: Vec<_> = parts
            .iter()
            .map(|part| scope.spawn(move || work(part)))
            .collect();
        handles
            .into_iter()
            .map(|handle| match handle.join() {
                Ok(result) => result,
                Err(panic) => std::panic::resume_unwind(panic),
            })
            .collect()
    })
}

/// The cores this process may use (1 when the system cannot tell).
pub(crate) fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}
