//! The process's memory, for `--memory`: the planner's limit is checked
//! against what the operating system holds for the process, not an
//! estimate of the search's states.

use crate::planner::MemoryProbe;

/// The probe the command line passes to the planner.
pub fn probe() -> MemoryProbe {
    MemoryProbe(resident_bytes)
}

/// The resident set size: on Linux the second field of
/// `/proc/self/statm` (pages) times the page size; elsewhere unknown.
pub fn resident_bytes() -> Option<usize> {
    #[cfg(target_os = "linux")]
    {
        let statm = std::fs::read_to_string("/proc/self/statm").ok()?;
        let pages: usize = statm.split_whitespace().nth(1)?.parse().ok()?;
        Some(pages.saturating_mul(page_size()))
    }
    #[cfg(not(target_os = "linux"))]
    {
        None
    }
}

#[cfg(target_os = "linux")]
fn page_size() -> usize {
    static PAGE: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
    // SAFETY: `sysconf` only reads a configuration value.
    *PAGE.get_or_init(|| match unsafe { libc::sysconf(libc::_SC_PAGESIZE) } {
        n if n > 0 => n as usize,
        _ => 4096,
    })
}

#[cfg(test)]
mod tests {
    #[test]
    #[cfg(target_os = "linux")]
    fn the_resident_set_grows_with_what_is_held() {
        let before = super::resident_bytes().expect("statm");
        let held: Vec<u8> = vec![1; 64 << 20];
        let after = super::resident_bytes().expect("statm");
        assert!(held.iter().all(|&b| b == 1));
        assert!(after >= before + (60 << 20), "{before} -> {after}");
    }
}
