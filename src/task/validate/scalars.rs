//! The task-wide numbers: the tool and its motion (tool length, pivot, traversal rate or TCP
//! speed; DESIGN 3.3, 14.1), and the limits and settings of the analysis (rate and acceleration
//! limits of Section 4, the series order of Appendix A, the θ9 window, the sample period).

use super::super::error::TaskError;
use super::super::locate::Seg;
use super::super::schema;
use super::super::*;
use super::Checker;
use crate::kinematics::closed_loop::DEFAULT_PIVOT_M;

/// The tool and how it moves.
pub(super) struct Motion {
    /// Tool length beyond the tip link (m, ≥ 0).
    pub tool_length_m: f64,
    /// Joint-9 pivot beyond the TCP (m, > 0).
    pub pivot_m: f64,
    /// Tool traversal rate C9 (rad/s, > 0).
    pub traversal_rate_rad_s: f64,
    /// TCP speed (m/s, > 0), where given instead of the traversal rate.
    pub speed_m_s: Option<f64>,
}

/// The limits and settings of the analysis.
pub(super) struct Limits {
    /// Limit of |C4/C9| (> 0).
    pub rate_limit: f64,
    /// Joint-4 acceleration limit at C9 = 1 rad/s (rad/s², > 0).
    pub acceleration_limit: f64,
    /// Series order, from [`MIN_ORDER`] to [`MAX_ORDER`].
    pub order: usize,
    /// Half-width of the θ9 window (deg, 0 < w ≤ [`MAX_WINDOW_DEG`]).
    pub window_deg: f64,
    /// Trajectory sample period (s, > 0).
    pub sample_period_s: f64,
}

fn k(key: &'static str) -> [Seg<'static>; 1] {
    [Seg::Key(key)]
}

impl Checker<'_> {
    /// `tool_length`, `pivot`, `traversal_rate` and `speed` (DESIGN 14: not both of the last
    /// two), with their defaults.
    pub(super) fn motion(&self, raw: &schema::Task) -> Result<Motion, TaskError> {
        let tool_length_m = self.number(
            &k("tool_length"),
            raw.tool_length,
            DEFAULT_TOOL_LENGTH_M,
            |v| v >= 0.0,
            " m",
            "a number ≥ 0 m",
        )?;
        let pivot_m = self.positive(&k("pivot"), raw.pivot, DEFAULT_PIVOT_M, " m")?;
        let traversal_rate_rad_s = self.positive(
            &k("traversal_rate"),
            raw.traversal_rate,
            DEFAULT_TRAVERSAL_RATE,
            " rad/s",
        )?;
        // speed, export and controller conventions (DESIGN 14)
        let speed = self.positive(&k("speed"), raw.speed, 1.0, " m/s")?;
        let speed_m_s = raw.speed.map(|_| speed);
        if raw.traversal_rate.is_some() && speed_m_s.is_some() {
            return Err(TaskError::Exclusive {
                path: self.path.to_path_buf(),
                at: self.at(&k("speed")),
                first: "traversal_rate",
                second: "speed",
            });
        }
        Ok(Motion {
            tool_length_m,
            pivot_m,
            traversal_rate_rad_s,
            speed_m_s,
        })
    }

    /// `rate_limit`, `acceleration_limit`, `order`, `window` and `sample_period`, with their
    /// defaults.
    pub(super) fn limits(&self, raw: &schema::Task) -> Result<Limits, TaskError> {
        let rate_limit = self.positive(&k("rate_limit"), raw.rate_limit, DEFAULT_RATE_LIMIT, "")?;
        let acceleration_limit = self.positive(
            &k("acceleration_limit"),
            raw.acceleration_limit,
            DEFAULT_ACCELERATION_LIMIT,
            " rad/s²",
        )?;
        let order = raw.order.unwrap_or(DEFAULT_ORDER);
        if !(MIN_ORDER..=MAX_ORDER).contains(&order) {
            return Err(self.out_of_range(
                &k("order"),
                order.to_string(),
                &format!("an integer from {MIN_ORDER} to {MAX_ORDER}"),
            ));
        }
        let window_deg = self.number(
            &k("window"),
            raw.window,
            DEFAULT_WINDOW_DEG,
            |v| v > 0.0 && v <= MAX_WINDOW_DEG,
            "°",
            "a number > 0° and ≤ 90°",
        )?;
        let sample_period_s = self.positive(
            &k("sample_period"),
            raw.sample_period,
            DEFAULT_SAMPLE_PERIOD_S,
            " s",
        )?;
        Ok(Limits {
            rate_limit,
            acceleration_limit,
            order,
            window_deg,
            sample_period_s,
        })
    }
}
