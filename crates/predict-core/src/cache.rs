//! Cache hints: the crate's one use of `unsafe`.

/// Bytes in a cache line (x86's).
const LINE: usize = 64;

/// Addresses within every cache line that `size` bytes from `addr` touch, from the line holding
/// the first byte to the one holding the last (none for no bytes): one every [`LINE`] bytes from
/// `addr`, then the last byte's. Each step of a line moves to the next line, so these name every
/// line spanned and no other (the last line twice when it is the last step's). For a constant
/// size the count is a constant (the loop unrolls; no count is worked out from the address): a
/// crowd's terrain walk hints a few hundred 12-byte corners and index triples a lift-off.
#[cfg_attr(
    not(all(
        any(target_arch = "x86_64", target_arch = "x86"),
        target_feature = "sse"
    )),
    allow(dead_code)
)]
#[inline(always)]
fn addresses(addr: usize, size: usize, mut each: impl FnMut(usize)) {
    for k in 0..size.div_ceil(LINE) {
        each(addr.wrapping_add(k * LINE));
    }
    if size > 0 {
        each(addr.wrapping_add(size - 1));
    }
}

/// Asks the processor to start loading every cache line of `value` into its mid-level cache,
/// without waiting for them: a hint that changes no value and never faults. Where there is no
/// such instruction (targets other than x86 with SSE) it does nothing.
#[inline(always)]
pub(crate) fn prefetch<T>(value: &T) {
    prefetch_ptr(core::ptr::from_ref(value));
}

/// [`prefetch`] by address: the lines of the `T` at `ptr`, which need not be valid, nor even in
/// bounds of anything (a hint never faults), so a caller may skip a bounds check it would
/// otherwise pay for.
#[inline(always)]
pub(crate) fn prefetch_ptr<T>(ptr: *const T) {
    #[cfg(all(
        any(target_arch = "x86_64", target_arch = "x86"),
        target_feature = "sse"
    ))]
    {
        #[cfg(target_arch = "x86")]
        use core::arch::x86::{_MM_HINT_T1, _mm_prefetch};
        #[cfg(target_arch = "x86_64")]
        use core::arch::x86_64::{_MM_HINT_T1, _mm_prefetch};
        let start = ptr.cast::<i8>();
        let addr = start.addr();
        addresses(addr, core::mem::size_of::<T>(), |at| {
            // SAFETY: `_mm_prefetch` needs SSE, which this build enables (the `cfg` above); the
            // instruction reads no memory the program sees and cannot fault, whatever the address.
            #[allow(unsafe_code)]
            unsafe {
                _mm_prefetch::<_MM_HINT_T1>(start.wrapping_add(at.wrapping_sub(addr)));
            }
        });
    }
    #[cfg(not(all(
        any(target_arch = "x86_64", target_arch = "x86"),
        target_feature = "sse"
    )))]
    let _ = ptr;
}

/// [`prefetch_ptr`] for the one cache line holding the byte at `ptr`.
#[inline(always)]
pub(crate) fn prefetch_line(ptr: *const u8) {
    #[cfg(all(
        any(target_arch = "x86_64", target_arch = "x86"),
        target_feature = "sse"
    ))]
    {
        #[cfg(target_arch = "x86")]
        use core::arch::x86::{_MM_HINT_T1, _mm_prefetch};
        #[cfg(target_arch = "x86_64")]
        use core::arch::x86_64::{_MM_HINT_T1, _mm_prefetch};
        // SAFETY: as in `prefetch_ptr`: SSE is enabled, and the hint reads no memory the program
        // sees and cannot fault, whatever the address.
        #[allow(unsafe_code)]
        unsafe {
            _mm_prefetch::<_MM_HINT_T1>(ptr.cast::<i8>());
        }
    }
    #[cfg(not(all(
        any(target_arch = "x86_64", target_arch = "x86"),
        target_feature = "sse"
    )))]
    let _ = ptr;
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lines `addresses` names, in order, each once.
    fn lines(addr: usize, size: usize) -> Vec<usize> {
        let mut got = Vec::new();
        addresses(addr, size, |a| got.push(a / LINE * LINE));
        got.dedup();
        got
    }

    #[test]
    fn every_line_a_value_spans_is_hinted() {
        for addr in [0usize, 1, 32, 52, 63, 64, 100, 4096 - 8] {
            for size in [0usize, 1, 8, 12, 63, 64, 65, 128, 3008, 3040] {
                let got = lines(addr, size);
                if size == 0 {
                    assert!(got.is_empty());
                    continue;
                }
                // Consecutive lines, from the first byte's to the last byte's, none twice.
                assert_eq!(got[0], addr / LINE * LINE, "{addr} {size}");
                assert_eq!(*got.last().unwrap(), (addr + size - 1) / LINE * LINE);
                assert!(got.windows(2).all(|w| w[1] == w[0] + LINE));
            }
        }
        // A 3,008-byte solver half a line in spans 48 lines, not 47; a 12-byte corner near a
        // line's end two.
        assert_eq!(lines(32, 3008).len(), 48);
        assert_eq!(lines(0, 3008).len(), 47);
        assert_eq!(lines(60, 12).len(), 2);
        assert_eq!(lines(0, 12).len(), 1);
        // At most one address more than the lines.
        let mut count = 0;
        addresses(0, 3008, |_| count += 1);
        assert_eq!(count, 48);
    }
}
