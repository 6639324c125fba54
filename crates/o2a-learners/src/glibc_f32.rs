//! DDPG's softplus four lanes at a time with glibc's own single-precision
//! `expf` and `logf` (sysdeps/ieee754/flt-32: a 32-entry 2^(i/32) table and
//! a cubic for exp, a 16-entry 1/c, log c table and a cubic for log, in
//! double precision), with the same steps fused as glibc's FMA build fuses
//! them (`__expf_fma`, `__logf_fma`, which x86-64 glibc runs on CPUs with
//! FMA). Its tables come from glibc's source, fetched by `make setup` from
//! Debian's glibc-source (scripts/glibc_float_tables.py; build.rs writes them
//! as constants). So [`softplus_in_place`] and [`softplus_grad_into`] give the
//! bits of the per-element `f32::exp`/`f32::ln` formula of [`crate::nn`],
//! which every committed run computed, at a fraction of the cost: the two
//! libm calls per unit took a quarter of a DDPG update. The tests compare
//! every input of the domain used against the C library.
//!
//! Why our own: no crate has glibc's algorithm (the `libm` crate ports
//! FreeBSD's, whose roundings differ), and glibc's vector library (libmvec)
//! rounds differently from its scalar functions.
//!
//! Without the tables (no `make setup`), or on a CPU without AVX2 and FMA,
//! both functions fall back to the per-element formula.

use crate::nn::softplus;

/// `softplus(v[i])` in place.
pub fn softplus_in_place(v: &mut [f32]) {
    let p = v.as_mut_ptr();
    // SAFETY: each lane is read before it is written, in the same place.
    let done = unsafe { simd::softplus(p, p, None, v.len()) };
    for x in &mut v[done..] {
        *x = softplus(*x);
    }
}

/// `softplus(z[i])` into `h[i]` and its derivative, the sigmoid, into `d[i]`
/// (sharing one exponential per element).
pub fn softplus_grad_into(z: &[f32], h: &mut [f32], d: &mut [f32]) {
    assert!(
        z.len() == h.len() && z.len() == d.len(),
        "softplus_grad_into: lengths differ"
    );
    // SAFETY: z, h and d are valid for z.len() elements each.
    let done = unsafe { simd::softplus(z.as_ptr(), h.as_mut_ptr(), Some(d.as_mut_ptr()), z.len()) };
    for ((x, h), d) in z[done..].iter().zip(&mut h[done..]).zip(&mut d[done..]) {
        (*h, *d) = softplus_and_grad(*x);
    }
}

/// One element of [`softplus_grad_into`], with the C library's `expf`/`logf`.
pub fn softplus_and_grad(x: f32) -> (f32, f32) {
    let e = (-x.abs()).exp();
    let h = x.max(0.0) + (1.0 + e).ln();
    let d = if x >= 0.0 {
        1.0 / (1.0 + e)
    } else {
        e / (1.0 + e)
    };
    (h, d)
}

/// Whether the four-lane path runs here (the tables were built in, the CPU
/// has AVX2 and FMA, and the calling thread is not inside [`per_element`]).
pub fn vectorised() -> bool {
    !PER_ELEMENT.with(|c| c.get()) && simd::available()
}

thread_local! {
    static PER_ELEMENT: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Runs `f` with softplus computed per element by the C library on this
/// thread: the peer of `o2a bench ddpg`, and the tests' reference.
pub fn per_element<R>(f: impl FnOnce() -> R) -> R {
    struct Restore(bool);
    impl Drop for Restore {
        fn drop(&mut self) {
            PER_ELEMENT.with(|c| c.set(self.0));
        }
    }
    let _restore = Restore(PER_ELEMENT.with(|c| c.replace(true)));
    f()
}

#[cfg(all(o2a_glibc_f32, target_arch = "x86_64"))]
mod simd {
    use std::arch::x86_64::*;

    include!(concat!(env!("OUT_DIR"), "/glibc_f32_data.rs"));

    pub fn available() -> bool {
        use std::sync::OnceLock;
        static OK: OnceLock<bool> = OnceLock::new();
        *OK.get_or_init(|| is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma"))
    }

    /// Softplus of `n` floats from `z` into `h` (and the derivative into
    /// `d`): the lanes done, a multiple of four (0 where the path is
    /// unavailable). `h` may be `z`.
    ///
    /// # Safety
    /// `z`, `h` and `d` valid for `n` floats.
    pub unsafe fn softplus(z: *const f32, h: *mut f32, d: Option<*mut f32>, n: usize) -> usize {
        if !super::vectorised() {
            return 0;
        }
        // SAFETY: AVX2 and FMA were detected (vectorised); the caller vouches for
        // the pointers.
        unsafe { softplus_avx2(z, h, d, n) }
    }

    #[target_feature(enable = "avx2,fma")]
    unsafe fn softplus_avx2(z: *const f32, h: *mut f32, d: Option<*mut f32>, n: usize) -> usize {
        let n = n / 4 * 4;
        let zero = _mm_setzero_ps();
        let one = _mm_set1_ps(1.0);
        let sign = _mm_set1_ps(-0.0);
        for i in (0..n).step_by(4) {
            // SAFETY: i + 4 <= n, within the caller's buffers.
            unsafe {
                let x = _mm_loadu_ps(z.add(i));
                // e = expf(-|x|); h = max(x, 0) + logf(1 + e)
                let e = expf4(_mm_or_ps(x, sign));
                let u = _mm_add_ps(one, e);
                // maxps returns its second operand where x is NaN, as
                // f32::max(NaN, 0) does; the sign of a zero maximum cannot
                // show, as logf(1 + e) > 0 wherever x is not below -103.
                _mm_storeu_ps(h.add(i), _mm_add_ps(_mm_max_ps(x, zero), logf4(u)));
                if let Some(d) = d {
                    // e / u below zero, 1 / u from zero up: one division
                    // of the chosen numerator, lane by lane the same quotient.
                    let pos = _mm_cmp_ps::<_CMP_GE_OQ>(x, zero);
                    let g = _mm_div_ps(_mm_blendv_ps(e, one, pos), u);
                    _mm_storeu_ps(d.add(i), g);
                }
            }
        }
        n
    }

    /// glibc's `expf` of four lanes `x <= 0` (or NaN).
    #[target_feature(enable = "avx2,fma")]
    pub(super) fn expf4(x: __m128) -> __m128 {
        let invln2n = _mm256_set1_pd(f64::from_bits(EXP2F_INVLN2N));
        let shift = _mm256_set1_pd(f64::from_bits(EXP2F_SHIFT));
        let xd = _mm256_cvtps_pd(x);
        // kd = round(x N / ln 2) by the shift trick, fused as glibc's build
        // fuses `z + shift` with `z = InvLn2N * xd`; r = z - kd, fused too.
        let kd = _mm256_fmadd_pd(invln2n, xd, shift);
        let ki = _mm256_castpd_si256(kd);
        let kd = _mm256_sub_pd(kd, shift);
        let r = _mm256_fmsub_pd(invln2n, xd, kd);
        // s = 2^(k/N): T[k % N] with k's integer part added to the exponent.
        let idx = _mm256_and_si256(ki, _mm256_set1_epi64x(31));
        // SAFETY: every index is in 0..32, the table's length.
        let t = unsafe { _mm256_i64gather_epi64::<8>(EXP2F_TAB.as_ptr() as *const i64, idx) };
        let s = _mm256_castsi256_pd(_mm256_add_epi64(t, _mm256_slli_epi64::<47>(ki)));
        let [c0, c1, c2] = EXP2F_C.map(|b| _mm256_set1_pd(f64::from_bits(b)));
        let zp = _mm256_fmadd_pd(c0, r, c1);
        let r2 = _mm256_mul_pd(r, r);
        let y = _mm256_fmadd_pd(r, c2, _mm256_set1_pd(1.0));
        let y = _mm256_fmadd_pd(zp, r2, y);
        let e = _mm256_cvtpd_ps(_mm256_mul_pd(y, s));
        // x < -0x1.9fe368p6 = log(2^-150): glibc's underflow, +0 (-inf included); NaN: x + x.
        let under = _mm_cmp_ps::<_CMP_LT_OQ>(x, _mm_set1_ps(f32::from_bits(0xc2cf_f1b4)));
        let e = _mm_andnot_ps(under, e);
        _mm_blendv_ps(e, _mm_add_ps(x, x), _mm_cmp_ps::<_CMP_UNORD_Q>(x, x))
    }

    /// glibc's `logf` of four lanes of normal positive floats (or NaN).
    #[target_feature(enable = "avx2,fma")]
    pub(super) fn logf4(u: __m128) -> __m128 {
        let ix = _mm_castps_si128(u);
        // x = 2^k z with z in [OFF, 2 OFF); subinterval i of N = 16.
        let tmp = _mm_sub_epi32(ix, _mm_set1_epi32(0x3f33_0000));
        let i = _mm_and_si128(_mm_srli_epi32::<19>(tmp), _mm_set1_epi32(15));
        let k = _mm_srai_epi32::<23>(tmp);
        let iz = _mm_sub_epi32(
            ix,
            _mm_and_si128(tmp, _mm_set1_epi32(0xff80_0000_u32 as i32)),
        );
        // SAFETY: every index is in 0..16, the tables' length.
        let (invc, logc) = unsafe {
            (
                _mm256_castsi256_pd(_mm256_i32gather_epi64::<8>(
                    LOGF_INVC.as_ptr() as *const i64,
                    i,
                )),
                _mm256_castsi256_pd(_mm256_i32gather_epi64::<8>(
                    LOGF_LOGC.as_ptr() as *const i64,
                    i,
                )),
            )
        };
        let z = _mm256_cvtps_pd(_mm_castsi128_ps(iz));
        let r = _mm256_fmadd_pd(z, invc, _mm256_set1_pd(-1.0));
        let y0 = _mm256_fmadd_pd(
            _mm256_cvtepi32_pd(k),
            _mm256_set1_pd(f64::from_bits(LOGF_LN2)),
            logc,
        );
        let [a0, a1, a2] = LOGF_A.map(|b| _mm256_set1_pd(f64::from_bits(b)));
        let r2 = _mm256_mul_pd(r, r);
        let y = _mm256_fmadd_pd(r, a1, a2);
        let y = _mm256_fmadd_pd(r2, a0, y);
        let y = _mm256_fmadd_pd(r2, y, _mm256_add_pd(r, y0));
        let out = _mm256_cvtpd_ps(y);
        // logf(1) is +0 (glibc returns it early); NaN stays NaN.
        let one = _mm_castsi128_ps(_mm_cmpeq_epi32(ix, _mm_set1_epi32(0x3f80_0000)));
        let out = _mm_andnot_ps(one, out);
        _mm_blendv_ps(out, u, _mm_cmp_ps::<_CMP_UNORD_Q>(u, u))
    }
}

#[cfg(not(all(o2a_glibc_f32, target_arch = "x86_64")))]
mod simd {
    pub fn available() -> bool {
        false
    }
    /// # Safety
    /// None needed: nothing is read or written.
    pub unsafe fn softplus(_: *const f32, _: *mut f32, _: Option<*mut f32>, _: usize) -> usize {
        0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// CI (`O2A_REQUIRE_DATA=1`, after `make setup`) runs the four-lane path;
    /// elsewhere the tests below compare the fallback with itself.
    #[test]
    fn the_four_lane_path_runs_where_setup_ran() {
        if std::env::var_os("O2A_REQUIRE_DATA").is_some() {
            assert!(
                vectorised(),
                "the glibc expf/logf data is not built in (vendor/glibc/flt32_expf_logf.txt: run `make setup`) or the CPU lacks AVX2/FMA"
            );
        } else if !vectorised() {
            eprintln!("NOTE: softplus runs per element here (no glibc data or no AVX2/FMA)");
        }
    }

    #[cfg(all(o2a_glibc_f32, target_arch = "x86_64"))]
    fn lanes(
        f: impl Fn(std::arch::x86_64::__m128) -> std::arch::x86_64::__m128,
        x: [f32; 4],
    ) -> [f32; 4] {
        use std::arch::x86_64::*;
        // SAFETY: plain loads and stores of a four-float array.
        unsafe {
            let mut out = [0f32; 4];
            _mm_storeu_ps(out.as_mut_ptr(), f(_mm_loadu_ps(x.as_ptr())));
            out
        }
    }

    /// glibc's expf on every float from -0 down to -104, and on the specials
    /// below: the same bits as the C library's.
    #[cfg(all(o2a_glibc_f32, target_arch = "x86_64"))]
    #[test]
    fn expf_has_the_c_librarys_bits_on_every_nonpositive_float() {
        if !vectorised() {
            return;
        }
        // SAFETY: AVX2 and FMA are present (vectorised()).
        let exp4 = |v| unsafe { simd::expf4(v) };
        let start = (-0.0f32).to_bits();
        let end = (-104.0f32).to_bits();
        let mut bad = 0u64;
        let mut b = start;
        while b <= end {
            let x = [0, 1, 2, 3].map(|j| f32::from_bits((b + j).min(end)));
            let got = lanes(exp4, x);
            for j in 0..4 {
                if got[j].to_bits() != x[j].exp().to_bits() {
                    bad += 1;
                    assert!(
                        bad < 10,
                        "expf({:e}): {:e} vs the C library's {:e}",
                        x[j],
                        got[j],
                        x[j].exp()
                    );
                }
            }
            b += 4;
        }
        assert_eq!(bad, 0);
        let specials = [
            f32::NEG_INFINITY,
            -1e30,
            -103.972_08,
            -103.972_07,
            -88.0,
            f32::NAN,
        ];
        for c in specials.chunks(4) {
            let mut x = [c[0]; 4];
            x[..c.len()].copy_from_slice(c);
            let got = lanes(exp4, x);
            for j in 0..4 {
                let want = x[j].exp();
                assert!(
                    got[j].to_bits() == want.to_bits() || (got[j].is_nan() && want.is_nan()),
                    "expf({:e}): {:e} vs {:e}",
                    x[j],
                    got[j],
                    want
                );
            }
        }
    }

    /// glibc's logf on every float of [1, 2] (where softplus takes it) and on
    /// a spread of other normal floats: the C library's bits.
    #[cfg(all(o2a_glibc_f32, target_arch = "x86_64"))]
    #[test]
    fn logf_has_the_c_librarys_bits_on_every_float_of_one_to_two() {
        if !vectorised() {
            return;
        }
        // SAFETY: AVX2 and FMA are present (vectorised()).
        let log4 = |v| unsafe { simd::logf4(v) };
        let check = |bits: &mut dyn Iterator<Item = u32>| {
            let v: Vec<u32> = bits.collect();
            for c in v.chunks(4) {
                let x = [0, 1, 2, 3].map(|j| f32::from_bits(c[j.min(c.len() - 1)]));
                let got = lanes(log4, x);
                for j in 0..4 {
                    assert_eq!(got[j].to_bits(), x[j].ln().to_bits(), "logf({:e})", x[j]);
                }
            }
        };
        check(&mut (1.0f32.to_bits()..=2.0f32.to_bits()));
        check(&mut (f32::MIN_POSITIVE.to_bits()..f32::MAX.to_bits()).step_by(997));
    }

    /// DDPG updates (Table 4.4's sizes) leave the same actor and critic,
    /// bit for bit, with the four-lane and the per-element softplus.
    #[test]
    fn ddpg_updates_are_the_same_with_either_softplus() {
        use crate::ddpg::{Ddpg, DdpgConfig, ReplayBuffer, Transition};
        use rand::SeedableRng;
        let run = || {
            let cfg = DdpgConfig::default();
            let mut agent = Ddpg::new(cfg.clone(), 9, 3, 7).unwrap();
            let mut buf = ReplayBuffer::new(cfg.buffer_size);
            for i in 0..200 {
                let f = i as f32 * 0.37;
                buf.push(Transition {
                    s: (0..9).map(|j| (f + j as f32).sin() * 4.0).collect(),
                    a: (0..3).map(|j| (f * j as f32).cos()).collect(),
                    r: -f.sin().abs(),
                    s2: (0..9).map(|j| (f + 0.3 + j as f32).cos() * 4.0).collect(),
                    done: i % 50 == 49,
                });
            }
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
            for _ in 0..30 {
                agent.update(&buf, &mut rng);
            }
            let mut bits = vec![];
            for l in agent
                .actor
                .layers()
                .into_iter()
                .chain(agent.critic.layers())
            {
                bits.extend(l.w.iter().chain(l.b.iter()).map(|v| v.to_bits()));
            }
            bits
        };
        let fast = run();
        let reference = per_element(run);
        assert!(
            fast == reference,
            "the two softplus paths trained different networks"
        );
    }

    /// The slice functions give the per-element formula's bits on every
    /// 613th float of the whole line (both signs, NaNs), the infinities and
    /// zeros, with
    /// lengths that leave a remainder.
    #[test]
    fn slices_match_the_per_element_formula_bit_for_bit() {
        let mut z: Vec<f32> = (0..=u32::MAX / 613)
            .map(|i| f32::from_bits(i * 613))
            .collect();
        z.extend([
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
            0.0,
            -0.0,
            1e-45,
            -1e-45,
            103.98,
            -103.98,
            88.0,
        ]);
        for len in [z.len(), 7, 3] {
            let z = &z[..len];
            let (mut h2, mut d) = (vec![0f32; len], vec![0f32; len]);
            let mut h = z.to_vec();
            softplus_in_place(&mut h);
            softplus_grad_into(z, &mut h2, &mut d);
            for i in 0..len {
                let (wh, wd) = softplus_and_grad(z[i]);
                let same =
                    |a: f32, b: f32| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
                assert!(
                    same(h[i], softplus(z[i])),
                    "softplus({:e}): {:e} vs {:e}",
                    z[i],
                    h[i],
                    softplus(z[i])
                );
                assert!(
                    same(h2[i], wh) && same(d[i], wd),
                    "softplus_grad({:e})",
                    z[i]
                );
            }
        }
    }
}
