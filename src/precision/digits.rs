//! Decimal text through integer formatting: a number's digits as a whole number `m` and the
//! decimals it carries, `m / 10^decimals`, written without Rust's float formatting (the exact
//! path of `{:.2}` runs Grisu, then Dragon where Grisu cannot decide; the shortest path of
//! `{}` runs Grisu too), in a tenth of its time.
//!
//! The digits are `round(|x| 10^decimals)` computed in f64 whenever that product's rounding
//! cannot have moved it across a half: below 2^40 an ulp of it is at most 2^-13, so a fraction
//! more than 0.001 from 0.5 rounds the same way as the exact product would. Other numbers (near
//! a tie, very large, too many decimals) take Rust's formatting, so the text is always the
//! formatting's.

use std::fmt;

use super::decimal::EXACT_POWERS_OF_TEN;

/// The powers of ten up to 1e15 (f64 holds them exactly, as integers).
const POWERS: &[f64] = EXACT_POWERS_OF_TEN.split_at(16).0;
/// The largest product whose rounding the arithmetic decides (see the module doc).
const LIMIT: f64 = (1u64 << 40) as f64;
/// How near a half the fraction of a product may come before it is left to the formatting.
const TIE_MARGIN: f64 = 1e-3;

/// The whole number `round(|value| 10^decimals)`, or `None` where the arithmetic could round it
/// otherwise than the exact decimal expansion would.
pub(super) fn scaled_digits(value: f64, decimals: usize) -> Option<u64> {
    let scaled = value.abs() * POWERS.get(decimals)?;
    if !scaled.is_finite() || scaled >= LIMIT || (scaled.fract() - 0.5).abs() <= TIE_MARGIN {
        return None;
    }
    Some(scaled.round() as u64)
}

/// A number's text, built on the stack from its end: at most a sign, 20 digits, a point and 22
/// zeros, in `bytes[start..]`.
pub(super) struct Text {
    bytes: [u8; 48],
    start: usize,
}

/// The two digits of every number below 100, for writing digits in pairs.
const PAIRS: &[u8; 200] = b"0001020304050607080910111213141516171819\
2021222324252627282930313233343536373839\
4041424344454647484950515253545556575859\
6061626364656667686970717273747576777879\
8081828384858687888990919293949596979899";

impl Text {
    /// `-`, if `negative`, then `m / 10^decimals` with exactly `decimals` decimals (none and no
    /// point for 0): `m = 5, decimals = 3` gives `0.005`.
    pub(super) fn new(negative: bool, m: u64, decimals: usize) -> Self {
        let mut text = Self {
            bytes: [0; 48],
            start: 48,
        };
        // the decimals, zeros where `m` has fewer digits, then the point
        let mut rest = m;
        if decimals > 0 {
            let mut left = decimals;
            while left >= 2 {
                text.pair(rest % 100);
                rest /= 100;
                left -= 2;
            }
            if left == 1 {
                text.push(b'0' + (rest % 10) as u8);
                rest /= 10;
            }
            text.push(b'.');
        }
        // the whole part, at least one digit
        while rest >= 100 {
            text.pair(rest % 100);
            rest /= 100;
        }
        if rest >= 10 {
            text.pair(rest);
        } else {
            text.push(b'0' + rest as u8);
        }
        if negative {
            text.push(b'-');
        }
        text
    }

    /// Writes `byte` before the text.
    fn push(&mut self, byte: u8) {
        self.start -= 1;
        self.bytes[self.start] = byte;
    }

    /// Writes the two digits of `n` (below 100) before the text.
    fn pair(&mut self, n: u64) {
        let at = 2 * n as usize;
        self.start -= 2;
        self.bytes[self.start..self.start + 2].copy_from_slice(&PAIRS[at..at + 2]);
    }

    /// As [`Text::new`], with the trailing zeros of the decimals left out (and the point, when
    /// all of them are): a float's shortest form.
    pub(super) fn shortest(negative: bool, mut m: u64, mut decimals: usize) -> Self {
        while decimals > 0 && m.is_multiple_of(10) {
            m /= 10;
            decimals -= 1;
        }
        Self::new(negative, m, decimals)
    }

    pub(super) fn as_str(&self) -> &str {
        std::str::from_utf8(&self.bytes[self.start..]).expect("ASCII digits")
    }
}

impl fmt::Display for Text {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// `value` written with a fixed number of decimals: the text of `format!("{value:.N}")`
/// (`Fixed(0.125, 2)` is `0.12`, ties to even on the exact binary value, and `Fixed(-0.001, 2)`
/// is `-0.00`), mostly through integer formatting. Not finite: `NaN`, `inf`, `-inf`.
#[derive(Debug, Clone, Copy)]
pub struct Fixed(pub f64, pub usize);

impl fmt::Display for Fixed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let Fixed(value, decimals) = *self;
        match scaled_digits(value, decimals) {
            Some(m) => f.write_str(Text::new(value.is_sign_negative(), m, decimals).as_str()),
            None => write!(f, "{value:.decimals$}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn digits_and_the_point_by_hand() {
        assert_eq!(Text::new(false, 5, 3).as_str(), "0.005");
        assert_eq!(Text::new(true, 12345, 2).as_str(), "-123.45");
        assert_eq!(Text::new(false, 0, 2).as_str(), "0.00");
        assert_eq!(Text::new(true, 0, 0).as_str(), "-0");
        assert_eq!(
            Text::new(false, u64::MAX, 0).as_str(),
            "18446744073709551615"
        );
        assert_eq!(Text::shortest(false, 1_250_000, 6).as_str(), "1.25");
        assert_eq!(Text::shortest(false, 3_000, 3).as_str(), "3");
        assert_eq!(Text::shortest(true, 628, 7).as_str(), "-0.0000628");
    }

    #[test]
    fn the_digits_in_pairs_are_the_digits_one_by_one() {
        // the text built from `m`'s decimal string by hand, for odd and even counts of digits
        // and of decimals, fewer digits than decimals and more
        let by_hand = |negative: bool, m: u64, decimals: usize| {
            let digits = format!("{m:0>width$}", width = decimals + 1);
            let (whole, fraction) = digits.split_at(digits.len() - decimals);
            let sign = if negative { "-" } else { "" };
            match decimals {
                0 => format!("{sign}{whole}"),
                _ => format!("{sign}{whole}.{fraction}"),
            }
        };
        let mut m = 1u64;
        let mut values = vec![0, 9, 10, 99, 100, 101, 999, u64::MAX];
        while let Some(next) = m.checked_mul(7) {
            values.extend([m, m + 3, m * 10 % 1_000_003]);
            m = next;
        }
        for &m in &values {
            for decimals in 0..=22 {
                for negative in [false, true] {
                    let text = Text::new(negative, m, decimals);
                    assert_eq!(
                        text.as_str(),
                        by_hand(negative, m, decimals),
                        "{m} {decimals}"
                    );
                }
            }
        }
    }

    #[test]
    fn near_ties_and_large_products_are_left_to_the_formatting() {
        // 0.125 is exact: a true tie
        assert_eq!(scaled_digits(0.125, 2), None);
        assert_eq!(scaled_digits(0.125_000_4, 2), None);
        assert_eq!(scaled_digits(0.1251, 2), Some(13));
        assert_eq!(scaled_digits(0.127, 2), Some(13));
        assert_eq!(scaled_digits(2e10, 2), None);
        assert_eq!(scaled_digits(1.0, 16), None);
        assert_eq!(scaled_digits(f64::NAN, 2), None);
        assert_eq!(scaled_digits(f64::INFINITY, 0), None);
    }

    /// A deterministic spread of magnitudes, signs and digits (a 64-bit LCG), with the values a
    /// figure's pixels and colours take.
    fn samples() -> impl Iterator<Item = f64> {
        let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
        let special = [
            0.0,
            -0.0,
            0.005,
            0.015,
            0.125,
            -0.375,
            2.5,
            1e300,
            f64::NAN,
            f64::INFINITY,
        ];
        special.into_iter().chain(std::iter::repeat_with(move || {
            state = super::super::lcg_next(state);
            let mantissa = (state >> 11) as f64 / (1u64 << 53) as f64;
            let exponent = ((state >> 3) % 24) as i32 - 10;
            let sign = if state & 1 == 0 { 1.0 } else { -1.0 };
            let v = sign * mantissa * 10f64.powi(exponent);
            // every fourth on a grid of hundredths and halves of them: the ties of `{:.2}`
            if state & 6 == 0 {
                (v * 200.0).round() / 200.0
            } else {
                v
            }
        }))
    }

    #[test]
    fn fixed_is_the_formatting_to_the_byte() {
        for value in samples().take(300_000) {
            for decimals in [0, 1, 2, 3, 6] {
                assert_eq!(
                    Fixed(value, decimals).to_string(),
                    format!("{value:.decimals$}"),
                    "{value:e} to {decimals}"
                );
            }
        }
    }
}
