//! The memory a run records into: one array reserved for the whole run, on a huge-page
//! boundary and in huge pages where the kernel grants them.
//!
//! A run records 12 000 samples of 584 bytes, 7 MB of fresh memory. In 4 KiB pages its
//! first touch costs some 1 700 page faults, at about 2.5 µs each on the virtual machines
//! this is measured on; with transparent huge pages (Linux, where THP is `always` or, as on
//! Debian, `madvise`) and the array on a 2 MiB boundary, the faults are four. The advice is
//! only that: where it is refused, the run takes the small pages' faults.
//!
//! An earlier recorder took the faults on the other core: the loop wrote into 150 kB chunks
//! that a collector thread appended to the recording and sent back to be filled again. It
//! was slower, by a fifth of a warm run (docs/performance.md): every cache line of a
//! recycled chunk had last been read by the other core, and taking it back for the loop's
//! writes cost about 0.4 µs a sample, more than the faults it saved. The other core now
//! only has the kernel map and zero the pages after the first, once, milliseconds before
//! the loop reaches them (a huge page holds 3.6 ms of the run); measured, that makes a cold
//! run faster (0.89–0.97 of its time in interleaved runs), not slower.

use std::alloc::{self, Layout};
use std::cell::Cell;
use std::ptr::NonNull;

/// A transparent huge page on x86-64 and AArch64 (4 KiB granule) Linux.
const HUGE_PAGE: usize = 2 << 20;

/// The largest storage a thread keeps for its next array (about 110 s of recording).
const SPARE_LIMIT: usize = 64 << 20;

/// A growable array of `Copy` items whose storage, from a huge page's size on, starts on a
/// 2 MiB boundary and is advised into transparent huge pages: every 2 MiB of it can then be
/// one huge page. A `Vec` of the same size starts wherever the allocator puts it, and the
/// part before its first 2 MiB boundary and after its last is left in 4 KiB pages (up to
/// 4 MiB of a 7 MB recording; measured on the EPYC VM, first touching 7 MB took 1.9–3.7
/// ms from `malloc` and 1.9–2.0 ms aligned, docs/performance.md).
///
/// The storage of a dropped array of that size is kept by its thread for the next one (one
/// at a time, up to 64 MiB): a run after a run, as in a benchmark or a parameter sweep,
/// then writes into memory already mapped, as a `Vec` does when `malloc` reuses its heap,
/// instead of into fresh pages again.
pub struct HugePageVec<T: Copy> {
    ptr: NonNull<T>,
    len: usize,
    capacity: usize,
    storage: Option<Storage>,
}

/// One allocation, freed when dropped.
struct Storage {
    ptr: NonNull<u8>,
    layout: Layout,
    /// The thread faulting its pages in ahead of the writer, if one was started.
    prefault: Option<std::thread::JoinHandle<()>>,
}

impl Storage {
    /// Fresh storage of a non-zero-sized `layout`, advised into huge pages, and the pages
    /// after its first faulted in on another thread.
    #[allow(unsafe_code)]
    fn allocate(layout: Layout) -> Option<Storage> {
        // SAFETY: the callers' layouts have a non-zero size.
        let ptr = NonNull::new(unsafe { alloc::alloc(layout) })?;
        let start = ptr.as_ptr() as usize;
        advise_huge_pages(start, layout.size());
        let prefault = (layout.size() > HUGE_PAGE)
            .then(|| prefault_in_background(start + HUGE_PAGE, layout.size() - HUGE_PAGE))
            .flatten();
        Some(Storage { ptr, layout, prefault })
    }
}

impl Drop for Storage {
    #[allow(unsafe_code)]
    fn drop(&mut self) {
        if let Some(thread) = self.prefault.take() {
            // Its work is only advice to the kernel; done or refused, the storage can go.
            let _ = thread.join();
        }
        // SAFETY: allocated by `Storage::allocate` with this very layout, and no other
        // thread touches it any more.
        unsafe { alloc::dealloc(self.ptr.as_ptr(), self.layout) };
    }
}

thread_local! {
    /// The storage of the last huge-page array this thread dropped.
    static SPARE: Cell<Option<Storage>> = const { Cell::new(None) };
}

/// The thread's kept storage if it fits `layout` (freed if it does not).
fn take_spare(layout: Layout) -> Option<Storage> {
    let spare = SPARE.try_with(Cell::take).ok().flatten()?;
    (spare.layout.align() == layout.align() && spare.layout.size() >= layout.size()).then_some(spare)
}

/// Keeps huge-page storage for the thread's next array (freeing what was kept before);
/// frees any other.
fn keep_spare(storage: Storage) {
    if storage.layout.align() == HUGE_PAGE && storage.layout.size() <= SPARE_LIMIT {
        // Where the thread is exiting, the storage is simply freed.
        let _ = SPARE.try_with(move |s| s.set(Some(storage)));
    }
}

// SAFETY: a `HugePageVec` owns its items and its storage as a `Vec` does.
#[allow(unsafe_code)]
unsafe impl<T: Copy + Send> Send for HugePageVec<T> {}
// SAFETY: shared access only reads, as a `Vec`'s does.
#[allow(unsafe_code)]
unsafe impl<T: Copy + Sync> Sync for HugePageVec<T> {}

impl<T: Copy> HugePageVec<T> {
    const fn empty() -> Self {
        HugePageVec { ptr: NonNull::dangling(), len: 0, capacity: 0, storage: None }
    }

    /// Room for `expected` items; if that much cannot be had, an empty array that grows
    /// (a caller asking for too much gets a slower run, not an abort).
    pub fn with_capacity(expected: usize) -> Self {
        let mut v = Self::empty();
        if expected > 0 {
            // A refusal is not an error here: the array still works, it grows.
            let _ = v.try_grow_to(expected);
        }
        v
    }

    /// The storage for `capacity` items: 2 MiB aligned from one huge page on (below that
    /// the alignment would only waste address space), `None` if it overflows.
    fn layout(capacity: usize) -> Option<Layout> {
        let layout = Layout::array::<T>(capacity).ok()?;
        if layout.size() >= HUGE_PAGE { layout.align_to(HUGE_PAGE).ok() } else { Some(layout) }
    }

    /// Moves the items into storage for at least `capacity` items (at least `len`), the
    /// thread's kept storage if it fits; false if none can be had, leaving the array as
    /// it was.
    #[allow(unsafe_code)]
    fn try_grow_to(&mut self, capacity: usize) -> bool {
        if size_of::<T>() == 0 {
            self.capacity = usize::MAX;
            return true;
        }
        let Some(layout) = Self::layout(capacity) else { return false };
        let kept = if layout.align() == HUGE_PAGE { take_spare(layout) } else { None };
        let Some(storage) = kept.or_else(|| Storage::allocate(layout)) else { return false };
        let ptr = storage.ptr.cast::<T>();
        // SAFETY: both hold at least `len` items, and they are different allocations.
        unsafe { std::ptr::copy_nonoverlapping(self.ptr.as_ptr(), ptr.as_ptr(), self.len) };
        self.capacity = storage.layout.size() / size_of::<T>();
        self.ptr = ptr;
        if let Some(old) = self.storage.replace(storage) {
            keep_spare(old);
        }
        true
    }

    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Appends `item`, doubling the storage when it is full.
    #[inline]
    #[allow(unsafe_code)]
    pub fn push(&mut self, item: T) {
        if self.len == self.capacity {
            self.grow_one();
        }
        // SAFETY: len < capacity, so the slot lies inside the storage.
        unsafe { self.ptr.as_ptr().add(self.len).write(item) };
        self.len += 1;
    }

    /// Doubles the storage (out of line, as `Vec`'s: inline, the growth kept the compiler
    /// from building a pushed item in place, and each push copied it through `memcpy`).
    #[cold]
    #[inline(never)]
    fn grow_one(&mut self) {
        let wanted = self.capacity.saturating_mul(2).max(4);
        if !self.try_grow_to(wanted) {
            alloc::handle_alloc_error(Self::layout(wanted).unwrap_or(Layout::new::<T>()));
        }
    }

    #[allow(unsafe_code)]
    pub fn as_slice(&self) -> &[T] {
        // SAFETY: the first `len` items are initialised, and `ptr` is non-null and aligned
        // (dangling only while `len` is 0 or the items are zero-sized).
        unsafe { std::slice::from_raw_parts(self.ptr.as_ptr(), self.len) }
    }
}

impl<T: Copy> Drop for HugePageVec<T> {
    fn drop(&mut self) {
        if let Some(storage) = self.storage.take() {
            keep_spare(storage);
        }
    }
}

impl<T: Copy> std::ops::Deref for HugePageVec<T> {
    type Target = [T];
    fn deref(&self) -> &[T] {
        self.as_slice()
    }
}

impl<'a, T: Copy> IntoIterator for &'a HugePageVec<T> {
    type Item = &'a T;
    type IntoIter = std::slice::Iter<'a, T>;
    fn into_iter(self) -> Self::IntoIter {
        self.as_slice().iter()
    }
}

impl<T: Copy> FromIterator<T> for HugePageVec<T> {
    fn from_iter<I: IntoIterator<Item = T>>(items: I) -> Self {
        let items = items.into_iter();
        let mut v = Self::with_capacity(items.size_hint().0);
        for item in items {
            v.push(item);
        }
        v
    }
}

impl<T: Copy> Clone for HugePageVec<T> {
    fn clone(&self) -> Self {
        self.iter().copied().collect()
    }
}

impl<T: Copy + std::fmt::Debug> std::fmt::Debug for HugePageVec<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.iter()).finish()
    }
}

impl<T: Copy + PartialEq> PartialEq for HugePageVec<T> {
    fn eq(&self, other: &Self) -> bool {
        self.as_slice() == other.as_slice()
    }
}

/// Asks the kernel to back the whole 2 MiB pages of `[start, start + size)` with
/// transparent huge pages; whether it took the advice (it does not where the kernel has no
/// THP, or where the range holds no whole huge page).
#[cfg(target_os = "linux")]
#[allow(unsafe_code)]
fn advise_huge_pages(start: usize, size: usize) -> bool {
    let (first, last) = (start.div_ceil(HUGE_PAGE) * HUGE_PAGE, (start + size) / HUGE_PAGE * HUGE_PAGE);
    if last <= first {
        return false;
    }
    // SAFETY: MADV_HUGEPAGE is advice: it changes how the kernel backs these pages, never
    // their contents or whether they may be accessed, and the range lies inside memory the
    // array owns.
    unsafe { libc::madvise(first as *mut libc::c_void, last - first, libc::MADV_HUGEPAGE) == 0 }
}

#[cfg(not(target_os = "linux"))]
fn advise_huge_pages(_: usize, _: usize) -> bool {
    false
}

/// Faults `[start, start + len)` in, zero-filled, on a thread of its own
/// (`MADV_POPULATE_WRITE`, Linux 5.14 and later), so that the writer, which starts at the
/// storage's first page, finds the later ones mapped: the kernel's zeroing of fresh pages
/// (about 0.2 ms per huge page on the EPYC VM) then runs on the other core while the run
/// fills the first page. `None` where no thread can be started.
#[cfg(target_os = "linux")]
#[allow(unsafe_code)]
fn prefault_in_background(start: usize, len: usize) -> Option<std::thread::JoinHandle<()>> {
    let populate = move || {
        // SAFETY: populating is advice too: it maps the range's missing pages zero-filled
        // and changes no byte of a page that is there, and the range lies inside storage
        // that outlives this thread (`Storage::drop` joins it). A kernel without
        // MADV_POPULATE_WRITE refuses it, and the writer takes the faults itself.
        unsafe { libc::madvise(start as *mut libc::c_void, len, libc::MADV_POPULATE_WRITE) };
    };
    std::thread::Builder::new().name("recorder-prefault".into()).spawn(populate).ok()
}

#[cfg(not(target_os = "linux"))]
fn prefault_in_background(_: usize, _: usize) -> Option<std::thread::JoinHandle<()>> {
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reserved_array_holds_the_run_without_moving_on_a_huge_page_boundary() {
        let mut v = HugePageVec::<[f64; 73]>::with_capacity(12_000);
        assert!(v.capacity() >= 12_000);
        for i in 0..12_000 {
            v.push([i as f64; 73]);
        }
        assert_eq!(v.as_ptr() as usize % HUGE_PAGE, 0);
        assert_eq!(v.capacity(), 12_000, "it never grew");
        assert_eq!((v.len(), v[11_999][72], v[5][0]), (12_000, 11_999.0, 5.0));
    }

    #[test]
    fn more_than_can_be_had_gives_an_array_that_grows() {
        let mut v = HugePageVec::<[u8; 4096]>::with_capacity(usize::MAX >> 12);
        assert_eq!(v.capacity(), 0);
        v.push([7; 4096]);
        assert_eq!(v[0][0], 7);
    }

    /// Past its capacity the array grows, across the huge-page threshold, keeping every
    /// item; clones and collections are equal item for item.
    #[test]
    fn it_grows_keeping_its_items() {
        let mut v = HugePageVec::with_capacity(3);
        let items: Vec<u64> = (0..600_000).map(|i| i * 3 + 1).collect();
        for &x in &items {
            v.push(x);
        }
        assert_eq!(v.as_slice(), &items[..]);
        assert!(v.capacity() >= items.len());
        assert_eq!(v.as_ptr() as usize % HUGE_PAGE, 0, "4.8 MB is past a huge page");
        let copy = v.clone();
        assert_eq!(copy.as_slice(), v.as_slice());
        assert_eq!((&copy).into_iter().count(), items.len());
        let collected: HugePageVec<u64> = items.iter().copied().collect();
        assert_eq!(collected.as_slice(), v.as_slice());
        let mut empty = HugePageVec::<u8>::with_capacity(0);
        assert!(empty.is_empty() && format!("{empty:?}") == "[]");
        empty.push(9);
        assert_eq!(format!("{empty:?}"), "[9]");
        let mut nothing = HugePageVec::<()>::with_capacity(5);
        for _ in 0..10 {
            nothing.push(());
        }
        assert_eq!(nothing.len(), 10);
    }

    /// A thread's next huge-page array of the same size or smaller takes the storage of its
    /// last one (memory already mapped); a small array between them leaves it be, a larger
    /// one gets storage of its own; another thread has its own.
    #[test]
    fn the_next_array_reuses_the_last_ones_storage() {
        let first = HugePageVec::<[f64; 73]>::with_capacity(12_000);
        let at = first.as_ptr();
        drop(first);
        drop(HugePageVec::<u64>::with_capacity(10));
        let mut second = HugePageVec::<[f64; 73]>::with_capacity(6_000);
        assert_eq!(second.as_ptr(), at, "the kept storage is taken");
        assert!(second.capacity() >= 12_000, "with all its room: {}", second.capacity());
        second.push([1.0; 73]);
        drop(second);
        // The storage is this thread's spare now; another thread's array gets its own.
        let elsewhere = std::thread::spawn(|| HugePageVec::<[f64; 73]>::with_capacity(12_000).as_ptr() as usize);
        assert_ne!(elsewhere.join().ok(), Some(at as usize));
        let larger = HugePageVec::<[f64; 73]>::with_capacity(24_000);
        assert!(larger.capacity() >= 24_000 && (larger.as_ptr() as usize).is_multiple_of(HUGE_PAGE));
    }

    /// Where the kernel offers transparent huge pages on advice, it takes ours.
    #[cfg(target_os = "linux")]
    #[test]
    fn the_kernel_takes_the_advice_where_it_offers_huge_pages() {
        let setting = std::fs::read_to_string("/sys/kernel/mm/transparent_hugepage/enabled").unwrap_or_default();
        let v = HugePageVec::<u8>::with_capacity(8 << 20);
        let taken = advise_huge_pages(v.as_ptr() as usize, v.capacity());
        if setting.contains("[always]") || setting.contains("[madvise]") {
            assert!(taken, "THP is `{}` but the advice was refused", setting.trim());
        } else {
            eprintln!("SKIPPED: transparent huge pages are `{}` here", setting.trim());
        }
    }
}
