//! Hot reload: watch every file a graph uses, rebuild beside the running state, swap only when
//! everything succeeded, and keep rendering the last good state otherwise.

mod live;
mod watch;

pub use live::{LiveGraph, ReloadOutcome};
pub use watch::{Changes, Watcher, DEFAULT_DEBOUNCE};
