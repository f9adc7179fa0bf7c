//! The thread pool a call runs on: its own `threads`, else the one `set_num_threads` made,
//! else rayon's global pool (one thread per core).

use std::sync::{Arc, Mutex};

use rayon::{ThreadPool, ThreadPoolBuilder};

static DEFAULT: Mutex<Option<Arc<ThreadPool>>> = Mutex::new(None);

fn pool(threads: usize) -> Result<Arc<ThreadPool>, String> {
    ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map(Arc::new)
        .map_err(|e| format!("starting {threads} threads: {e}"))
}

/// Makes later calls without `threads` use `threads` threads; `None` restores one per core.
pub fn set_default(threads: Option<usize>) -> Result<(), String> {
    let new = threads.map(pool).transpose()?;
    *DEFAULT.lock().unwrap_or_else(|p| p.into_inner()) = new;
    Ok(())
}

/// Runs `work` on the pool for `threads`.
pub fn run<T: Send>(threads: Option<usize>, work: impl FnOnce() -> T + Send) -> Result<T, String> {
    let chosen = match threads {
        Some(n) => Some(pool(n)?),
        None => DEFAULT.lock().unwrap_or_else(|p| p.into_inner()).clone(),
    };
    Ok(match chosen {
        Some(p) => p.install(work),
        None => work(),
    })
}
