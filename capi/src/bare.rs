//! What the library needs from a firmware when it is built without the
//! standard library: memory, from the C heap (`malloc`, `calloc`, `realloc`,
//! `free`: newlib's on a microcontroller, or the firmware's own), and an
//! end to a panic, C's `abort` (the engine does not panic on any program or
//! percept; running out of memory does).

use core::alloc::{GlobalAlloc, Layout};
use core::ptr::null_mut;

unsafe extern "C" {
    fn malloc(size: usize) -> *mut u8;
    fn realloc(ptr: *mut u8, size: usize) -> *mut u8;
    fn free(ptr: *mut u8);
}

/// The alignment `malloc` guarantees on every target with a heap (that of
/// `max_align_t`, at least 8).
const MALLOC_ALIGN: usize = 8;

/// The size of the pointer kept before an over-aligned block.
const WORD: usize = size_of::<*mut u8>();

/// The C heap as Rust's allocator. A block aligned beyond `malloc`'s (the
/// tie-break stream's buffer asks for 16) is carved out of a larger one,
/// with the pointer `malloc` returned kept in the word before it.
struct CHeap;

// SAFETY: every block returned is at least `layout.size()` bytes aligned to
// `layout.align()`, or null; `dealloc` and `realloc` are given only blocks
// `alloc` returned, with their layout, and free what `malloc` returned.
unsafe impl GlobalAlloc for CHeap {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if layout.align() <= MALLOC_ALIGN {
            // SAFETY: any size may be asked of `malloc`.
            return unsafe { malloc(layout.size()) };
        }
        // `raw` is aligned to MALLOC_ALIGN >= WORD, so the aligned block
        // starts at most `align` bytes in, at least a word in.
        let Some(total) = layout.size().checked_add(layout.align()) else {
            return null_mut();
        };
        // SAFETY: as above.
        let raw = unsafe { malloc(total) };
        if raw.is_null() {
            return raw;
        }
        let offset = WORD + raw.wrapping_add(WORD).align_offset(layout.align());
        // SAFETY: `offset <= align`, so the block and the word before it lie
        // within the `total` bytes of `raw`; the word is aligned to WORD.
        unsafe {
            let block = raw.add(offset);
            block.cast::<*mut u8>().sub(1).write(raw);
            block
        }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `alloc` with `layout`: from `malloc`, or
        // with `malloc`'s pointer in the word before it.
        unsafe {
            match layout.align() <= MALLOC_ALIGN {
                true => free(ptr),
                false => free(ptr.cast::<*mut u8>().sub(1).read()),
            }
        }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if layout.align() <= MALLOC_ALIGN {
            // SAFETY: `ptr` came from `malloc`; `realloc` keeps the contents.
            return unsafe { realloc(ptr, new_size) };
        }
        // SAFETY: the caller's `new_size`, rounded up to `align`, does not
        // overflow (`GlobalAlloc::realloc`'s contract); the old block holds
        // `layout.size()` bytes and the new one `new_size`.
        unsafe {
            let new_layout = Layout::from_size_align_unchecked(new_size, layout.align());
            let new = self.alloc(new_layout);
            if !new.is_null() {
                new.copy_from_nonoverlapping(ptr, layout.size().min(new_size));
                self.dealloc(ptr, layout);
            }
            new
        }
    }
}

#[cfg(not(feature = "std"))]
#[global_allocator]
static HEAP: CHeap = CHeap;

#[cfg(not(feature = "std"))]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    unsafe extern "C" {
        fn abort() -> !;
    }
    // SAFETY: `abort` takes nothing and does not return.
    unsafe { abort() }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Checks that block `p` is aligned to `align` and that its first `kept`
    /// bytes hold the pattern, then fills its `n` bytes with it.
    ///
    /// # Safety
    /// `p` is null or valid for `n` bytes.
    unsafe fn check_and_fill(p: *mut u8, align: usize, kept: usize, n: usize) {
        assert!(
            !p.is_null() && p.addr().is_multiple_of(align),
            "{align} {n}"
        );
        // SAFETY: the caller's.
        unsafe {
            assert!((0..kept).all(|i| p.add(i).read() == i as u8), "{align} {n}");
            (0..n).for_each(|i| p.add(i).write(i as u8));
        }
    }

    /// Blocks of every alignment up to 256 and of several sizes are aligned,
    /// hold what is written, keep it through growing and shrinking, and are
    /// freed (under valgrind, with no bad read, write or free).
    #[test]
    fn blocks_are_aligned_and_keep_their_bytes() {
        let heap = CHeap;
        for align in (0..=8).map(|k| 1usize << k) {
            for size in [1usize, 7, 16, 100, 4096] {
                let layout = |size| Layout::from_size_align(size, align).unwrap();
                let (grown, shrunk) = (size * 3, size.div_ceil(2));
                // SAFETY: layouts of nonzero size; each block is used within
                // its size and given back once, with its layout.
                unsafe {
                    let p = heap.alloc(layout(size));
                    check_and_fill(p, align, 0, size);
                    let p = heap.realloc(p, layout(size), grown);
                    check_and_fill(p, align, size, grown);
                    let p = heap.realloc(p, layout(grown), shrunk);
                    check_and_fill(p, align, shrunk, shrunk);
                    heap.dealloc(p, layout(shrunk));
                }
            }
        }
    }
}
