//! Numbers every layer shares: the unit conversions, the sine and cosine
//! that give the same bits on every machine, and seeded random draws.

pub mod random;
pub mod trig;
pub mod units;
