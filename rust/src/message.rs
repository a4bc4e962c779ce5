//! How numbers are written in error messages: short and exact enough to act on.

/// `x` as a person would write it: plain decimals for ordinary magnitudes (0.05, 60, 1000),
/// scientific notation for very small or large ones (1e-12, 1e6, 1.5e300), so that a bound
/// like `f64::MIN_POSITIVE` or a value like 1e300 never prints as hundreds of digits.
pub(crate) fn number(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-3..1e5).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::number;

    #[test]
    fn ordinary_numbers_are_plain_and_extreme_ones_scientific() {
        let shown: Vec<String> = [0.0, 0.05, 1.0, 60.0, -4.5, 1e6, 1e-12, 1e300, f64::MIN_POSITIVE, f64::NAN, f64::NEG_INFINITY].map(number).to_vec();
        assert_eq!(shown, ["0", "0.05", "1", "60", "-4.5", "1e6", "1e-12", "1e300", "2.2250738585072014e-308", "NaN", "-inf"]);
    }
}
