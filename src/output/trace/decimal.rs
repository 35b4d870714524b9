//! Numbers as the trace writes them: ten significant digits in scientific
//! notation, byte for byte the text of `format!("{:.9e}", x)`, made by exact
//! integer arithmetic instead of `core::fmt`'s general float machinery (a
//! tenth of its instructions; a trace row is 33 numbers).
//!
//! For |x| in about [1e-13, 1e28] the ten digits are the exact value
//! m·2^k·10^p rounded to the nearest integer, ties to even, in 128-bit
//! integers; everything else (zero's sign aside: subnormals, the very small
//! and very large, infinities, NaN) is handed to `core::fmt` itself.

use std::fmt::Write;

/// 10^9 and 10^10: ten significant digits D lie in [10^9, 10^10).
const LOW: u128 = 1_000_000_000;
const HIGH: u128 = 10_000_000_000;

/// 10^0 … 10^38, the powers a u128 holds.
const POW10: [u128; 39] = {
    let mut t = [1u128; 39];
    let mut i = 1;
    while i < 39 {
        t[i] = t[i - 1] * 10;
        i += 1;
    }
    t
};

/// One number's text, at most 24 bytes (`-1.234567890e-300`), on the stack.
#[derive(Clone, Copy)]
pub struct Sci {
    buf: [u8; 24],
    len: u8,
}

impl Sci {
    /// `x` as `format!("{:.9e}", x)` writes it.
    pub fn new(x: f64) -> Self {
        let mut s = Self { buf: [0; 24], len: 0 };
        if x == 0.0 {
            s.push_str(if x.is_sign_negative() {
                "-0.000000000e0"
            } else {
                "0.000000000e0"
            });
            return s;
        }
        match ten_digits(x.abs()) {
            Some((d, e)) => s.write_digits(x.is_sign_negative(), d, e),
            None => {
                let mut t = String::with_capacity(24);
                let _ = write!(t, "{x:.9e}");
                s.push_str(&t);
            }
        }
        s
    }

    pub fn as_str(&self) -> &str {
        // only ASCII is ever written
        std::str::from_utf8(&self.buf[..usize::from(self.len)]).unwrap_or("")
    }

    fn push(&mut self, b: u8) {
        if let Some(slot) = self.buf.get_mut(usize::from(self.len)) {
            *slot = b;
            self.len += 1;
        }
    }

    fn push_str(&mut self, t: &str) {
        t.bytes().for_each(|b| self.push(b));
    }

    /// `d` = d₀d₁…d₉ (ten digits) and decimal exponent `e` as `d₀.d₁…d₉e<e>`.
    fn write_digits(&mut self, negative: bool, d: u64, e: i32) {
        if negative {
            self.push(b'-');
        }
        let mut digits = [0u8; 10];
        let mut rest = d;
        for slot in digits.iter_mut().rev() {
            *slot = b'0' + (rest % 10) as u8;
            rest /= 10;
        }
        self.push(digits[0]);
        self.push(b'.');
        digits[1..].iter().for_each(|&b| self.push(b));
        self.push(b'e');
        if e < 0 {
            self.push(b'-');
        }
        let mut exp = [0u8; 3];
        let mut n = e.unsigned_abs();
        let mut i = exp.len();
        loop {
            i -= 1;
            exp[i] = b'0' + (n % 10) as u8;
            n /= 10;
            if n == 0 || i == 0 {
                break;
            }
        }
        exp[i..].iter().for_each(|&b| self.push(b));
    }
}

impl AsRef<[u8]> for Sci {
    fn as_ref(&self) -> &[u8] {
        &self.buf[..usize::from(self.len)]
    }
}

/// The ten significant digits of `a` > 0 and its decimal exponent: `a` ≈
/// D·10^(e−9) with D in [10^9, 10^10), correctly rounded; `None` where the
/// exact arithmetic would not fit in 128 bits.
fn ten_digits(a: f64) -> Option<(u64, i32)> {
    if !a.is_finite() {
        return None;
    }
    let bits = a.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    if biased == 0 {
        return None; // subnormal
    }
    let m = (bits & ((1u64 << 52) - 1)) | (1u64 << 52);
    let k = biased - 1075;
    // log10 may be one off near a power of ten; the digits' range decides
    let mut e = a.log10().floor() as i32;
    for _ in 0..3 {
        let d = round_scaled(m, k, 9 - e)?;
        if d >= HIGH {
            e += 1;
        } else if d < LOW {
            e -= 1;
        } else {
            return u64::try_from(d).ok().map(|d| (d, e));
        }
    }
    None
}

/// m·2^k·10^p rounded to the nearest integer, ties to even; `None` where it
/// would not fit in 128-bit arithmetic.
fn round_scaled(m: u64, k: i32, p: i32) -> Option<u128> {
    let mut num = u128::from(m);
    let mut den: u128 = 1;
    if p >= 0 {
        num = num.checked_mul(*POW10.get(p as usize)?)?;
    } else {
        den = *POW10.get(p.unsigned_abs() as usize)?;
    }
    if k < 0 && den == 1 {
        // the common case: a shift, no division
        let s = k.unsigned_abs();
        if s >= 128 {
            return None;
        }
        let q = num >> s;
        let r = num & ((1u128 << s) - 1);
        return Some(round(q, r.cmp(&(1u128 << (s - 1)))));
    }
    if k > 0 {
        if num.leading_zeros() <= k as u32 {
            return None;
        }
        num <<= k;
    } else if k < 0 {
        let s = k.unsigned_abs();
        if den.leading_zeros() <= s {
            return None;
        }
        den <<= s;
    }
    // den < 2^127 here, so 2r < 2^128
    let (q, r) = (num / den, num % den);
    Some(round(q, (2 * r).cmp(&den)))
}

/// `q` rounded up by the remainder's size against a half (ties to even).
fn round(q: u128, rest_against_half: std::cmp::Ordering) -> u128 {
    match rest_against_half {
        std::cmp::Ordering::Less => q,
        std::cmp::Ordering::Greater => q + 1,
        std::cmp::Ordering::Equal => q + (q & 1),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(x: f64) {
        assert_eq!(Sci::new(x).as_str(), format!("{x:.9e}"), "bits {:#x}", x.to_bits());
    }

    /// A small deterministic generator (xorshift64*), so the test needs no crate.
    fn next(state: &mut u64) -> u64 {
        *state ^= *state >> 12;
        *state ^= *state << 25;
        *state ^= *state >> 27;
        state.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    #[test]
    fn every_bit_pattern_class_gives_cores_text() {
        let mut s = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..300_000 {
            let x = f64::from_bits(next(&mut s));
            check(x);
        }
    }

    #[test]
    fn the_traces_ranges_give_cores_text() {
        let mut s = 0x0123_4567_89ab_cdefu64;
        for _ in 0..300_000 {
            // a mantissa in [1, 10) and an exponent from 1e-15 to 1e30
            let u = (next(&mut s) >> 11) as f64 / (1u64 << 53) as f64;
            let e = (next(&mut s) % 46) as i32 - 15;
            let x = (1.0 + 9.0 * u) * 10f64.powi(e);
            check(x);
            check(-x);
        }
    }

    #[test]
    fn ties_powers_of_ten_and_their_neighbours_give_cores_text() {
        // exact ties at the eleventh digit: integers ending in 5, and halves
        for n in [
            12_345_678_905u64,
            12_345_678_915,
            10_000_000_005,
            99_999_999_995,
            99_999_999_985,
        ] {
            check(n as f64);
            check(n as f64 / 1024.0);
        }
        for n in 0..2000u64 {
            check(1_000_000_000.5 + n as f64);
            check(n as f64 * 0.5 + 123_456_789.25);
        }
        for e in -20..=40 {
            let p = 10f64.powi(e);
            for x in [
                p,
                p.next_up(),
                p.next_down(),
                9.9999999995 * p,
                9.99999999949 * p,
                9.99999999951 * p,
            ] {
                check(x);
            }
        }
        for x in [
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            f64::MIN_POSITIVE / 3.0,
            5e-324,
            f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            1.0,
            -1.0,
            101_325.0,
            1e-13,
            1e28,
        ] {
            check(x);
        }
    }
}
