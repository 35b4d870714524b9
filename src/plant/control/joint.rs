//! Joint mode (spec §7): each joystick axis, smoothed, drives its DCV directly.
//! Also the first-order smoothing that every valve signal goes through.

/// One step of a first-order lag y' = (x − y)/τ, exact for x held over `dt_s`;
/// τ = 0 passes `x` through.
pub fn low_pass(y: f64, x: f64, tau_s: f64, dt_s: f64) -> f64 {
    if tau_s <= 0.0 {
        x
    } else {
        y + (x - y) * (1.0 - (-dt_s / tau_s).exp())
    }
}

/// Valve signals in joint mode: the smoothed joystick, clamped to [−1, 1].
/// Starting from the signals on the valves (`u_now`), a mode change never steps them.
pub fn valve_signals(u_now: &[f64; 3], joystick: &[f64; 3], tau_s: f64, dt_s: f64) -> [f64; 3] {
    std::array::from_fn(|k| low_pass(u_now[k], joystick[k].clamp(-1.0, 1.0), tau_s, dt_s).clamp(-1.0, 1.0))
}
