//! 80 % prediction intervals of a fleet prediction under the extended physics
//! (docs/model.md §11.5): split-conformal on the development table's relative errors, by
//! drive type.
//!
//! For each of the development table's cars (`tests/fleet/fleet-dev.csv`) of a drive type,
//! the log ratio `r = ln(predicted / published)`; with the `n` ratios sorted, the interval of
//! a new car's published value is `[p·e^(−r_(⌈0.9(n+1)⌉)), p·e^(−r_(⌊0.1(n+1)⌋))]` for its
//! prediction `p`. `tests/fleet/intervals.py` derives these numbers from the service's own
//! predictions and, in the test command, fails when they are not the ones below (so a change
//! of the physics must recalibrate them), and reports what they cover out of fold.

use crate::dynamics::extended::DrivenAxle;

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

/// The 80 % intervals of a prediction: `(low, high)` of the 0–100 km/h time (s) and of the
/// top speed (km/h).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Intervals {
    /// 0–100 km/h, s (none without a predicted time).
    pub t0_100_s: Option<(f64, f64)>,
    /// Top speed, km/h.
    pub vmax_kmh: (f64, f64),
}

/// The intervals of a prediction of a car with `axle` driven.
pub fn of(axle: DrivenAxle, t0_100_s: Option<f64>, vmax_kmh: f64) -> Intervals {
    Intervals {
        t0_100_s: t0_100_s.map(|t| T0_100.of(axle).interval(t)),
        vmax_kmh: VMAX.of(axle).interval(vmax_kmh),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_interval_holds_its_prediction_when_the_ratios_straddle_zero() {
        for table in [T0_100, VMAX] {
            for axle in [DrivenAxle::Front, DrivenAxle::Rear, DrivenAxle::All] {
                let r = table.of(axle);
                assert!(r.lower < 0.0 && r.upper > 0.0, "{axle:?}");
                let (lo, hi) = r.interval(10.0);
                assert!(lo < 10.0 && 10.0 < hi);
            }
        }
    }
}
