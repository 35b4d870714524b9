//! sin and cos together, in straight-line arithmetic that the compiler can
//! run on several lanes at once: the irregular sea takes one per wave
//! component and time (120 components, twice a step), where libm's call per
//! angle was a quarter of an `amc-irregular` run; the joint frames and the
//! regular motion take theirs here too (glibc's `sincos` saves and restores
//! the rounding mode on every call).
//!
//! Cody–Waite reduction by π/2 in three parts (exact products for
//! |x| < 2^20 π/2, about 1.6e6 rad: 20 days of the fastest component), then
//! fdlibm's minimax kernels on [−π/4, π/4] (errors below 1 ulp there). The
//! result is within a few 1e-16 of libm's (tested) and the same on every run.

// fdlibm's constants are kept digit for digit as published (they round to
// the intended doubles), so that they can be checked against the source.
#![allow(clippy::excessive_precision)]

/// 2/π.
const FRAC_2_PI: f64 = std::f64::consts::FRAC_2_PI;
/// π/2 in three parts of 33 bits each (fdlibm's pio2_1, pio2_2, pio2_3).
const PIO2_1: f64 = 1.570_796_326_734_125_614_17e0;
const PIO2_2: f64 = 6.077_100_506_303_965_976_6e-11;
const PIO2_3: f64 = 2.022_266_248_711_166_455_8e-21;
/// 1.5 · 2^52: adding it rounds to an integer held in the low mantissa bits.
const ROUNDER: f64 = 6_755_399_441_055_744.0;

const S1: f64 = -1.666_666_666_666_663_243_48e-1;
const S2: f64 = 8.333_333_333_322_489_461_24e-3;
const S3: f64 = -1.984_126_982_985_794_931_34e-4;
const S4: f64 = 2.755_731_370_707_006_767_89e-6;
const S5: f64 = -2.505_076_025_340_686_341_95e-8;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;
const C1: f64 = 4.166_666_666_666_660_190_37e-2;
const C2: f64 = -1.388_888_888_887_410_957_49e-3;
const C3: f64 = 2.480_158_728_947_672_941_78e-5;
const C4: f64 = -2.755_731_435_139_066_330_35e-7;
const C5: f64 = 2.087_572_321_298_174_827_90e-9;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// (sin x, cos x) for |x| below about 1e15 (past 2^20 π/2 the reduction
/// loses bits gradually; the sea stays far below).
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let shifted = x * FRAC_2_PI + ROUNDER;
    let k = shifted - ROUNDER;
    let quadrant = shifted.to_bits() & 3;
    let r = ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
    let z = r * r;
    let s = r + z * r * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
    let c = 1.0 - (0.5 * z - z * (z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))))));
    // quadrant q: (sin, cos) = (s, c), (c, −s), (−s, −c), (−c, s)
    let swap = quadrant & 1 == 1;
    let (sin, cos) = if swap { (c, s) } else { (s, c) };
    let sin_sign = (quadrant & 2) << 62;
    let cos_sign = ((quadrant + 1) & 2) << 62;
    (
        f64::from_bits(sin.to_bits() ^ sin_sign),
        f64::from_bits(cos.to_bits() ^ cos_sign),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agrees_with_libm_over_the_sea_range() {
        // random angles up to 1e6 rad, and the quadrant edges
        let mut seed = 42u64;
        let mut worst: f64 = 0.0;
        for i in 0..200_000 {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let u = (seed >> 11) as f64 / (1u64 << 53) as f64;
            let x = match i % 4 {
                0 => (u - 0.5) * 2e6,
                1 => (u - 0.5) * 20.0,
                2 => (u - 0.5) * 1e-6,
                _ => (i as f64) * std::f64::consts::FRAC_PI_4,
            };
            let (s, c) = sin_cos(x);
            let (ws, wc) = libm::sincos(x);
            worst = worst.max((s - ws).abs()).max((c - wc).abs());
        }
        assert!(worst < 5e-16, "largest difference from libm {worst:e}");
    }

    #[test]
    fn exact_at_zero_and_odd_even() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        for x in [0.3, 1.0, 2.5, 100.0, 12345.678] {
            let (s, c) = sin_cos(x);
            let (sn, cn) = sin_cos(-x);
            assert_eq!(s, -sn, "sin odd at {x}");
            assert_eq!(c, cn, "cos even at {x}");
            assert!((s * s + c * c - 1.0).abs() < 4e-16);
        }
    }
}
