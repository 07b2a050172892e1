//! A run as JSON, written straight into one pre-sized buffer: the service's hot path.

use super::trajectory::summary;
use super::{Values, TRAJECTORY_COLUMNS};
use crate::http::error::ApiError;
use crate::http::output::round;
use crate::http::responses::VehicleRef;
use accel_model::dynamics::Run;
use accel_model::intervals::Intervals;
use accel_model::vocabulary::Words;

/// The JSON body of a run: the same document as `serde_json::to_vec(&respond(..))` (a test
/// holds them equal), without building the intermediate columns.
///
/// # Errors
/// 500 if the vehicle or the summary do not serialise (they do).
pub fn json_body(
    vehicle: &VehicleRef,
    run: &Run,
    d: Option<u8>,
    within: Option<Intervals>,
) -> Result<Vec<u8>, ApiError> {
    let t = &run.trajectory;
    let mut out = Vec::with_capacity(256 + t.len() * 10 * 19);
    let mut num = zmij::Buffer::new();
    out.extend_from_slice(b"{\"vehicle\":");
    serde_json::to_writer(&mut out, vehicle).map_err(|e| ApiError::Internal(e.to_string()))?;
    out.push(b',');
    for column in &TRAJECTORY_COLUMNS {
        out.push(b'"');
        out.extend_from_slice(column.name.as_bytes());
        out.extend_from_slice(b"\":[");
        match column.values(t) {
            Values::Numbers { values, scale } => {
                let digits = match column.max_decimals {
                    Some(max) => Some(d.unwrap_or(max).min(max)),
                    None => d,
                };
                write_numbers(&mut out, &mut num, values, scale, digits);
            }
            Values::Limits(limits) => {
                for (i, &l) in limits.iter().enumerate() {
                    if i > 0 {
                        out.push(b',');
                    }
                    out.push(b'"');
                    out.extend_from_slice(l.word().as_bytes());
                    out.push(b'"');
                }
            }
        }
        out.extend_from_slice(b"],");
    }
    out.extend_from_slice(b"\"summary\":");
    serde_json::to_writer(&mut out, &summary(run, d).with_intervals(within, d))
        .map_err(|e| ApiError::Internal(e.to_string()))?;
    out.push(b'}');
    Ok(out)
}

/// `values` times `scale`, comma-separated, rounded to `digits` decimals. Formatting a float
/// is the cost here: a value equal to the one before it (a constant grade, the friction
/// limit) reuses the bytes already written.
fn write_numbers(
    out: &mut Vec<u8>,
    num: &mut zmij::Buffer,
    values: &[f64],
    scale: f64,
    digits: Option<u8>,
) {
    let power = digits.map(|d| 10f64.powi(i32::from(d)));
    let mut previous: Option<(u64, usize, usize)> = None;
    for (i, &v) in values.iter().enumerate() {
        if i > 0 {
            out.push(b',');
        }
        let v = v * scale;
        let start = out.len();
        match (digits, power) {
            (Some(d), Some(power)) if (v * power).abs() < 1e15 => {
                let scaled = (v * power).round();
                match previous {
                    Some((p, a, b)) if p == scaled.to_bits() => out.extend_from_within(a..b),
                    _ => write_fixed(out, scaled, d),
                }
                previous = Some((scaled.to_bits(), start, out.len()));
            }
            _ => {
                let v = round(v, digits);
                match previous {
                    Some((p, a, b)) if p == v.to_bits() => out.extend_from_within(a..b),
                    _ if v.is_finite() => out.extend_from_slice(num.format_finite(v).as_bytes()),
                    _ => out.extend_from_slice(b"null"),
                }
                previous = Some((v.to_bits(), start, out.len()));
            }
        }
    }
}

/// Writes the number `scaled·10^−d` (`scaled` an integer below 1e15 in magnitude) from its
/// digits: exact, and it reads back as the f64 nearest to that decimal, which is what
/// `round(v, d)` is. Much cheaper than a shortest-form search.
pub(crate) fn write_fixed(out: &mut Vec<u8>, scaled: f64, d: u8) {
    if scaled < 0.0 || (scaled == 0.0 && scaled.is_sign_negative()) {
        out.push(b'-');
    }
    // Exact: |scaled| < 1e15 < 2^53.
    let n = scaled.abs() as u64;
    let mut ibuf = itoa::Buffer::new();
    let digits = ibuf.format(n).as_bytes();
    let d = usize::from(d);
    let (int, frac): (&[u8], &[u8]) = if digits.len() > d {
        digits.split_at(digits.len() - d)
    } else {
        (b"0", digits)
    };
    out.extend_from_slice(int);
    out.push(b'.');
    let lead = d.saturating_sub(frac.len());
    let frac_trimmed = match frac.iter().rposition(|&c| c != b'0') {
        Some(last) => &frac[..=last],
        None => {
            out.push(b'0');
            return;
        }
    };
    out.extend(std::iter::repeat_n(b'0', lead));
    out.extend_from_slice(frac_trimmed);
}
