//! Flags that take a real number within bounds (`--tolerance`, `--speed`,
//! `--seconds`, `--noise-scale`): clap's ranged parsers are for integers.

/// A clap value parser of a number from `lo` to `hi`, both included; NaN
/// and anything else is refused with a message naming the bounds.
pub fn between(lo: f64, hi: f64) -> impl Fn(&str) -> Result<f64, String> + Clone + Send + Sync {
    move |s: &str| match s.parse::<f64>() {
        Ok(x) if (lo..=hi).contains(&x) => Ok(x),
        _ => Err(format!("`{s}` is not a number from {lo} to {hi}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_within_the_bounds_are_taken_and_others_refused() {
        let share = between(0.0, 1.0);
        assert_eq!(share("0"), Ok(0.0));
        assert_eq!(share("1"), Ok(1.0));
        assert_eq!(share("0.25"), Ok(0.25));
        for bad in ["-0.1", "1.5", "NaN", "inf", "x", ""] {
            assert!(share(bad).is_err(), "{bad}");
        }
        assert_eq!(
            between(0.01, 600.0)("0"),
            Err("`0` is not a number from 0.01 to 600".to_string())
        );
    }
}
