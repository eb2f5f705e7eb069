//! The fewest segments that meet a budget. An interpolation's error over a smooth piece falls as
//! a known power of the segments (their square for Phong and Gouraud interpolation and for the
//! outline's sagitta, their first power for flat shading; docs/accuracy.md), so the error at one
//! count predicts the count that meets the budget. Each prediction is evaluated, and the search
//! ends where a count meets the budget and the one below it does not: two to four evaluations,
//! where a bisection of the counts takes seven.

/// Predictions from one evaluation to the next before the search bisects instead (where the
/// error does not fall as its power says: a feature narrower than the cells).
const PREDICTIONS: usize = 4;

/// The first of `counts` (ascending) whose `error(n, enough)` is within `budget`, where what
/// meets the budget at some count meets it at every count above; None where the last does not.
/// The search starts at `start`, and predicts with the error above `floor` falling as the
/// segments to the power `order`, or as the last two evaluations say it falls (a kink in the
/// lighting makes interpolating it first order there). `error` may stop counting once it
/// passes `enough`.
pub(super) fn fewest(counts: &[u32], start: u32, order: f64, floor: f64, budget: f64, error: impl Fn(u32, f64) -> f64) -> Option<u32> {
    let last = counts.len().checked_sub(1)?;
    let index = |n: f64| counts.iter().position(|&c| c as f64 >= n).unwrap_or(last);
    // The highest count known to fail, and the lowest known to meet.
    let (mut fail, mut meet): (Option<usize>, Option<usize>) = (None, None);
    // The counts evaluated whole, and their errors above the floor.
    let mut whole: Vec<(f64, f64)> = Vec::new();
    let mut k = index(start as f64);
    for round in 0.. {
        // Just below a count that meets, only whether this one meets matters.
        let boundary = meet == Some(k + 1);
        let e = error(counts[k], if boundary { budget } else { f64::INFINITY });
        if e <= budget {
            meet = Some(k);
        } else {
            fail = Some(k);
        }
        if !boundary || e <= budget {
            whole.push((counts[k] as f64, e - floor));
        }
        match (fail, meet) {
            (_, Some(0)) => return Some(counts[0]),
            (Some(f), Some(m)) if f + 1 == m => return Some(counts[m]),
            (Some(f), None) if f == last => return None,
            _ => {}
        }
        let (lo, hi) = (fail.map_or(0, |f| f + 1), meet.map_or(last, |m| m - 1));
        let power = match whole.as_slice() {
            [.., (n1, e1), (n2, e2)] if *e1 > 0.0 && *e2 > 0.0 && n1 != n2 && e1 != e2 => ((e1 / e2).ln() / (n2 / n1).ln()).clamp(0.5, 4.0),
            _ => order,
        };
        k = match whole.last() {
            Some(&(n, above)) if round < PREDICTIONS && budget > floor && above.is_finite() => {
                let target = if above > 0.0 { n * (above / (budget - floor)).powf(1.0 / power) } else { 0.0 };
                index(target).clamp(lo, hi)
            }
            _ => (lo + hi) / 2,
        };
    }
    None
}

/// The first of `counts` (ascending) that `meets`, by bisection (what meets it at some count
/// meets it at every count above); None where the last does not.
pub(super) fn bisected(counts: &[u32], meets: impl Fn(u32) -> bool) -> Option<u32> {
    let (mut lo, mut hi) = (0, counts.len().checked_sub(1)?);
    if !meets(counts[hi]) {
        return None;
    }
    while lo < hi {
        let mid = (lo + hi) / 2;
        if meets(counts[mid]) { hi = mid } else { lo = mid + 1 }
    }
    Some(counts[lo])
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    /// The power law finds what a bisection finds, in fewer evaluations, also where the error
    /// does not follow it.
    #[test]
    fn the_fewest_count_is_the_bisections() {
        let counts: Vec<u32> = (2..400).map(|n| 2 * n).collect();
        let errors: [&dyn Fn(f64) -> f64; 4] = [
            &|n: f64| 0.08 + 5000.0 / (n * n),
            &|n: f64| 0.08 + 9000.0 / n.powf(1.5),
            &|n: f64| if n < 300.0 { 40.0 } else { 0.3 },
            &|n: f64| 0.08 + 300.0 / n,
        ];
        for (which, error) in errors.iter().enumerate() {
            for budget in [0.5, 2.0, 8.0, 50.0] {
                let evaluations = Cell::new(0);
                let found = fewest(&counts, 64, 2.0, 0.08, budget, |n, _| {
                    evaluations.set(evaluations.get() + 1);
                    error(n as f64)
                });
                assert_eq!(found, bisected(&counts, |n| error(n as f64) <= budget), "error {which} at {budget}");
                assert!(evaluations.get() <= 12, "error {which} at {budget}: {} evaluations", evaluations.get());
            }
        }
        // Within the budget nowhere.
        assert_eq!(fewest(&counts, 64, 2.0, 0.08, 0.01, |n, _| 0.08 + 1.0 / n as f64), None);
    }
}
