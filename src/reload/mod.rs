//! Hot reload: watch every file a graph uses, rebuild beside the running state, swap only when
//! everything succeeded, and keep rendering the last good state otherwise.

mod live;
#[cfg(feature = "native")]
mod watch;

pub use live::{LiveGraph, ReloadOutcome};
#[cfg(feature = "native")]
pub use watch::{Changes, Watcher, DEFAULT_DEBOUNCE};
