//! Cache hints: the crate's one use of `unsafe`.

/// Bytes in a cache line (x86's).
const LINE: usize = 64;

/// The start addresses of the cache lines that `size` bytes from `addr` touch: from the line
/// holding the first byte to the one holding the last (none for no bytes). A value that does not
/// start a line can span one more line than its size alone needs.
#[cfg_attr(
    not(all(
        any(target_arch = "x86_64", target_arch = "x86"),
        target_feature = "sse"
    )),
    allow(dead_code)
)]
fn lines(addr: usize, size: usize) -> impl Iterator<Item = usize> {
    let first = addr & !(LINE - 1);
    let count = if size == 0 {
        0
    } else {
        ((addr.saturating_add(size - 1) & !(LINE - 1)) - first) / LINE + 1
    };
    (0..count).map(move |k| first + k * LINE)
}

/// Asks the processor to start loading every cache line of `value` into its mid-level cache,
/// without waiting for them: a hint that changes no value and never faults. Where there is no
/// such instruction (targets other than x86 with SSE) it does nothing.
#[inline(always)]
pub(crate) fn prefetch<T>(value: &T) {
    #[cfg(all(
        any(target_arch = "x86_64", target_arch = "x86"),
        target_feature = "sse"
    ))]
    {
        #[cfg(target_arch = "x86")]
        use core::arch::x86::{_MM_HINT_T1, _mm_prefetch};
        #[cfg(target_arch = "x86_64")]
        use core::arch::x86_64::{_MM_HINT_T1, _mm_prefetch};
        let start = core::ptr::from_ref(value).cast::<i8>();
        let addr = start.addr();
        for line in lines(addr, core::mem::size_of::<T>()) {
            // SAFETY: `_mm_prefetch` needs SSE, which this build enables (the `cfg` above); the
            // instruction reads no memory the program sees and cannot fault, whatever the address
            // (these are the lines `value` spans).
            #[allow(unsafe_code)]
            unsafe {
                _mm_prefetch::<_MM_HINT_T1>(start.wrapping_add(line.wrapping_sub(addr)));
            }
        }
    }
    #[cfg(not(all(
        any(target_arch = "x86_64", target_arch = "x86"),
        target_feature = "sse"
    )))]
    let _ = value;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_line_a_value_spans_is_hinted() {
        for addr in [0usize, 1, 32, 63, 64, 100, 4096 - 8] {
            for size in [0usize, 1, 8, 63, 64, 65, 3008, 3040] {
                let got: Vec<usize> = lines(addr, size).collect();
                if size == 0 {
                    assert!(got.is_empty());
                    continue;
                }
                // Consecutive lines, from the first byte's to the last byte's.
                assert_eq!(got[0], addr / LINE * LINE, "{addr} {size}");
                assert_eq!(*got.last().unwrap(), (addr + size - 1) / LINE * LINE);
                assert!(got.windows(2).all(|w| w[1] == w[0] + LINE));
            }
        }
        // A 3,008-byte solver half a line in spans 48 lines, not 47.
        assert_eq!(lines(32, 3008).count(), 48);
        assert_eq!(lines(0, 3008).count(), 47);
    }
}
