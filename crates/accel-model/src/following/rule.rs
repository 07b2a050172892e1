//! Steady-state car-following rules (the paper's Eq 1): the speed a driver wants at a given
//! spacing (front to front, m). Speed is the control variable, as the paper asks.
//!
//! - **Pipes** (Eq 1): `ũ = min((h − h_j)/c_3, u_f)`, spacing growing linearly with speed,
//!   `h = h_j + c_3·u`; `c_3` (s) is the time gap, `h_j` the jam spacing.
//! - **Van Aerde** (Van Aerde 1995; Rakha & Crowther 2003, the paper's ref. 1):
//!   `h = c_1 + c_2/(u_f − u) + c_3·u`, calibrated from the free speed `u_f`, the speed at
//!   capacity `u_c`, the capacity `q_c` and the jam density `k_j` (one lane):
//!   `c_1 = u_f·(2u_c − u_f)/(k_j·u_c²)`, `c_2 = u_f·(u_f − u_c)²/(k_j·u_c²)`,
//!   `c_3 = 1/q_c − u_f/(k_j·u_c²)`. At `u = 0` the spacing is `c_1 + c_2/u_f = 1/k_j`; with
//!   `c_2 = 0` it is Pipes with `h_j = c_1`. The speed at a spacing is the smaller root of
//!   `c_3·u² − (h − c_1 + c_3·u_f)·u + (h − c_1)·u_f − c_2 = 0`.

use crate::error::ModelError;
use crate::rules;
use crate::units::mps_to_kmh;

crate::vocabulary::words! {
    /// A steady-state rule.
    #[schema = "RuleName"]
    pub enum Rule {
        /// Pipes (the paper's Eq 1).
        Pipes = "pipes",
        /// Van Aerde.
        VanAerde = "van_aerde",
    }
}

/// A steady-state rule with its parameters, in SI (m, s, m/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SteadyState {
    /// Pipes: `h = h_j + c_3·u`, below the desired speed.
    Pipes {
        /// Jam spacing `h_j`, m (front to front).
        jam_spacing_m: f64,
        /// Time gap `c_3`, s.
        time_gap_s: f64,
        /// Desired (free-flow) speed `u_f`, m/s.
        desired_speed_mps: f64,
    },
    /// Van Aerde: `h = c_1 + c_2/(u_f − u) + c_3·u`.
    VanAerde {
        /// `c_1`, m.
        c1_m: f64,
        /// `c_2`, m²/s.
        c2_m2ps: f64,
        /// `c_3`, s.
        c3_s: f64,
        /// Free speed `u_f`, m/s.
        desired_speed_mps: f64,
    },
}

/// The desired (free) speed, named in km/h as clients give it: in [1, 360] km/h.
fn check_desired_speed(desired_speed_mps: f64) -> Result<f64, ModelError> {
    rules::DESIRED_SPEED_KMH.check(mps_to_kmh(desired_speed_mps))
}

impl SteadyState {
    /// Pipes, checked: `h_j` in [2, 50] m, `c_3` in [0.1, 10] s, `u_f` in (0, 100] m/s.
    ///
    /// # Errors
    /// [`ModelError::Invalid`] naming the parameter.
    pub fn pipes(
        jam_spacing_m: f64,
        time_gap_s: f64,
        desired_speed_mps: f64,
    ) -> Result<Self, ModelError> {
        rules::JAM_SPACING_M.check(jam_spacing_m)?;
        rules::TIME_GAP_S.check(time_gap_s)?;
        check_desired_speed(desired_speed_mps)?;
        Ok(Self::Pipes {
            jam_spacing_m,
            time_gap_s,
            desired_speed_mps,
        })
    }

    /// Van Aerde from free speed, speed at capacity, capacity and jam density (one lane).
    ///
    /// # Errors
    /// [`ModelError::Invalid`] when `u_c` is not in `[u_f/2, u_f)` (then `c_1 < 0`) or the
    /// capacity exceeds `k_j·u_c²/u_f` (then `c_3 < 0`).
    pub fn van_aerde(
        desired_speed_mps: f64,
        speed_at_capacity_mps: f64,
        capacity_veh_per_h: f64,
        jam_density_veh_per_km: f64,
    ) -> Result<Self, ModelError> {
        check_desired_speed(desired_speed_mps)?;
        rules::JAM_DENSITY_VEH_PER_KM.check(jam_density_veh_per_km)?;
        rules::CAPACITY_VEH_PER_H.check(capacity_veh_per_h)?;
        let (uf, uc) = (desired_speed_mps, speed_at_capacity_mps);
        if !(uc.is_finite() && uc >= uf / 2.0 && uc < uf) {
            return Err(ModelError::invalid(
                "speed_at_capacity_kmh",
                format!(
                    "must be at least half the desired speed and below it ({:.1} to {:.1} km/h)",
                    uf * 1.8,
                    uf * 3.6
                ),
            ));
        }
        let kj = jam_density_veh_per_km / 1000.0; // veh/m
        let qc = capacity_veh_per_h / 3600.0; // veh/s
        let c3 = 1.0 / qc - uf / (kj * uc * uc);
        if c3 < 0.0 {
            return Err(ModelError::invalid(
                "capacity_veh_per_h",
                format!(
                    "must not exceed k_j·u_c²/u_f = {:.0} veh/h for these speeds and jam density",
                    kj * uc * uc / uf * 3600.0
                ),
            ));
        }
        Ok(Self::VanAerde {
            c1_m: uf * (2.0 * uc - uf) / (kj * uc * uc),
            c2_m2ps: uf * (uf - uc).powi(2) / (kj * uc * uc),
            c3_s: c3,
            desired_speed_mps: uf,
        })
    }

    /// The spacing at standstill, m: nothing may come closer.
    pub fn jam_spacing_m(&self) -> f64 {
        match *self {
            Self::Pipes { jam_spacing_m, .. } => jam_spacing_m,
            Self::VanAerde {
                c1_m,
                c2_m2ps,
                desired_speed_mps,
                ..
            } => c1_m + c2_m2ps / desired_speed_mps,
        }
    }

    /// The desired speed, m/s.
    pub fn desired_speed_mps(&self) -> f64 {
        match *self {
            Self::Pipes {
                desired_speed_mps, ..
            }
            | Self::VanAerde {
                desired_speed_mps, ..
            } => desired_speed_mps,
        }
    }

    /// The steady-state spacing at speed `u`, m (the closed form the speed rule inverts).
    pub fn spacing_at(&self, u: f64) -> f64 {
        match *self {
            Self::Pipes {
                jam_spacing_m,
                time_gap_s,
                ..
            } => jam_spacing_m + time_gap_s * u,
            Self::VanAerde {
                c1_m,
                c2_m2ps,
                c3_s,
                desired_speed_mps,
            } => c1_m + c2_m2ps / (desired_speed_mps - u) + c3_s * u,
        }
    }

    /// The desired speed at spacing `h` (Eq 1 with the rule's steady state), m/s, in
    /// `[0, u_f]`.
    pub fn speed_at(&self, h: f64) -> f64 {
        let u = match *self {
            Self::Pipes {
                jam_spacing_m,
                time_gap_s,
                desired_speed_mps,
            } => ((h - jam_spacing_m) / time_gap_s).min(desired_speed_mps),
            Self::VanAerde {
                c1_m,
                c2_m2ps,
                c3_s,
                desired_speed_mps: uf,
            } => {
                let d = h - c1_m;
                if c3_s <= 1e-12 {
                    // Linear: d·(u_f − u) = c_2.
                    uf - c2_m2ps / d.max(1e-12)
                } else {
                    let b = d + c3_s * uf;
                    let c = d * uf - c2_m2ps;
                    let disc = (b * b - 4.0 * c3_s * c).max(0.0);
                    // The smaller root, written to avoid cancellation when c is small.
                    2.0 * c / (b + disc.sqrt())
                }
            }
        };
        u.clamp(0.0, self.desired_speed_mps())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn pipes_inverts_its_spacing() {
        let r = SteadyState::pipes(7.5, 1.4, 25.0).unwrap();
        for u in [0.0, 1.0, 10.0, 24.9] {
            assert_relative_eq!(r.speed_at(r.spacing_at(u)), u, epsilon = 1e-12);
        }
        assert_eq!(r.speed_at(5.0), 0.0, "closer than jam spacing: stand");
        assert_eq!(r.speed_at(1e6), 25.0, "far: the desired speed");
    }

    #[test]
    fn van_aerde_inverts_its_spacing_and_meets_its_calibration() {
        // u_f = 100 km/h, u_c = 80 km/h, q_c = 2000 veh/h, k_j = 140 veh/km.
        let (uf, uc) = (100.0 / 3.6, 80.0 / 3.6);
        let r = SteadyState::van_aerde(uf, uc, 2000.0, 140.0).unwrap();
        for u in [0.0, 2.0, 10.0, 20.0, 27.0] {
            assert_relative_eq!(r.speed_at(r.spacing_at(u)), u, epsilon = 1e-9);
        }
        // Jam density: spacing 1/k_j at standstill.
        assert_relative_eq!(r.jam_spacing_m(), 1000.0 / 140.0, epsilon = 1e-12);
        // Capacity: the flow u/h(u) at u_c is q_c, and it is the maximum flow.
        let flow = |u: f64| u / r.spacing_at(u) * 3600.0;
        assert_relative_eq!(flow(uc), 2000.0, epsilon = 1e-9);
        assert!(flow(uc - 0.5) < flow(uc) && flow(uc + 0.5) < flow(uc));
    }

    #[test]
    fn van_aerde_with_no_c2_is_pipes() {
        let va = SteadyState::VanAerde {
            c1_m: 7.5,
            c2_m2ps: 0.0,
            c3_s: 1.4,
            desired_speed_mps: 25.0,
        };
        let p = SteadyState::pipes(7.5, 1.4, 25.0).unwrap();
        for h in [7.5, 8.0, 20.0, 30.0, 42.5, 100.0] {
            assert_relative_eq!(va.speed_at(h), p.speed_at(h), epsilon = 1e-12);
        }
    }

    #[test]
    fn parameters_out_of_range_name_themselves() {
        assert_eq!(
            SteadyState::pipes(1.0, 1.4, 25.0).unwrap_err().field(),
            "jam_spacing_m"
        );
        let e = SteadyState::van_aerde(27.8, 10.0, 2000.0, 140.0).unwrap_err();
        assert_eq!(e.field(), "speed_at_capacity_kmh");
        // k_j·u_c²/u_f = 0.04 · 22.2² / 27.8 veh/s = 2553 veh/h: 3000 is beyond it.
        let e = SteadyState::van_aerde(27.8, 22.2, 3000.0, 40.0).unwrap_err();
        assert_eq!(e.field(), "capacity_veh_per_h");
    }
}
