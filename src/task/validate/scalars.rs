//! The task-wide numbers: the tool and its motion (tool length, pivot, traversal rate or TCP
//! speed; DESIGN 3.3, 14.1), and the limits and settings of the analysis (rate and acceleration
//! limits of Section 4, the series order of Appendix A, the θ9 window, the sample period).

use super::super::error::TaskError;
use super::super::locate::Seg;
use super::super::schema;
use super::super::*;
use super::Checker;
use crate::error::Num;
use crate::kinematics::closed_loop::{Seam, DEFAULT_PIVOT_M};
use crate::method::maneuver::sample::MAX_SAMPLES;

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
        let pivot_m = self.up_to(&k("pivot"), raw.pivot, DEFAULT_PIVOT_M, MAX_POINT_M, " m")?;
        let traversal_rate_rad_s = self.up_to(
            &k("traversal_rate"),
            raw.traversal_rate,
            DEFAULT_TRAVERSAL_RATE,
            MAX_TRAVERSAL_RATE,
            " rad/s",
        )?;
        // speed, export and controller conventions (DESIGN 14)
        let speed = self.up_to(&k("speed"), raw.speed, 1.0, MAX_SPEED_M_S, " m/s")?;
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
        let rate_limit = self.up_to(
            &k("rate_limit"),
            raw.rate_limit,
            DEFAULT_RATE_LIMIT,
            MAX_RATE_LIMIT,
            "",
        )?;
        let acceleration_limit = self.positive(
            &k("acceleration_limit"),
            raw.acceleration_limit,
            DEFAULT_ACCELERATION_LIMIT,
            " rad/s²",
        )?;
        if let Some((written, notation)) = self
            .at(&k("order"))
            .and_then(|p| super::super::locate::non_decimal_at(self.text, p))
        {
            // read as an integer by serde_yaml, but refused as every number field refuses it
            return Err(TaskError::NotDecimal {
                path: self.path.to_path_buf(),
                at: self.at(&k("order")),
                field: "order".into(),
                written: written.to_string(),
                notation,
            });
        }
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

/// The fields of the time base as written (`None`: defaulted), for the checks against the cases.
#[derive(Clone, Copy)]
pub(super) struct Written {
    pub sample_period: Option<f64>,
    pub traversal_rate: Option<f64>,
    pub speed: Option<f64>,
}

impl Written {
    pub(super) fn of(raw: &schema::Task) -> Written {
        Written {
            sample_period: raw.sample_period,
            traversal_rate: raw.traversal_rate,
            speed: raw.speed,
        }
    }
}

/// The part of a case's seam its trajectory covers, as the task fixes it (rad of θ9; m on a
/// line seam; DESIGN 15.2): θ9ref ± `window` for a deflection and an arc without `from`/`to`,
/// the arc's `to` − `from`, the line's length.
fn case_span(case: &Case, window_rad: f64) -> f64 {
    match case.seam.map(|s| (s.span, s.seam)) {
        Some((SeamSpan::Angles { from_rad, to_rad }, _)) => to_rad - from_rad,
        Some((SeamSpan::Points { end }, Seam::Line { point, .. })) => {
            (nalgebra::Point3::from(end) - point).norm()
        }
        _ => 2.0 * window_rad,
    }
}

/// Whether a case is a line seam, on which θ9 is the TCP's travel (m) and C9 its speed (m/s).
fn is_line(case: &Case) -> bool {
    matches!(
        case.seam,
        Some(CaseSeam {
            seam: Seam::Line { .. },
            ..
        })
    )
}

impl Checker<'_> {
    /// The time base against the cases (DESIGN 8): on a line seam `traversal_rate` is the
    /// TCP's speed and within [`MAX_SPEED_M_S`]; and every case whose C9 the task fixes
    /// (`traversal_rate`, or `speed` on a line seam) has at most [`MAX_SAMPLES`] samples over
    /// its span at `sample_period`. (C9 from `speed` on an arc follows from the loop, and its
    /// samples are counted when the case is planned.)
    pub(super) fn time_base(
        &self,
        raw: &Written,
        motion: &Motion,
        limits: &Limits,
        cases: &[Case],
    ) -> Result<(), TaskError> {
        let rate = motion.traversal_rate_rad_s;
        if let (Some(_), Some(i)) = (raw.traversal_rate, cases.iter().position(is_line)) {
            if rate > MAX_SPEED_M_S {
                return Err(self.out_of_range(
                    &k("traversal_rate"),
                    format!("{} m/s", Num(rate)),
                    &format!(
                        "a number ≤ {MAX_SPEED_M_S} m/s: cases[{i}] is a line seam, where \
                         `traversal_rate` is the TCP's speed (m/s)"
                    ),
                ));
            }
        }
        let period = limits.sample_period_s;
        for (i, case) in cases.iter().enumerate() {
            let (c9, unit) = match (motion.speed_m_s, is_line(case)) {
                (Some(v), true) => (v, "m/s"),
                (Some(_), false) => continue,
                (None, line) => (rate, if line { "m/s" } else { "rad/s" }),
            };
            let span = case_span(case, limits.window_deg.to_radians());
            let duration = span / c9;
            let samples = duration / period;
            if samples < MAX_SAMPLES as f64 {
                continue;
            }
            // the field written that sets the count: the period, else the rate or speed
            let (key, value) = match (raw.sample_period, raw.traversal_rate, raw.speed) {
                (None, Some(r), _) => ("traversal_rate", format!("{} {unit}", Num(r))),
                (None, None, Some(v)) => ("speed", format!("{} m/s", Num(v))),
                _ => ("sample_period", format!("{} s", Num(period))),
            };
            // to a thousandth, as a reader takes them in
            let r = |v: f64| Num((v * 1e3).round() / 1e3);
            let span_text = if is_line(case) {
                format!("{} m", r(span))
            } else {
                format!("{}°", r(span.to_degrees()))
            };
            return Err(self.out_of_range(
                &k(key),
                value,
                &format!(
                    "at most {MAX_SAMPLES} samples per trajectory: cases[{i}] ('{}') covers \
                     {span_text} at C9 = {} {unit} in {} s, {:.3e} samples of {} s; choose a \
                     longer `sample_period` or a higher `traversal_rate` or `speed`",
                    case.name,
                    Num(c9),
                    r(duration),
                    samples,
                    Num(period)
                ),
            ));
        }
        Ok(())
    }
}
