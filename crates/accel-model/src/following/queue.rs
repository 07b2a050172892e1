//! Queue discharge at a signal: vehicles stopped at the stop line at jam spacing, released
//! at `t = 0`, each crossing the line when its front passes `x = 0`. As the Highway Capacity
//! Manual measures it (HCM 2010, ch. 18 and 31): the headway of position 1 is its crossing
//! time, of position `i` the time after `i − 1`; the saturation headway `h_s` is the mean
//! headway from position 5 on; the start-up lost time is `Σ_{i=1..4} (h_i − h_s)`; the
//! saturation flow is `3600/h_s` veh/h.

use crate::cancel::Cancel;
use crate::error::ModelError;

use super::platoon::{run_platoon, Follower, Leader, Until};

/// Positions whose headways are the start-up (HCM: the first four).
pub const START_UP_POSITIONS: usize = 4;

/// What a queue's discharge gives.
#[derive(Debug, Clone, PartialEq)]
pub struct Discharge {
    /// Crossing time of each position, s.
    pub crossing_s: Vec<f64>,
    /// Headway of each position, s.
    pub headways_s: Vec<f64>,
    /// Mean headway from position 5 on, s.
    pub saturation_headway_s: f64,
    /// `3600/h_s`, veh/h.
    pub saturation_flow_veh_per_h: f64,
    /// `Σ_{i=1..4} (h_i − h_s)`, s.
    pub start_up_lost_time_s: f64,
    /// Speed of each position at the line, m/s.
    pub crossing_speed_mps: Vec<f64>,
}

/// Discharges `queue` (position 1 first): position 1's front `setback_m` behind the line,
/// each next one its jam spacing further back (its `initial_spacing_m`), all at rest. The
/// signal turns green at `t = 0`; position 1's driver reacts as to a leader that moved.
///
/// # Errors
/// [`ModelError::StepLimit`] when some vehicle has not crossed within `max_steps`;
/// [`ModelError::Invalid`] for fewer than six vehicles (no saturation headway);
/// [`ModelError::Cancelled`] once `cancel` is set.
pub fn discharge(
    queue: &[Follower],
    setback_m: f64,
    dt: f64,
    max_steps: usize,
    cancel: &Cancel,
) -> Result<Discharge, ModelError> {
    if queue.len() <= START_UP_POSITIONS + 1 {
        return Err(ModelError::invalid(
            "count",
            format!("must be more than {} vehicles: the saturation headway is measured from position {} on", START_UP_POSITIONS + 1, START_UP_POSITIONS + 1),
        ));
    }
    // Nothing ahead of position 1: a leader far ahead and faster than anyone.
    const FAR_M: f64 = 1.0e7;
    let ghost = Leader::Profile {
        t_s: vec![0.0],
        speed_mps: vec![1000.0],
    };
    // Position 1 saw the red signal as a stop at its jam spacing: it starts a reaction time
    // after green, as every follower does after its leader moves.
    let mut vehicles = queue.to_vec();
    vehicles[0].initial_spacing_m = FAR_M + setback_m;
    vehicles[0].seen_spacing_m = vehicles[0].rule.jam_spacing_m();
    let run = run_platoon(
        &ghost,
        FAR_M,
        &vehicles,
        dt,
        Until::AllPast {
            x_m: 0.0,
            max_steps,
        },
        cancel,
    )?;
    let mut crossing_s = Vec::with_capacity(queue.len());
    let mut crossing_speed_mps = Vec::with_capacity(queue.len());
    for track in &run.tracks[1..] {
        let Some(k) = track.x_m.iter().position(|&x| x >= 0.0) else {
            return Err(ModelError::StepLimit {
                limit: max_steps,
                detail: format!("not every vehicle crossed the stop line within {max_steps} steps"),
            });
        };
        if k == 0 {
            // At the line at the start (`setback_m` 0): it crosses at once.
            crossing_s.push(run.t_s[0]);
            crossing_speed_mps.push(track.speed_mps[0]);
            continue;
        }
        let (x0, x1) = (track.x_m[k - 1], track.x_m[k]);
        let w = (0.0 - x0) / (x1 - x0);
        crossing_s.push(run.t_s[k - 1] + w * (run.t_s[k] - run.t_s[k - 1]));
        crossing_speed_mps
            .push(track.speed_mps[k - 1] + w * (track.speed_mps[k] - track.speed_mps[k - 1]));
    }
    let headways_s: Vec<f64> = crossing_s
        .iter()
        .enumerate()
        .map(|(i, &t)| if i == 0 { t } else { t - crossing_s[i - 1] })
        .collect();
    let tail = &headways_s[START_UP_POSITIONS..];
    let saturation_headway_s = tail.iter().sum::<f64>() / tail.len() as f64;
    let start_up_lost_time_s = headways_s[..START_UP_POSITIONS]
        .iter()
        .map(|h| h - saturation_headway_s)
        .sum();
    Ok(Discharge {
        crossing_s,
        headways_s,
        saturation_headway_s,
        saturation_flow_veh_per_h: 3600.0 / saturation_headway_s,
        start_up_lost_time_s,
        crossing_speed_mps,
    })
}
