//! Joint mode (model equations §7): each joystick axis, smoothed, drives its DCV directly.
//! Also the first-order smoothing that every valve signal goes through.

/// One step of a first-order lag y' = (x − y)/τ, exact for x held over `dt_s`;
/// τ = 0 passes `x` through.
pub fn low_pass(y: f64, x: f64, tau_s: f64, dt_s: f64) -> f64 {
    low_pass_by(y, x, lag_factor(tau_s, dt_s))
}

/// The factor 1 − e^(−dt/τ) by which a first-order lag moves towards its
/// input over `dt_s`, for several lags of one τ; `None` where τ = 0 (the
/// input passes through).
pub fn lag_factor(tau_s: f64, dt_s: f64) -> Option<f64> {
    (tau_s > 0.0).then(|| 1.0 - libm::exp(-dt_s / tau_s))
}

/// [`low_pass`] with its factor from [`lag_factor`].
pub fn low_pass_by(y: f64, x: f64, factor: Option<f64>) -> f64 {
    match factor {
        Some(f) => y + (x - y) * f,
        None => x,
    }
}

/// Valve signals in joint mode: the smoothed joystick, clamped to [−1, 1].
/// Starting from the signals on the valves (`u_now`), a mode change never steps them.
pub fn valve_signals(u_now: &[f64; 3], joystick: &[f64; 3], tau_s: f64, dt_s: f64) -> [f64; 3] {
    std::array::from_fn(|k| low_pass(u_now[k], joystick[k].clamp(-1.0, 1.0), tau_s, dt_s).clamp(-1.0, 1.0))
}
