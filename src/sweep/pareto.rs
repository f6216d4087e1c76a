//! The Pareto front of a stream of points: only the points no other point seen so far
//! dominates are kept, so memory follows the front, not the number of points.

use super::plan::Goal;

/// Whether `a` is at least as good as `b` in every objective and better in one.
pub fn dominates(goals: &[Goal], a: &[f64], b: &[f64]) -> bool {
    let mut better = false;
    for ((goal, &x), &y) in goals.iter().zip(a).zip(b) {
        let (x, y) = match goal {
            Goal::Minimise => (x, y),
            Goal::Maximise => (-x, -y),
        };
        if x > y {
            return false;
        }
        better |= x < y;
    }
    better
}

/// The non-dominated points offered so far, each with its item. Points with equal objectives
/// are all kept.
#[derive(Debug, Clone)]
pub struct Front<T> {
    goals: Vec<Goal>,
    members: Vec<(Vec<f64>, T)>,
}

impl<T> Front<T> {
    pub fn new(goals: Vec<Goal>) -> Self {
        Self {
            goals,
            members: Vec::new(),
        }
    }

    /// Adds a point unless a member dominates it, and drops the members it dominates.
    pub fn offer(&mut self, values: Vec<f64>, item: T) {
        if self
            .members
            .iter()
            .any(|(m, _)| dominates(&self.goals, m, &values))
        {
            return;
        }
        self.members
            .retain(|(m, _)| !dominates(&self.goals, &values, m));
        self.members.push((values, item));
    }

    pub fn into_members(self) -> Vec<(Vec<f64>, T)> {
        self.members
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_exactly_the_non_dominated_points() {
        // (CO2, mass), both minimised: (3, 3) is dominated by (2, 2); (5, 1) and (1, 5) and
        // (2, 2) trade off; (2, 2) twice is kept twice.
        let mut f = Front::new(vec![Goal::Minimise, Goal::Minimise]);
        for (k, p) in [
            [3.0, 3.0],
            [5.0, 1.0],
            [2.0, 2.0],
            [1.0, 5.0],
            [2.0, 2.0],
            [6.0, 1.0],
        ]
        .iter()
        .enumerate()
        {
            f.offer(p.to_vec(), k);
        }
        let mut kept: Vec<usize> = f.into_members().into_iter().map(|(_, k)| k).collect();
        kept.sort();
        assert_eq!(kept, vec![1, 2, 3, 4]);
    }

    #[test]
    fn a_maximised_objective_turns_the_order() {
        // fuel saving maximised, mass minimised: (0.2, 10) beats (0.1, 10)
        let g = [Goal::Maximise, Goal::Minimise];
        assert!(dominates(&g, &[0.2, 10.0], &[0.1, 10.0]));
        assert!(!dominates(&g, &[0.1, 10.0], &[0.2, 10.0]));
        assert!(!dominates(&g, &[0.2, 10.0], &[0.2, 10.0]));
    }
}
