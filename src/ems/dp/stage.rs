//! The DP's view of one step: its candidate tables (free, running, held engine) and the
//! choice of the candidate of least fuel plus cost-to-go from one node.

use super::candidates::{Candidate, StepCandidates};
use super::columns::Columns;
use super::cost_to_go::CostToGo;
use super::engine_states::EngineStates;
use crate::powertrain::battery::AtOcv;

/// The backward pass's view of one step.
pub(super) struct Stage<'a> {
    pub(super) candidates: &'a StepCandidates,
    /// Where starts matter: the candidates of a running engine, and of one held on (where a
    /// state holds it in this step).
    pub(super) running: Option<&'a StepCandidates>,
    pub(super) held: Option<&'a StepCandidates>,
    /// Where starts do not matter, the candidates as columns.
    pub(super) columns: Option<&'a Columns>,
    pub(super) duration_s: f64,
    pub(super) bounds: (f64, f64),
}

impl Stage<'_> {
    /// The candidates from engine state `state` at step `k`.
    pub(super) fn table(&self, states: &EngineStates, k: usize, state: usize) -> &StepCandidates {
        match (self.held, self.running) {
            (Some(held), _) if states.held(k, state) => held,
            (_, Some(running)) if state != EngineStates::REST => running,
            _ => self.candidates,
        }
    }

    /// The candidate of least fuel (a start's among it) plus cost-to-go from `soc` in engine
    /// state `state`, with that cost: the primary candidates, or the fallbacks where none of
    /// those is allowed. `next` is what the successor costs at an engine state and a SoC.
    #[inline]
    pub(super) fn best(
        &self,
        table: &StepCandidates,
        states: &EngineStates,
        state: usize,
        (soc, pack): (f64, &AtOcv),
        next: &impl CostToGo,
    ) -> Option<(f64, usize)> {
        // The engine's state resolved once, not once a candidate: without starts the
        // candidate's cost is its fuel and the cost-to-go, as if there were no engine state.
        let at = At {
            soc,
            pack,
            states,
            state,
        };
        if states.matter() {
            self.tier::<true>(table.primary(), 0, at, next)
                .or_else(|| self.tier::<true>(table.fallbacks(), table.primary, at, next))
        } else {
            self.tier::<false>(table.primary(), 0, at, next)
                .or_else(|| self.tier::<false>(table.fallbacks(), table.primary, at, next))
        }
    }

    /// The candidate of `cands` (numbered from `offset`) of least fuel plus cost-to-go from
    /// `at`, with that cost; `MATTER`: whether starts matter (`states.matter()`).
    #[inline(always)]
    fn tier<const MATTER: bool>(
        &self,
        cands: &[Candidate],
        offset: usize,
        at: At,
        next: &impl CostToGo,
    ) -> Option<(f64, usize)> {
        let At {
            soc,
            pack,
            states,
            state,
        } = at;
        let mut best: Option<(f64, usize)> = None;
        for (k, c) in cands.iter().enumerate() {
            let Some(soc_next) = c.next_soc(pack, soc, self.duration_s, self.bounds) else {
                continue;
            };
            let cost = if MATTER {
                c.fuel_g
                    + states.start_fuel_g(state, c)
                    + next.cost_g(states.next(state, c), soc_next)
            } else {
                c.fuel_g + next.cost_g(EngineStates::REST, soc_next)
            };
            if cost.is_finite() && best.is_none_or(|(b, _)| cost < b) {
                best = Some((cost, offset + k));
            }
        }
        best
    }
}

/// A node: its SoC, the pack at its open-circuit voltage, and its engine state.
#[derive(Clone, Copy)]
struct At<'a> {
    soc: f64,
    pack: &'a AtOcv,
    states: &'a EngineStates,
    state: usize,
}
