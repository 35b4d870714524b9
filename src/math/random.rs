//! Draws from a seeded generator, the same bits on every machine: a uniform
//! number from 53 of its bits, and a standard normal deviate by Box–Muller.

use rand_chacha::rand_core::RngCore;

/// A uniform draw in [0, 1), from the generator's top 53 bits.
pub fn uniform(rng: &mut impl RngCore) -> f64 {
    (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
}

/// A standard normal deviate: Box–Muller on two draws in (0, 1) (half a
/// step off zero, so the logarithm is finite), with libm's log and cos.
pub fn gaussian(rng: &mut impl RngCore) -> f64 {
    let open = |r: &mut dyn RngCore| ((r.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
    let (u1, u2) = (open(rng), open(rng));
    (-2.0 * libm::log(u1)).sqrt() * libm::cos(std::f64::consts::TAU * u2)
}
