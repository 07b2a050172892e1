//! Unit conversions and the constants of the paper.

/// Gravitational acceleration as the paper writes it, m/s² (Eq 26, 29).
pub const G_MPS2: f64 = 9.8066;

/// Aerodynamic constant `c1 = ρ_air / 2 / 3.6²` with `ρ_air = 1.2256 kg/m³`, so that
/// `c1·C_d·C_h·A_f·u²` is in N for `u` in km/h (Eq 29).
pub const C1: f64 = 0.047285;

/// km/h in one m/s: `u [km/h] = 3.6 · v [m/s]`.
pub const KMH_PER_MPS: f64 = 3.6;

/// km/h → m/s.
///
/// ```
/// assert_eq!(accel_model::units::kmh_to_mps(36.0), 10.0);
/// ```
#[inline]
pub fn kmh_to_mps(kmh: f64) -> f64 {
    kmh / KMH_PER_MPS
}

/// m/s → km/h.
///
/// ```
/// assert_eq!(accel_model::units::mps_to_kmh(10.0), 36.0);
/// ```
#[inline]
pub fn mps_to_kmh(mps: f64) -> f64 {
    mps * KMH_PER_MPS
}
