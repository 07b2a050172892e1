//! The model layer's one error type.

/// Why a model input was refused or a computation could not be done.
///
/// Every variant names the offending field (as a path relative to the input it belongs to,
/// e.g. `mass_kg` or `stations/3/distance_m`) so that callers can point at it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// A value is not finite or lies outside its physical range.
    #[error("{field}: {rule}")]
    Invalid {
        /// The field, as a `/`-separated path relative to its owner (`mass_kg`).
        field: String,
        /// The rule it breaks, for people (`must be in (0, 1]`).
        rule: String,
    },
    /// The vehicle cannot reach what was asked of it (a speed above its equilibrium
    /// speed, or a grade it cannot climb when an equilibrium is required).
    #[error("{field}: {reason}")]
    Unreachable {
        /// The field that asks for the impossible (`until/speed_kmh`).
        field: String,
        /// Why it cannot be reached, with the numbers.
        reason: String,
    },
    /// The run would need more steps than the configured bound.
    #[error("the run would take more than {limit} steps ({detail})")]
    StepLimit {
        /// The bound on the number of steps.
        limit: usize,
        /// What was asked and what would be needed.
        detail: String,
    },
    /// Nobody waits for the answer any more (see [`crate::cancel`]).
    #[error("cancelled: nobody waits for the answer")]
    Cancelled,
}

impl ModelError {
    /// A value breaking a rule.
    pub fn invalid(field: impl Into<String>, rule: impl Into<String>) -> Self {
        Self::Invalid {
            field: field.into(),
            rule: rule.into(),
        }
    }

    /// The field this error is about.
    pub fn field(&self) -> &str {
        match self {
            Self::Invalid { field, .. } | Self::Unreachable { field, .. } => field,
            Self::StepLimit { .. } => "simulation",
            Self::Cancelled => "",
        }
    }

    /// The same error with `prefix/` put before its field path.
    #[must_use]
    pub fn within(self, prefix: &str) -> Self {
        let join = |f: String| {
            if f.is_empty() {
                prefix.to_owned()
            } else {
                format!("{prefix}/{f}")
            }
        };
        match self {
            Self::Invalid { field, rule } => Self::Invalid {
                field: join(field),
                rule,
            },
            Self::Unreachable { field, reason } => Self::Unreachable {
                field: join(field),
                reason,
            },
            other => other,
        }
    }
}

/// Checks that `value` is finite and in `[min, max]` (`min_open`/`max_open` exclude an end).
///
/// # Errors
/// [`ModelError::Invalid`] naming `field` and the interval.
pub fn check_range(
    field: &str,
    value: f64,
    min: f64,
    min_open: bool,
    max: f64,
    max_open: bool,
) -> Result<f64, ModelError> {
    let lo_ok = if min_open { value > min } else { value >= min };
    let hi_ok = if max_open { value < max } else { value <= max };
    if value.is_finite() && lo_ok && hi_ok {
        Ok(value)
    } else {
        let rule = format!(
            "must be a finite number in {}{min}, {max}{} (got {value})",
            if min_open { "(" } else { "[" },
            if max_open { ")" } else { "]" },
        );
        Err(ModelError::invalid(field, rule))
    }
}
