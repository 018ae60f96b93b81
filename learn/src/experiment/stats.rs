//! The tests behind the report's claims: Student's t tests (one-sample,
//! paired, Welch) with the t distribution of `statrs`, and confidence
//! intervals.
//!
//! Which unit a test uses is the caller's choice; the report uses scenario
//! means (the mean over seeds of each scenario), because the noiseless
//! simulator is deterministic except for tie breaks: seeds of one scenario
//! are not independent samples, scenarios are.

use statrs::distribution::{ContinuousCDF, StudentsT};

use crate::assess::Summary;

/// The alternative hypothesis of a test.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Alternative {
    /// The mean (or mean difference) is greater than the null value.
    Greater,
    /// It is less.
    Less,
    /// It differs.
    TwoSided,
}

/// The outcome of a t test.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TTest {
    /// The mean (one-sample), mean difference (paired) or difference of means
    /// (Welch) that was tested.
    pub estimate: f64,
    pub t: f64,
    /// Degrees of freedom (fractional for Welch's test).
    pub df: f64,
    /// The p value under the chosen alternative.
    pub p: f64,
    pub alternative: Alternative,
    /// Half the width of the two-sided 95% confidence interval of `estimate`.
    pub ci95: f64,
}

impl TTest {
    /// `t(5) = 3.10, p = 0.014`.
    pub fn describe(&self) -> String {
        format!(
            "t({}) = {:.2}, {}",
            fmt_df(self.df),
            self.t,
            p_clause(self.p)
        )
    }
}

fn fmt_df(df: f64) -> String {
    if (df - df.round()).abs() < 1e-9 {
        format!("{df:.0}")
    } else {
        format!("{df:.1}")
    }
}

/// A p value for people: `p = 0.026` (three decimals), `p < 0.001` below that.
pub fn p_clause(p: f64) -> String {
    if p < 0.001 {
        "p < 0.001".to_string()
    } else {
        format!("p = {p:.3}")
    }
}

/// The test of `estimate` against 0 with standard error `se` and `df`
/// degrees of freedom. A zero standard error (all differences equal) gives
/// an infinite t and a p value of 0 or 1, or t = 0 if the estimate is 0.
fn t_test(estimate: f64, se: f64, df: f64, alternative: Alternative) -> TTest {
    let t = if se > 0.0 {
        estimate / se
    } else if estimate == 0.0 {
        0.0
    } else {
        estimate.signum() * f64::INFINITY
    };
    let dist = StudentsT::new(0.0, 1.0, df).expect("df > 0");
    let cdf = |x: f64| {
        if x == f64::INFINITY {
            1.0
        } else if x == f64::NEG_INFINITY {
            0.0
        } else {
            dist.cdf(x)
        }
    };
    let p = match alternative {
        Alternative::Greater => 1.0 - cdf(t),
        Alternative::Less => cdf(t),
        Alternative::TwoSided => (2.0 * (1.0 - cdf(t.abs()))).min(1.0),
    };
    let ci95 = dist.inverse_cdf(0.975) * se;
    TTest {
        estimate,
        t,
        df,
        p,
        alternative,
        ci95,
    }
}

/// One-sample t test of the mean of `xs` against `mu`; `None` for fewer than
/// two values.
pub fn one_sample(xs: &[f64], mu: f64, alternative: Alternative) -> Option<TTest> {
    let s = Summary::of(xs);
    (s.n >= 2)
        .then(|| {
            t_test(
                s.mean - mu,
                s.std / (s.n as f64).sqrt(),
                (s.n - 1) as f64,
                alternative,
            )
        })
        .map(|t| TTest {
            estimate: s.mean,
            ..t
        })
}

/// Paired t test of the differences `a[i] - b[i]` against 0; `None` unless
/// both have the same length of at least two.
pub fn paired(a: &[f64], b: &[f64], alternative: Alternative) -> Option<TTest> {
    if a.len() != b.len() {
        return None;
    }
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    let s = Summary::of(&d);
    (s.n >= 2).then(|| {
        t_test(
            s.mean,
            s.std / (s.n as f64).sqrt(),
            (s.n - 1) as f64,
            alternative,
        )
    })
}

/// Welch's two-sample t test of `mean(a) - mean(b)` against 0 (unequal
/// variances, Welch–Satterthwaite degrees of freedom); `None` unless both
/// have at least two values.
pub fn welch(a: &[f64], b: &[f64], alternative: Alternative) -> Option<TTest> {
    let (sa, sb) = (Summary::of(a), Summary::of(b));
    if sa.n < 2 || sb.n < 2 {
        return None;
    }
    let (va, vb) = (sa.std.powi(2) / sa.n as f64, sb.std.powi(2) / sb.n as f64);
    let se = (va + vb).sqrt();
    let df = if se > 0.0 {
        (va + vb).powi(2) / (va.powi(2) / (sa.n - 1) as f64 + vb.powi(2) / (sb.n - 1) as f64)
    } else {
        (sa.n + sb.n - 2) as f64
    };
    Some(t_test(sa.mean - sb.mean, se, df, alternative))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() < tol
    }

    // Reference values from SciPy 1.x: scipy.stats.ttest_1samp, ttest_rel,
    // ttest_ind(equal_var=False), t.ppf.

    #[test]
    fn one_sample_matches_r() {
        // ttest_1samp([0.5, 0.7, 0.4, 0.9, 0.6, 0.45], 0.35, alternative="greater")
        let t = one_sample(&[0.5, 0.7, 0.4, 0.9, 0.6, 0.45], 0.35, Alternative::Greater).unwrap();
        assert!(close(t.t, 3.190862, 1e-5), "{t:?}");
        assert_eq!(t.df, 5.0);
        assert!(close(t.p, 0.012121, 1e-5), "{t:?}");
        assert!(close(t.estimate, 0.591667, 1e-6));
        // t.ppf(0.975, 5) * std / sqrt(6)
        assert!(close(t.ci95, 0.194688, 1e-5), "{t:?}");
        let two = one_sample(
            &[0.5, 0.7, 0.4, 0.9, 0.6, 0.45],
            0.35,
            Alternative::TwoSided,
        )
        .unwrap();
        assert!(close(two.p, 0.024242, 1e-5));
        assert!(one_sample(&[0.5], 0.35, Alternative::Greater).is_none());
    }

    #[test]
    fn paired_matches_r() {
        // ttest_rel(a, b)
        let a = [0.62, 0.71, 0.55, 0.80, 0.49, 0.66];
        let b = [0.48, 0.67, 0.25, 0.45, 0.88, 0.35];
        let t = paired(&a, &b, Alternative::TwoSided).unwrap();
        assert!(close(t.estimate, 0.125, 1e-12));
        assert!(close(t.t, 1.098932, 1e-5), "{t:?}");
        assert!(close(t.p, 0.321874, 1e-5), "{t:?}");
        assert!(paired(&a, &b[..5], Alternative::TwoSided).is_none());
    }

    #[test]
    fn welch_matches_r() {
        // ttest_ind(a, b, equal_var=False)
        let a = [0.62, 0.71, 0.55, 0.80, 0.49, 0.66];
        let b = [0.30, 0.28, 0.45, 0.20];
        let t = welch(&a, &b, Alternative::TwoSided).unwrap();
        assert!(close(t.t, 4.782300, 1e-5), "{t:?}");
        assert!(close(t.df, 6.893398, 1e-5), "{t:?}");
        assert!(close(t.p, 0.002093, 1e-5), "{t:?}");
    }

    #[test]
    fn constant_samples_give_clear_answers() {
        let same = one_sample(&[0.5, 0.5, 0.5], 0.35, Alternative::Greater).unwrap();
        assert_eq!((same.t, same.p), (f64::INFINITY, 0.0));
        let equal = paired(&[0.4, 0.6], &[0.4, 0.6], Alternative::TwoSided).unwrap();
        assert_eq!((equal.t, equal.p), (0.0, 1.0));
        assert_eq!(p_clause(0.0004), "p < 0.001");
        assert_eq!(same.describe(), "t(2) = inf, p < 0.001");
    }
}
