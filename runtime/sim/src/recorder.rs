//! The memory a run records into: one vector reserved for the whole run, in huge pages
//! where the kernel grants them.
//!
//! A run records 12 000 samples of 584 bytes, 7 MB of fresh memory. In 4 KiB pages its
//! first touch costs some 1 700 page faults, at about 2.5 µs each on the virtual machines
//! this is measured on; with transparent huge pages (Linux, where THP is `always` or, as on
//! Debian, `madvise`) most of the vector is in 2 MiB pages and the faults are a few. The
//! advice is only that: where it is refused, the run takes the small pages' faults.
//!
//! An earlier recorder took the faults on the other core: the loop wrote into 150 kB chunks
//! that a collector thread appended to the recording and sent back to be filled again. It
//! was slower, by a fifth of a warm run (docs/performance.md): every cache line of a
//! recycled chunk had last been read by the other core, and taking it back for the loop's
//! writes cost about 0.4 µs a sample, more than the faults it saved.

/// An empty vector with room for `expected` items, advised into huge pages; if that much
/// cannot be had, an empty one that grows (a caller asking for too much gets a slower run,
/// not an abort).
pub fn reserve<T>(expected: usize) -> Vec<T> {
    let mut v = Vec::new();
    if v.try_reserve_exact(expected).is_ok() {
        advise_huge_pages(&v);
    }
    v
}

/// Asks the kernel to back `v`'s spare capacity with transparent huge pages; whether it
/// took the advice (it does not where the kernel has no THP).
#[cfg(target_os = "linux")]
#[allow(unsafe_code)]
fn advise_huge_pages<T>(v: &Vec<T>) -> bool {
    const PAGE: usize = 4096;
    let start = v.as_ptr() as usize;
    let end = start + v.capacity() * size_of::<T>();
    // The whole pages inside the allocation: madvise takes page-aligned ranges only.
    let (first, last) = (start.div_ceil(PAGE) * PAGE, end / PAGE * PAGE);
    if last <= first {
        return false;
    }
    // SAFETY: MADV_HUGEPAGE is advice: it changes how the kernel backs these pages, never
    // their contents or whether they may be accessed, and the range lies inside memory `v`
    // owns (and nothing reads its uninitialised part).
    unsafe { libc::madvise(first as *mut libc::c_void, last - first, libc::MADV_HUGEPAGE) == 0 }
}

#[cfg(not(target_os = "linux"))]
fn advise_huge_pages<T>(_: &Vec<T>) -> bool {
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reserved_vector_holds_the_run_without_moving() {
        let mut v = reserve::<[f64; 73]>(12_000);
        assert!(v.capacity() >= 12_000);
        let start = v.as_ptr();
        for i in 0..12_000 {
            v.push([i as f64; 73]);
        }
        assert_eq!(v.as_ptr(), start);
        assert_eq!(v[11_999][72], 11_999.0);
    }

    #[test]
    fn more_than_can_be_had_gives_a_vector_that_grows() {
        let mut v = reserve::<[u8; 4096]>(usize::MAX >> 12);
        assert_eq!(v.capacity(), 0);
        v.push([7; 4096]);
        assert_eq!(v[0][0], 7);
    }

    /// Where the kernel offers transparent huge pages on advice, it takes ours.
    #[cfg(target_os = "linux")]
    #[test]
    fn the_kernel_takes_the_advice_where_it_offers_huge_pages() {
        let setting = std::fs::read_to_string("/sys/kernel/mm/transparent_hugepage/enabled").unwrap_or_default();
        let v = Vec::<u8>::with_capacity(8 << 20);
        let taken = advise_huge_pages(&v);
        if setting.contains("[always]") || setting.contains("[madvise]") {
            assert!(taken, "THP is `{}` but the advice was refused", setting.trim());
        } else {
            eprintln!("SKIPPED: transparent huge pages are `{}` here", setting.trim());
        }
    }
}
