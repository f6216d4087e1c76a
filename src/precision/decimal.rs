//! A float rounded to a number of significant decimal digits: the f64 nearest the decimal that
//! Rust's `{:.*e}` formatting writes (the exact binary value rounded half to even).
//!
//! Formatting and parsing back is exact but slow (a few hundred ns a number, and a trace has
//! hundreds of thousands). Most numbers take the arithmetic path: with `y = |x| 10^d`, `d` the
//! decimals the digits leave, the decimal's digits are `round(y)` whenever the product's
//! rounding cannot have moved `y` across a half (`y` below 2^40, where an ulp is 2^-12, and its
//! fraction more than 0.001 from 0.5), and `round(y) / 10^d` is then the f64 nearest that
//! decimal, as IEEE division of two exact numbers is correctly rounded. Every other number
//! (near a tie, near a power of ten, very large or very small) is formatted and parsed.

/// Powers of ten that an f64 holds exactly.
pub(super) const EXACT_POWERS_OF_TEN: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// Powers of ten from 1e-20 to 1e20, for [`sure_exponent`] (the negative ones to the nearest
/// f64, which is well inside its margin).
const POWERS_OF_TEN: [f64; 41] = [
    1e-20, 1e-19, 1e-18, 1e-17, 1e-16, 1e-15, 1e-14, 1e-13, 1e-12, 1e-11, 1e-10, 1e-9, 1e-8, 1e-7,
    1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1, 1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10,
    1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20,
];
/// How near a power of ten a magnitude may come before its leading exponent is left to
/// `log10`: relative, as [`by_arithmetic`] keeps it.
const POWER_MARGIN: f64 = 1e-12;

fn power_of_ten(exponent: i32) -> Option<f64> {
    POWERS_OF_TEN
        .get(usize::try_from(exponent + 20).ok()?)
        .copied()
}

/// The decimal exponent of the leading digit of `magnitude` (positive, normal) without a
/// `log10`, where it is sure: `magnitude` from 1e-20 up to 1e20 and more than a relative 1e-12
/// from a power of ten. There `magnitude.log10().floor()` is the same (`log10` is within an ulp,
/// 4e-15 at these exponents, and the margin keeps the logarithm 4e-13 from a whole number).
pub fn sure_exponent(magnitude: f64) -> Option<i32> {
    let binary = ((magnitude.to_bits() >> 52) & 0x7ff) as i32 - 1023;
    // floor(binary log10(2)), give or take one, then found in the table
    let mut exponent = (binary * 1233) >> 12;
    while magnitude >= power_of_ten(exponent + 1)? {
        exponent += 1;
    }
    while magnitude < power_of_ten(exponent)? {
        exponent -= 1;
    }
    let power = power_of_ten(exponent)?;
    let sure =
        magnitude > power * (1.0 + POWER_MARGIN) && magnitude < 10.0 * power * (1.0 - POWER_MARGIN);
    sure.then_some(exponent)
}

/// `value` (finite, not zero) rounded to `significant` digits (1..=17), as the nearest f64.
pub fn to_significant(value: f64, significant: i32) -> f64 {
    by_arithmetic(value, significant).unwrap_or_else(|| by_formatting(value, significant))
}

/// The exact way: written with `significant` digits and read back.
fn by_formatting(value: f64, significant: i32) -> f64 {
    let text = format!("{:.*e}", (significant - 1) as usize, value);
    text.parse().expect("a formatted float parses")
}

/// The fast way, or `None` where it could differ from [`by_formatting`].
fn by_arithmetic(value: f64, significant: i32) -> Option<f64> {
    let magnitude = value.abs();
    // The leading digit's exponent must be sure: well inside [10^e, 10^(e+1)).
    let exponent = match sure_exponent(magnitude) {
        Some(exponent) => exponent,
        None => {
            let exponent = magnitude.log10().floor() as i32;
            let power = 10f64.powi(exponent);
            if !(magnitude > power * (1.0 + 1e-12) && magnitude < 10.0 * power * (1.0 - 1e-12)) {
                return None;
            }
            exponent
        }
    };
    let decimals = usize::try_from(significant - 1 - exponent).ok()?;
    let scale = *EXACT_POWERS_OF_TEN.get(decimals)?;
    let scaled = magnitude * scale;
    if scaled >= 2f64.powi(40) || (scaled.fract() - 0.5).abs() <= 1e-3 {
        return None;
    }
    Some((scaled.round() / scale).copysign(value))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic spread of magnitudes, signs and digits (a 64-bit LCG).
    fn samples() -> impl Iterator<Item = f64> {
        let mut state: u64 = 0x2545_f491_4f6c_dd1d;
        std::iter::repeat_with(move || {
            state = super::super::lcg_next(state);
            let mantissa = (state >> 11) as f64 / (1u64 << 53) as f64;
            let exponent = ((state >> 3) % 40) as i32 - 20;
            let sign = if state & 1 == 0 { 1.0 } else { -1.0 };
            sign * (1.0 + 9.0 * mantissa) * 10f64.powi(exponent)
        })
    }

    #[test]
    fn arithmetic_agrees_with_formatting_to_the_bit() {
        let mut fast = 0;
        for value in samples().take(200_000) {
            for significant in [3, 4, 6, 9, 12, 15] {
                let exact = by_formatting(value, significant);
                if let Some(quick) = by_arithmetic(value, significant) {
                    fast += 1;
                    assert_eq!(
                        quick.to_bits(),
                        exact.to_bits(),
                        "{value:e} to {significant}"
                    );
                }
                assert_eq!(
                    to_significant(value, significant).to_bits(),
                    exact.to_bits()
                );
            }
        }
        // the arithmetic path is taken for most of these (all but the very small magnitudes,
        // the 12 and 15 digits of large ones, and the near ties): 573 830 of 1 200 000
        assert!(fast > 500_000, "{fast} of 1 200 000");
    }

    #[test]
    fn a_sure_exponent_is_the_logarithms() {
        let mut sure = 0;
        for value in samples().take(200_000) {
            if let Some(e) = sure_exponent(value.abs()) {
                sure += 1;
                assert_eq!(e, value.abs().log10().floor() as i32, "{value:e}");
            }
        }
        // all but the magnitudes outside 1e-20..1e20 (a quarter of these)
        assert!(sure > 140_000, "{sure} of 200 000");
        assert_eq!(sure_exponent(1000.0), None);
        assert_eq!(sure_exponent(999.999_999_999_99), None);
        assert_eq!(sure_exponent(0.00123), Some(-3));
        assert_eq!(sure_exponent(9.87e19), Some(19));
        assert_eq!(sure_exponent(9.87e20), None);
        assert_eq!(sure_exponent(1e22), None);
        assert_eq!(sure_exponent(f64::MIN_POSITIVE), None);
    }

    #[test]
    fn ties_powers_of_ten_and_carries_by_hand() {
        // 0.125 is exact in binary: a true tie, rounded half to even by the formatting
        assert_eq!(to_significant(0.125, 2), 0.12);
        assert_eq!(to_significant(0.375, 2), 0.38);
        // 2.675 is 2.67499999... in binary
        assert_eq!(to_significant(2.675, 3), 2.67);
        assert_eq!(to_significant(999.9996, 6), 1000.0);
        assert_eq!(to_significant(1000.0, 3), 1000.0);
        assert_eq!(to_significant(-0.001234567, 3), -0.00123);
        assert_eq!(to_significant(4.569999999999947, 3), 4.57);
    }
}
