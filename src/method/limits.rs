//! The rate-limit rules of Section 4: the avoidance maneuver is evaluated at a high rate limit
//! (C4/C9 = ±48) that "is subsequently reduced as needed to be below what is measured on the
//! actual path, otherwise, the avoidance maneuver isn't needed". The maneuver's own limits
//! (Eqs. (1)-(3)) belong to [`crate::method::maneuver`].

/// [`halving_limit`] halves the rate limit no further than this (|C4/C9|, dimensionless), so
/// that a zero peak ends the halving; the value is empirical.
const MIN_HALVED_LIMIT: f64 = 1e-6;

/// The paper's Limit rule for a through path (DESIGN 4.5): the rate limit (|C4/C9|,
/// dimensionless) halved until it is below the peak |C4/C9| of the actual path, with the sign
/// against the peak's: the maneuver's own C4/C9, which joins the actual path's two branches
/// against its steep rise (DESIGN 3.4, 7.12). Reproduces the Limit of every MA1400 through row
/// of Table 2, sign included.
pub fn halving_limit(rate_limit: f64, peak: f64) -> f64 {
    let mut limit = rate_limit;
    while limit > peak.abs() && limit > MIN_HALVED_LIMIT {
        limit *= 0.5;
    }
    -limit * peak.signum()
}

#[cfg(test)]
mod tests {
    use super::halving_limit;

    #[test]
    fn table2_through_rows() {
        // peak |C4/C9| of the MA1400 through rows (DESIGN 4.5) and the paper's |Limit|, of the
        // sign against the peak's
        for (peak, limit) in [(8.3, 6.0), (17.2, 12.0), (37.0, 24.0), (86.9, 48.0)] {
            assert_eq!(halving_limit(48.0, peak), -limit);
            assert_eq!(halving_limit(48.0, -peak), limit);
        }
    }
}
