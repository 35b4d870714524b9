//! Numbers every layer shares: the unit conversions and the sine and cosine
//! that give the same bits on every machine.

pub mod trig;
pub mod units;
