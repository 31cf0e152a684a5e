//! The clock: `std::time` natively; in the browser (wasm32, where `std::time::Instant::now`
//! panics) the same types from `web-time`, which read `performance.now()` and `Date.now()`.

#[cfg(not(target_arch = "wasm32"))]
pub use std::time::{Instant, SystemTime};
#[cfg(target_arch = "wasm32")]
pub use web_time::{Instant, SystemTime};
