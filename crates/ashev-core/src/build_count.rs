//! Test-only counters of the costly builds (a drive cycle, a road, a gearbox map looked up and read),
//! per thread, so that a test can check that a variant's run builds each once.

use std::cell::Cell;

/// What is counted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Build {
    /// [`crate::cycle::DriveCycle::build`].
    Cycle,
    /// [`crate::road::Road::build`].
    Road,
    /// [`crate::map_file::load`] of a gearbox map.
    GearboxMap,
}

thread_local! {
    static COUNTS: Cell<[u32; 3]> = const { Cell::new([0; 3]) };
}

/// One more build of `what` on this thread.
pub(crate) fn note(what: Build) {
    COUNTS.with(|c| {
        let mut n = c.get();
        n[what as usize] += 1;
        c.set(n);
    });
}

/// The builds of `what` on this thread so far.
pub(crate) fn count(what: Build) -> u32 {
    COUNTS.with(|c| c.get()[what as usize])
}
