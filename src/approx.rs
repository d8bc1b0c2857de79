//! `assert_approx_eq!(a, b, eps)`, printing both values on failure.

/// Asserts `|a − b| ≤ eps`, printing both values and the difference.
#[macro_export]
macro_rules! assert_approx_eq {
    ($a:expr, $b:expr, $eps:expr) => {{
        let (a, b, eps): (f64, f64, f64) = ($a as f64, $b as f64, $eps as f64);
        assert!(
            (a - b).abs() <= eps,
            "assert_approx_eq failed: {} = {a}, {} = {b}, difference {} > {eps}",
            stringify!($a),
            stringify!($b),
            (a - b).abs()
        );
    }};
}
