//! This machine's f32 multiply-add peak, the floor under every convolution
//! timing: `threads` threads at once, each running [`CHAINS`] independent
//! chains of fused multiply-adds in the widest vectors the CPU has
//! (AVX-512, else AVX2 with FMA). A clip's floor is its FLOP count
//! ([`crate::C3dConfig::flops`], [`crate::I3dConfig::flops`]) over this
//! rate; `o2a bench peak` writes both, so the README can say how close
//! oneDNN and onnxruntime come to the machine's limit and whether a goal
//! such as "0.75x onnxruntime's time" is within it.
//!
//! Our own loop: no crate measures a CPU's FMA throughput (the usual tools
//! are C programs, e.g. the `peakperf` family), and the loop is a few lines.
//! It measures what the hardware sustains with every core busy, clock
//! boost included, not a datasheet number.

use std::sync::Barrier;
use std::time::Instant;

/// Independent accumulators per thread: more than FMA latency x FMA ports
/// (4 x 2 on the Zen and Sapphire Rapids cores this project runs on), and
/// with the two operands within the 16 AVX2 registers.
pub const CHAINS: usize = 12;

/// A measured peak.
#[derive(Debug, Clone, PartialEq)]
pub struct Peak {
    /// `avx512`, `avx2` or `scalar`: the vectors the loop ran on.
    pub isa: &'static str,
    pub threads: usize,
    /// Floating-point operations per second, a multiply-add counting two.
    pub flop_per_s: f64,
}

/// The loop's constants: each chain runs `x <- x * A + B` from `X0`, which
/// stays near 1 (no denormals, no overflow).
const X0: f32 = 0.5;
const A: f32 = 0.999_999;
const B: f32 = 1e-6;

/// `(isa, f32 lanes per vector)` of the widest kernel this CPU runs.
pub fn isa() -> (&'static str, usize) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            return ("avx512", 16);
        }
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            return ("avx2", 8);
        }
    }
    ("scalar", 1)
}

/// Runs `iters` steps of every chain on the widest kernel and returns every
/// lane of every chain (`CHAINS x lanes` values, each the recurrence of
/// [`X0`], [`A`], [`B`] after `iters` fused steps: the test's check that
/// the loop does the work it is timed for).
pub fn chains(iters: u64) -> Vec<f32> {
    #[cfg(target_arch = "x86_64")]
    {
        let (isa, _) = isa();
        // SAFETY: each kernel runs only where `isa` detected its features.
        if isa == "avx512" {
            return unsafe { x86::avx512(iters) };
        }
        if isa == "avx2" {
            return unsafe { x86::avx2(iters) };
        }
    }
    let mut acc = [X0; CHAINS];
    for _ in 0..iters {
        for a in acc.iter_mut() {
            *a = a.mul_add(A, B);
        }
    }
    acc.to_vec()
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::{A, B, CHAINS, X0};
    use std::arch::x86_64::*;

    /// One kernel per vector width: `CHAINS` accumulators of `$lanes` f32,
    /// each stepped `iters` times by one fused multiply-add.
    macro_rules! chains {
        ($name:ident, $feature:literal, $lanes:literal, $set1:ident, $fmadd:ident, $storeu:ident) => {
            #[target_feature(enable = $feature)]
            pub(super) unsafe fn $name(iters: u64) -> Vec<f32> {
                let (a, b) = ($set1(A), $set1(B));
                let mut acc = [$set1(X0); CHAINS];
                for _ in 0..iters {
                    for x in acc.iter_mut() {
                        *x = $fmadd(*x, a, b);
                    }
                }
                let mut out = vec![0f32; CHAINS * $lanes];
                for (x, o) in acc.iter().zip(out.chunks_exact_mut($lanes)) {
                    // SAFETY: `o` holds one vector's lanes.
                    unsafe { $storeu(o.as_mut_ptr(), *x) };
                }
                out
            }
        };
    }

    chains!(
        avx2,
        "avx2,fma",
        8,
        _mm256_set1_ps,
        _mm256_fmadd_ps,
        _mm256_storeu_ps
    );
    chains!(
        avx512,
        "avx512f",
        16,
        _mm512_set1_ps,
        _mm512_fmadd_ps,
        _mm512_storeu_ps
    );
}

/// The fastest of `repeats` runs of `threads` threads at once, each long
/// enough (about a quarter second) that starting the threads does not count.
pub fn f32_fma_peak(threads: usize, repeats: usize) -> Peak {
    let (isa, lanes) = isa();
    let threads = threads.max(1);
    // calibrate on one thread
    let mut iters = 1u64 << 16;
    loop {
        let s = Instant::now();
        std::hint::black_box(chains(std::hint::black_box(iters)));
        let secs = s.elapsed().as_secs_f64();
        if secs > 0.05 {
            iters = ((iters as f64) * 0.25 / secs).ceil() as u64;
            break;
        }
        iters *= 4;
    }
    let flop = 2.0 * (CHAINS * lanes) as f64 * iters as f64 * threads as f64;
    let mut best = f64::INFINITY;
    for _ in 0..repeats.max(1) {
        let barrier = Barrier::new(threads + 1);
        let secs = std::thread::scope(|s| {
            for _ in 0..threads {
                s.spawn(|| {
                    barrier.wait();
                    std::hint::black_box(chains(std::hint::black_box(iters)));
                });
            }
            barrier.wait();
            Instant::now()
        })
        .elapsed()
        .as_secs_f64();
        best = best.min(secs);
    }
    tracing::info!(isa, threads, iters, secs = best, "f32 FMA peak");
    Peak {
        isa,
        threads,
        flop_per_s: flop / best,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every lane of every chain equals the scalar fused recurrence (f32's
    /// `mul_add` rounds once, as an FMA does): the timed loop does exactly
    /// the multiply-adds it is credited with, on whichever kernel this CPU
    /// runs.
    #[test]
    fn every_lane_is_the_fused_recurrence() {
        let iters = 1000;
        let mut want = X0;
        for _ in 0..iters {
            want = want.mul_add(A, B);
        }
        assert_ne!(want, X0);
        let (isa, lanes) = isa();
        let got = chains(iters);
        assert_eq!(got.len(), CHAINS * lanes, "{isa}");
        for (i, g) in got.iter().enumerate() {
            assert_eq!(
                g.to_bits(),
                want.to_bits(),
                "{isa}: lane {i}: {g} vs {want}"
            );
        }
    }
}
