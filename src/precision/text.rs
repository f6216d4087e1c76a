//! A rounded number's text without float formatting: the text `round_to(resolution, value)`
//! has in its shortest form, its digits found by integer arithmetic where they are sure (the
//! traces' hundreds of thousands of numbers), else by that formatting.

use super::digits::{Text, scaled_digits};
use super::{MAX_SIGNIFICANT, MIN_SIGNIFICANT, RESIDUE, Resolution, decimal, round_to};

/// `value` rounded to `resolution` in its shortest form: the text of
/// `round_to(resolution, value).to_string()`, written through integer formatting where the
/// digits are sure (see `digits`), else by that formatting.
pub fn rounded_text(resolution: Resolution, value: f64) -> Number {
    match fast_rounded_text(resolution, value) {
        Some(text) => Number(Written::Digits(text)),
        None => Number(Written::Formatted(round_to(resolution, value).to_string())),
    }
}

/// A number's text, as [`rounded_text`] writes it.
pub struct Number(Written);

enum Written {
    /// On the stack, by integer formatting.
    Digits(Text),
    /// By Rust's float formatting.
    Formatted(String),
}

impl Number {
    pub fn as_str(&self) -> &str {
        match &self.0 {
            Written::Digits(text) => text.as_str(),
            Written::Formatted(text) => text,
        }
    }
}

impl std::fmt::Display for Number {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// [`rounded_text`] where the digits are sure: the leading exponent without a `log10`
/// ([`decimal::sure_exponent`], the exponent `significant_digits` finds), the digits as
/// [`decimal::to_significant`]'s arithmetic finds them (the f64 nearest them is the rounded
/// number, and its shortest form is those digits: at most 13 of them, which an f64 tells apart).
fn fast_rounded_text(resolution: Resolution, value: f64) -> Option<Text> {
    if !value.is_finite() || value == 0.0 {
        return None;
    }
    let magnitude = value.abs();
    let exponent = decimal::sure_exponent(magnitude)?;
    let significant = match resolution {
        Resolution::Decimals(d) if magnitude < RESIDUE * 10f64.powi(-d) => return None,
        Resolution::Decimals(d) => (exponent + 1 + d).max(MIN_SIGNIFICANT),
        Resolution::Significant(n) => n,
    }
    .clamp(1, MAX_SIGNIFICANT);
    let decimals = usize::try_from(significant - 1 - exponent).ok()?;
    let m = scaled_digits(value, decimals)?;
    Some(Text::shortest(value < 0.0, m, decimals))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::precision::DEFAULT;

    #[test]
    fn the_fast_text_is_the_rounded_numbers_to_the_byte() {
        let mut state: u64 = 0x2545_f491_4f6c_dd1d;
        let resolutions = [
            Resolution::Decimals(1),
            Resolution::Decimals(3),
            Resolution::Decimals(6),
            Resolution::Significant(3),
            DEFAULT,
            Resolution::Significant(9),
        ];
        let mut fast = 0;
        for _ in 0..200_000 {
            state = super::super::lcg_next(state);
            let mantissa = (state >> 11) as f64 / (1u64 << 53) as f64;
            let exponent = ((state >> 3) % 30) as i32 - 15;
            let sign = if state & 1 == 0 { 1.0 } else { -1.0 };
            let value = sign * (1.0 + 9.0 * mantissa) * 10f64.powi(exponent);
            for r in resolutions {
                fast += usize::from(fast_rounded_text(r, value).is_some());
                assert_eq!(
                    rounded_text(r, value).as_str(),
                    round_to(r, value).to_string(),
                    "{value:e} at {r:?}"
                );
            }
        }
        // all but the near ties, the large at 9 digits and the small whose digits need more
        // than 15 decimals: 681 084 of 1 200 000
        assert!(fast > 600_000, "{fast} of 1 200 000");
        for v in [0.0, -0.0, f64::NAN, 1e-13, 999.99996, 1e300] {
            assert_eq!(
                rounded_text(Resolution::Decimals(3), v).as_str(),
                round_to(Resolution::Decimals(3), v).to_string()
            );
        }
    }
}
