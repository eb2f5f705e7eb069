//! The predicted errors at a surface's interior samples for one interpolation and segment
//! count: the largest (stopping once it passes what is enough), and each sample's, kept for the
//! counts evaluated whole and skipped where what was kept bounds it far below the budget.

use std::sync::Arc;

use super::super::par;
use super::{Sample, Sampled, F32_FLOOR};
use crate::scene::Interpolation;

impl Sampled {
    /// The largest predicted error of an interior pixel, steps, at `interpolation` and
    /// `segments`; it stops counting past `enough`.
    pub(in super::super) fn interior(&self, interpolation: Interpolation, segments: u32, enough: f64) -> f64 {
        if enough == f64::INFINITY || self.known(interpolation, segments).is_some() {
            return self.errors_at(interpolation, segments).iter().copied().fold(0.0, f64::max);
        }
        let (du, dv) = self.cell(segments);
        let bounds = self.carried(interpolation, segments);
        let interior: Vec<&Sample> = self.interior_samples().collect();
        // What a carried bound keeps lies below the budget: only the others can pass `enough`.
        let bounded = bounds.iter().flatten().copied().fold(0.0, f64::max);
        let rest: Vec<&Sample> = interior.iter().zip(&bounds).filter(|(_, b)| b.is_none()).map(|(s, _)| *s).collect();
        par::max(&rest, enough, |sample| self.at(sample, interpolation, du, dv)).max(bounded)
    }

    /// The largest predicted error of every `stride`-th interior sample at `interpolation` and
    /// `segments`: an estimate, below the largest of them all.
    pub(in super::super) fn interior_estimate(&self, interpolation: Interpolation, segments: u32, stride: usize) -> f64 {
        let (du, dv) = self.cell(segments);
        let some: Vec<&Sample> = self.interior_samples().step_by(stride.max(1)).collect();
        par::max(&some, f64::INFINITY, |sample| self.at(sample, interpolation, du, dv))
    }

    /// The predicted error at each interior sample, in order, at `interpolation` and
    /// `segments` (evaluated once). Where this interpolation was evaluated at other segments
    /// already, a sample whose error there, carried here as it would fall at first order (or
    /// grow at second), stays below [`Sampled::skip_below`] is not evaluated again, and keeps
    /// that bound: the error of a smooth piece falls as the square of the cells, and no slower
    /// than their first power where the lighting has a kink, so the bound is above its error,
    /// and far below the budget.
    pub(in super::super) fn errors_at(&self, interpolation: Interpolation, segments: u32) -> Arc<Vec<f64>> {
        if let Some(known) = self.known(interpolation, segments) {
            return known;
        }
        let (du, dv) = self.cell(segments);
        let interior: Vec<&Sample> = self.interior_samples().collect();
        let bounds = self.carried(interpolation, segments);
        let indices: Vec<usize> = (0..interior.len()).collect();
        let errors = Arc::new(par::map(&indices, |&k| bounds[k].unwrap_or_else(|| self.at(interior[k], interpolation, du, dv))));
        let mut evaluated = self.evaluated.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        evaluated.push(((interpolation, segments), Arc::clone(&errors)));
        errors
    }

    /// Per interior sample, the bound carried from the nearest count evaluated whole where it
    /// stays below [`Sampled::skip_below`] (see [`Sampled::errors_at`]), else None.
    fn carried(&self, interpolation: Interpolation, segments: u32) -> Vec<Option<f64>> {
        let count = self.interior_samples().count();
        let reference = {
            let evaluated = self.evaluated.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
            evaluated.iter().filter(|((i, _), _)| *i == interpolation).min_by_key(|((_, n), _)| n.abs_diff(segments)).map(|((_, n), e)| (*n, Arc::clone(e)))
        };
        let Some((n, errors)) = reference else { return vec![None; count] };
        let r = n as f64 / segments as f64;
        errors.iter().map(|&e| Some(F32_FLOOR + (e - F32_FLOOR).max(0.0) * r.max(r * r)).filter(|&bound| bound <= self.skip_below)).collect()
    }

    fn known(&self, interpolation: Interpolation, segments: u32) -> Option<Arc<Vec<f64>>> {
        let evaluated = self.evaluated.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        evaluated.iter().find(|(key, _)| *key == (interpolation, segments)).map(|(_, e)| Arc::clone(e))
    }
}
