//! The run-time choice of instruction set for the hot loops.
//!
//! The crate is compiled for x86-64's baseline (SSE2), so its binaries run on any x86-64 CPU.
//! The hot loop has a second copy compiled for AVX2, called when the CPU has it:
//! [`crate::sim::Simulation::run`]'s loop, with the step (the controller's node passes, the
//! plant's stages) inlined into it. Each copy compiles the
//! same Rust operations in the same order; no fused multiply-add is enabled and floating-point
//! operations are never reassociated without an explicit request (none is made), so IEEE 754
//! gives both copies the same result to the bit. The copies differ in speed only: AVX2's
//! three-operand forms and twice the vector width (`tests/dispatch.rs` checks the bits).

/// Whether the CPU has AVX2 (the answer is detected once and cached by the standard library).
#[inline(always)]
pub(crate) fn has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}
