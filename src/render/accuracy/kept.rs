//! Choices kept for the scenes and views they hold for: a scene chosen again (the window back
//! at a distance it was at, `watch` drawing again after a save that changed nothing a choice
//! reads, a batch of the same scene) is not predicted again.

use std::sync::Mutex;

use super::{Choice, Views};
use crate::error::Result;
use crate::scene::Scene;

/// The most choices kept; the oldest goes first.
const MOST_KEPT: usize = 16;

/// The choices a renderer has made.
#[derive(Default)]
pub struct Kept {
    choices: Mutex<Vec<Choice>>,
}

impl Kept {
    /// The choice for `scene` from `views` for `frames` (as [`Choice::new`]): one kept that
    /// holds for it, else made now and kept.
    pub fn choose(&self, scene: &Scene, views: Views, frames: Option<u64>) -> Result<Option<Choice>> {
        if scene.output.budget().is_none() {
            return Ok(None);
        }
        {
            let kept = self.choices.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
            if let Some(hit) = kept.iter().rev().find(|c| c.views == views && c.frames == frames && c.holds_for(scene)) {
                return Ok(Some(Choice { kept: true, ..hit.clone() }));
            }
        }
        let Some(choice) = Choice::new(scene, views, frames)? else { return Ok(None) };
        let mut kept = self.choices.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        if kept.len() == MOST_KEPT {
            kept.remove(0);
        }
        kept.push(choice.clone());
        Ok(Some(choice))
    }
}
