//! Cache hints: the crate's one use of `unsafe`.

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
        for offset in (0..core::mem::size_of::<T>()).step_by(64) {
            // SAFETY: `_mm_prefetch` needs SSE, which this build enables (the `cfg` above); the
            // instruction reads no memory the program sees and cannot fault, whatever the address
            // (these lie within `value`).
            #[allow(unsafe_code)]
            unsafe {
                _mm_prefetch::<_MM_HINT_T1>(start.wrapping_add(offset));
            }
        }
    }
    #[cfg(not(all(
        any(target_arch = "x86_64", target_arch = "x86"),
        target_feature = "sse"
    )))]
    let _ = value;
}
