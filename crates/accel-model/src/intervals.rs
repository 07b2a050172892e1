//! 80 % prediction intervals of a fleet prediction under the extended physics
//! (docs/model.md §11.5): split-conformal on the development table's relative errors, by
//! drive type.
//!
//! For each of the development table's cars (`vehicles/fleet-dev.csv`) of a drive type,
//! the log ratio `r = ln(predicted / published)`; with the `n` ratios sorted, the interval of
//! a new car's published value is `[p·e^(−r_(⌈0.9(n+1)⌉)), p·e^(−r_(⌊0.1(n+1)⌋))]` for its
//! prediction `p`. `tests/fleet/intervals.py` derives these numbers from the service's own
//! predictions and, in the test command, fails when they are not the ones below (so a change
//! of the physics must recalibrate them), and reports what they cover out of fold.

use crate::dynamics::extended::{DrivenAxle, Extension};
use crate::units::mps_to_kmh;

/// The lower and upper conformal log ratios `ln(predicted / published)` of one drive type.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ratios {
    /// The ⌊0.1(n+1)⌋-th smallest ratio.
    pub lower: f64,
    /// The ⌈0.9(n+1)⌉-th smallest ratio.
    pub upper: f64,
}

impl Ratios {
    /// The interval `(low, high)` of the published value for a prediction `predicted`.
    ///
    /// ```
    /// use accel_model::intervals::Ratios;
    /// // Predictions 10 % slow to 5 % fast: a predicted 10 s lies in [10/1.05, 10/0.9] s.
    /// let r = Ratios { lower: (0.9f64).ln(), upper: (1.05f64).ln() };
    /// let (lo, hi) = r.interval(10.0);
    /// assert!((lo - 10.0 / 1.05).abs() < 1e-12 && (hi - 10.0 / 0.9).abs() < 1e-12);
    /// ```
    pub fn interval(&self, predicted: f64) -> (f64, f64) {
        (
            predicted * (-self.upper).exp(),
            predicted * (-self.lower).exp(),
        )
    }
}

/// The ratios of each drive type.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ByDrive {
    /// Front-wheel drive.
    pub front: Ratios,
    /// Rear-wheel drive.
    pub rear: Ratios,
    /// All-wheel drive.
    pub all: Ratios,
}

impl ByDrive {
    /// The ratios of `axle`.
    pub fn of(&self, axle: DrivenAxle) -> Ratios {
        match axle {
            DrivenAxle::Front => self.front,
            DrivenAxle::Rear => self.rear,
            DrivenAxle::All => self.all,
        }
    }
}

/// The 0–100 km/h time's ratios (48 front-, 11 rear-, 17 all-wheel-drive cars).
pub const T0_100: ByDrive = ByDrive {
    front: Ratios {
        lower: -0.1062515650817988,
        upper: 0.10538513073948816,
    },
    rear: Ratios {
        lower: -0.24987675255466973,
        upper: 0.2771055038860357,
    },
    all: Ratios {
        lower: -0.1511847122904138,
        upper: 0.05695688694343043,
    },
};

/// The top speed's ratios (48, 11, 12 cars: those listed at 250 km/h, the electronic
/// limiter, left out).
pub const VMAX: ByDrive = ByDrive {
    front: Ratios {
        lower: -0.05517527127359677,
        upper: 0.03215525967904646,
    },
    rear: Ratios {
        lower: -0.038253247965352136,
        upper: 0.16938640542238473,
    },
    all: Ratios {
        lower: -0.03189019887036182,
        upper: 0.17571272948686578,
    },
};

/// An electric car's 0–100 km/h ratios (26 front-, 31 rear-, 56 all-wheel-drive cars of
/// `vehicles/ev-dev.csv`, posted with the published top speed as `top_speed_limit_kmh`;
/// the Leapmotor T03, limited to 100 km/h, has no time).
pub const ELECTRIC_T0_100: ByDrive = ByDrive {
    front: Ratios {
        lower: -0.1267102650563753,
        upper: 0.16229890529422494,
    },
    rear: Ratios {
        lower: -0.12166181706913887,
        upper: 0.08749935314799086,
    },
    all: Ratios {
        lower: -0.16300170061330074,
        upper: 0.17713451621763376,
    },
};

/// An electric car's top speed without a top-speed limit given, the physics' own (26, 32, 56
/// cars): every published top speed is the maker's limit, 20–40 % under what the drive
/// could reach, so both ratios are above 0 and the interval lies below the prediction. With
/// the limit given and held, the interval is the limit itself.
pub const ELECTRIC_VMAX: ByDrive = ByDrive {
    front: Ratios {
        lower: 0.1981538946106036,
        upper: 0.49733503358349157,
    },
    rear: Ratios {
        lower: 0.18023439669152866,
        upper: 0.4583703033485904,
    },
    all: Ratios {
        lower: 0.2493861815185668,
        upper: 0.505553751836889,
    },
};

/// The 80 % intervals of a prediction: `(low, high)` of the 0–100 km/h time (s) and of the
/// top speed (km/h).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Intervals {
    /// 0–100 km/h, s (none without a predicted time).
    pub t0_100_s: Option<(f64, f64)>,
    /// Top speed, km/h.
    pub vmax_kmh: (f64, f64),
}

/// The intervals of a prediction of a car of extended physics `ext`: by its driven axle, from
/// the electric tables for an electric drive; a top speed held at the car's given limit is
/// the limit itself (the maker's figure, not a prediction).
pub fn of(ext: &Extension, t0_100_s: Option<f64>, vmax_kmh: f64) -> Intervals {
    let axle = ext.axle();
    let (t, v) = match ext.motor() {
        Some(_) => (ELECTRIC_T0_100, ELECTRIC_VMAX),
        None => (T0_100, VMAX),
    };
    let held = ext
        .top_speed_limit_mps()
        .is_some_and(|l| (mps_to_kmh(l) - vmax_kmh).abs() <= 1e-9 * vmax_kmh);
    Intervals {
        t0_100_s: t0_100_s.map(|s| t.of(axle).interval(s)),
        vmax_kmh: if held {
            (vmax_kmh, vmax_kmh)
        } else {
            v.of(axle).interval(vmax_kmh)
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_interval_holds_its_prediction_when_the_ratios_straddle_zero() {
        for table in [T0_100, VMAX, ELECTRIC_T0_100] {
            for axle in [DrivenAxle::Front, DrivenAxle::Rear, DrivenAxle::All] {
                let r = table.of(axle);
                assert!(r.lower < 0.0 && r.upper > 0.0, "{axle:?}");
                let (lo, hi) = r.interval(10.0);
                assert!(lo < 10.0 && 10.0 < hi);
            }
        }
        // An electric car's own top speed is above every maker's limit: the interval below it.
        for axle in [DrivenAxle::Front, DrivenAxle::Rear, DrivenAxle::All] {
            let (lo, hi) = ELECTRIC_VMAX.of(axle).interval(200.0);
            assert!(lo < hi && hi < 200.0, "{axle:?}");
        }
    }

    #[test]
    fn an_electric_car_takes_its_own_ratios_and_a_held_limit_is_its_interval() {
        use crate::dynamics::extended::{ExtensionSpec, Motor, MotorSpec};
        let motor = Motor::new(MotorSpec {
            max_torque_nm: Some(310.0),
            reduction_ratio: 11.5,
            wheel_radius_m: 0.35,
            motors: 1,
        })
        .unwrap();
        let spec = |motor: Option<Motor>, limit_kmh: Option<f64>| {
            Extension::new(ExtensionSpec {
                motor,
                top_speed_limit_mps: limit_kmh.map(crate::units::kmh_to_mps),
                ..ExtensionSpec::neutral(DrivenAxle::Rear)
            })
            .unwrap()
        };
        let ev = of(&spec(Some(motor.clone()), None), Some(8.0), 200.0);
        assert_eq!(ev.t0_100_s, Some(ELECTRIC_T0_100.rear.interval(8.0)));
        assert_eq!(ev.vmax_kmh, ELECTRIC_VMAX.rear.interval(200.0));
        let ice = of(&spec(None, None), Some(8.0), 200.0);
        assert_eq!(ice.t0_100_s, Some(T0_100.rear.interval(8.0)));
        // 160 km/h held: the limit; a car under its limit of 250 keeps the ratios.
        let held = of(&spec(Some(motor.clone()), Some(160.0)), Some(8.0), 160.0);
        assert_eq!(held.vmax_kmh, (160.0, 160.0));
        let under = of(&spec(Some(motor), Some(250.0)), Some(8.0), 200.0);
        assert_eq!(under.vmax_kmh, ELECTRIC_VMAX.rear.interval(200.0));
    }
}
