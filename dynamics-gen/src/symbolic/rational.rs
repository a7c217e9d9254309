//! Exact rational coefficients.
//!
//! A description's `f64` constants become exact rationals through their shortest round-trip
//! decimal (`0.4` → 2/5, `9.81` → 981/100): what the author wrote is what gets folded. Big
//! integers keep every product exact, however many digits a constant has.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{ToPrimitive, Zero};

/// An exact coefficient.
pub type Rational = BigRational;

/// The exact value of `x`'s shortest round-trip decimal, or `None` when `x` is not finite.
pub fn from_f64(x: f64) -> Option<Rational> {
    if !x.is_finite() {
        return None;
    }
    // Rust prints finite f64 in plain positional notation, never with an exponent.
    let text = format!("{x}");
    let (negative, digits) = match text.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, text.as_str()),
    };
    let (int_part, frac_part) = digits.split_once('.').unwrap_or((digits, ""));
    let numer: BigInt = format!("{int_part}{frac_part}").parse().ok()?;
    let denom = num_traits::pow(BigInt::from(10), frac_part.len());
    let value = Rational::new(numer, denom);
    Some(if negative { -value } else { value })
}

/// An integer as a rational.
pub fn int(n: i64) -> Rational {
    Rational::from_integer(BigInt::from(n))
}

/// `n / d`; `d` must not be zero.
pub fn ratio(n: i64, d: i64) -> Rational {
    Rational::new(BigInt::from(n), BigInt::from(d))
}

/// The nearest `f64` (correctly rounded for all but astronomically large operands).
pub fn to_f64(r: &Rational) -> f64 {
    if r.is_zero() {
        return 0.0;
    }
    r.to_f64().unwrap_or(f64::NAN)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shortest_decimals_become_exact_fractions() {
        assert_eq!(from_f64(0.4), Some(ratio(2, 5)));
        assert_eq!(from_f64(-9.81), Some(ratio(-981, 100)));
        assert_eq!(from_f64(15.0), Some(int(15)));
        assert_eq!(from_f64(1e-7), Some(ratio(1, 10_000_000)));
        assert_eq!(from_f64(f64::NAN), None);
        assert_eq!(from_f64(f64::INFINITY), None);
    }

    #[test]
    fn many_digit_constants_stay_exact() {
        // 1/3 prints as 0.3333333333333333 (16 digits): its fifth power needs 80 digits of
        // denominator, far beyond i128, and stays exact.
        let third = from_f64(1.0 / 3.0).unwrap();
        let product = &third * &third * &third * &third * &third;
        assert_eq!(*product.denom(), num_traits::pow(BigInt::from(10), 80));
        approx::assert_relative_eq!(
            to_f64(&product),
            (1.0f64 / 3.0).powi(5),
            max_relative = 1e-15
        );
        assert_eq!(to_f64(&from_f64(0.1).unwrap()), 0.1);
    }
}
