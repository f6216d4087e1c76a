//! The root finder behind the charge-sustaining tuner ([`super::charge_sustaining::tune_s`]):
//! the `s` at which a run's battery energy change is zero, within the balance allowance.
//!
//! Under the adaptive policy (`control::adaptive`) the change is a continuous, rising
//! function of `s0` (the SoC feedback holds the mean `s` at the sustaining one, and `s0` only
//! shifts the SoC the run ends at), so a secant step from a first guess usually lands inside the
//! allowance in two or three runs. The search keeps a bracket once it has one and then steps by
//! regula falsi with the Illinois correction, which keeps the secant's speed and the bisection's
//! guarantee; before that it walks geometrically towards the sign change, within
//! `[s_min, s_max]`.

/// A run of the search: its `s`, battery energy change (Wh), whether that change is inside the
/// allowance, and what the caller keeps of it.
#[derive(Debug, Clone)]
pub struct Probe<T> {
    pub s: f64,
    pub change_wh: f64,
    pub balanced: bool,
    pub run: T,
}

/// The search's outcome.
#[derive(Debug, Clone)]
pub enum Found<T> {
    /// A balanced run.
    Balanced(Probe<T>),
    /// The change keeps one sign over the whole range: the runs at its ends.
    NotBracketed { at_min: Probe<T>, at_max: Probe<T> },
    /// The bracket shrank to nothing without a balanced run: the closest one.
    NotBalanced(Probe<T>),
}

/// The bracket is given up when it is this narrow, relative to `s`.
const RELATIVE_WIDTH: f64 = 1e-4;

/// The most runs one search may take.
const MAX_RUNS: usize = 40;

/// Factor of each geometric step while no bracket is known.
const WALK_FACTOR: f64 = 2.0;

/// Finds a balanced `s` in `[s_min, s_max]` for `eval`, starting from `s_guess` (clamped into
/// the range). `eval` returns the probe of one run.
pub fn find_balance<T, E>(
    mut eval: impl FnMut(f64) -> Result<Probe<T>, E>,
    s_min: f64,
    s_max: f64,
    s_guess: f64,
) -> Result<(Found<T>, usize), E> {
    let runs = std::cell::Cell::new(0);
    let mut probe = |s: f64| {
        runs.set(runs.get() + 1);
        eval(s.clamp(s_min, s_max))
    };
    let mut a = probe(s_guess)?;
    if a.balanced {
        return Ok((Found::Balanced(a), runs.get()));
    }
    // A second point a tenth away, towards the sign change (the change rises with s).
    let towards = |p: &Probe<T>| if p.change_wh < 0.0 { 1.0 } else { -1.0 };
    let mut b = probe(a.s * 1.1f64.powf(towards(&a)))?;
    // Walk (secant while it points the right way, else geometric) until the signs differ.
    while b.change_wh.signum() == a.change_wh.signum() && !b.balanced {
        let at_end = (towards(&b) > 0.0 && b.s >= s_max) || (towards(&b) < 0.0 && b.s <= s_min);
        if at_end || runs.get() >= MAX_RUNS {
            let other = probe(if towards(&b) > 0.0 { s_min } else { s_max })?;
            let (at_min, at_max) = if b.s >= s_max { (other, b) } else { (b, other) };
            return Ok((Found::NotBracketed { at_min, at_max }, runs.get()));
        }
        let secant = b.s - b.change_wh * (b.s - a.s) / (b.change_wh - a.change_wh);
        let walk = b.s * WALK_FACTOR.powf(towards(&b));
        let next = if secant.is_finite() && (secant - b.s) * towards(&b) > 0.0 {
            // Never a step shorter than the last, never one past the geometric walk.
            let min_step = (b.s - a.s).abs();
            let step = (secant - b.s).abs().max(min_step).min((walk - b.s).abs());
            b.s + step * towards(&b)
        } else {
            walk
        };
        let c = probe(next)?;
        a = b;
        b = c;
    }
    if b.balanced {
        return Ok((Found::Balanced(b), runs.get()));
    }
    // Illinois regula falsi on the bracket [lo, hi], change(lo) < 0 <= change(hi).
    let (mut lo, mut hi) = if a.change_wh < 0.0 { (a, b) } else { (b, a) };
    let (mut f_lo, mut f_hi) = (lo.change_wh, hi.change_wh);
    let mut last_side = 0i8;
    while (hi.s - lo.s).abs() > RELATIVE_WIDTH * hi.s.max(lo.s) && runs.get() < MAX_RUNS {
        let s = hi.s - f_hi * (hi.s - lo.s) / (f_hi - f_lo);
        let s = if s.is_finite() && s > lo.s.min(hi.s) && s < lo.s.max(hi.s) {
            s
        } else {
            0.5 * (lo.s + hi.s)
        };
        let c = probe(s)?;
        if c.balanced {
            return Ok((Found::Balanced(c), runs.get()));
        }
        if c.change_wh < 0.0 {
            f_lo = c.change_wh;
            lo = c;
            if last_side == -1 {
                f_hi *= 0.5;
            }
            last_side = -1;
        } else {
            f_hi = c.change_wh;
            hi = c;
            if last_side == 1 {
                f_lo *= 0.5;
            }
            last_side = 1;
        }
    }
    let closest = if lo.change_wh.abs() < hi.change_wh.abs() {
        lo
    } else {
        hi
    };
    Ok((Found::NotBalanced(closest), runs.get()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A probe of `f` with an allowance of `tol`.
    fn of(f: impl Fn(f64) -> f64, tol: f64) -> impl FnMut(f64) -> Result<Probe<()>, ()> {
        move |s| {
            let change_wh = f(s);
            Ok(Probe {
                s,
                change_wh,
                balanced: change_wh.abs() <= tol,
                run: (),
            })
        }
    }

    #[test]
    fn a_straight_line_balances_in_three_runs() {
        // The root of 100 (s - 1.7) is 1.7: a guess, its neighbour, and the secant's exact root.
        let (found, runs) = find_balance(of(|s| 100.0 * (s - 1.7), 1e-6), 0.5, 8.0, 2.5).unwrap();
        match found {
            Found::Balanced(p) => assert!((p.s - 1.7).abs() < 1e-8, "{}", p.s),
            other => panic!("{other:?}"),
        }
        assert_eq!(runs, 3);
    }

    #[test]
    fn a_step_function_ends_not_balanced_at_the_step() {
        let (found, _) = find_balance(
            of(|s| if s < 1.3 { -50.0 } else { 40.0 }, 1.0),
            0.5,
            8.0,
            4.0,
        )
        .unwrap();
        match found {
            Found::NotBalanced(p) => assert!((p.s - 1.3).abs() < 1e-3, "{}", p.s),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn one_sign_over_the_range_is_not_bracketed() {
        let (found, _) = find_balance(of(|s| -10.0 - s, 1.0), 0.5, 8.0, 1.0).unwrap();
        match found {
            Found::NotBracketed { at_min, at_max } => {
                assert_eq!((at_min.s, at_max.s), (0.5, 8.0));
                assert_eq!(at_max.change_wh, -18.0);
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_curved_rising_function_is_found_from_either_side() {
        // change = exp(s) - 5, root ln 5 = 1.6094.
        for guess in [0.6, 7.0] {
            let (found, _) =
                find_balance(of(|s: f64| s.exp() - 5.0, 1e-3), 0.5, 8.0, guess).unwrap();
            match found {
                Found::Balanced(p) => assert!((p.s - 5f64.ln()).abs() < 1e-3, "{}", p.s),
                other => panic!("{other:?}"),
            }
        }
    }
}
