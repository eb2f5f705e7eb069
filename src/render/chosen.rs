//! What a renderer makes of a scene before anything is created: the error budget's choice
//! (kept, [`Renderer::choose`]), the meshes as the choice draws them, and the plan read from
//! them; and the checks a scene passes before it is prepared.

use std::collections::HashMap;
use std::sync::Arc;

use super::memory_estimate::MeshKey;
use super::{accuracy, Plan, Renderer};
use crate::error::{Error, Result};
use crate::memory::MemoryEstimate;
use crate::mesh::Mesh;
use crate::scene::Scene;

impl Renderer {
    /// The error budget's choice for `scene` from `views`, for `frames` frames
    /// ([`accuracy::Choice::new`]), kept: one made before that holds for the same scene and
    /// views is not made again. None where the scene has no `error_budget`; a prediction that
    /// fails is `Error::Prediction`.
    pub fn choose(&self, scene: &Scene, views: accuracy::Views, frames: Option<u64>) -> Result<Option<accuracy::Choice>> {
        self.choices.choose(scene, views, frames)
    }

    /// What rendering `scene` would use and leave out: under a budget it names, chosen for its
    /// camera and as many frames as wanted ([`accuracy::Choice::for_scene`]). A scene that does
    /// not validate, or whose meshes would not fit the memory budget, is refused as
    /// [`Renderer::prepare`] refuses it, before any mesh is built.
    pub fn plan(&self, scene: &Scene) -> Result<Plan> {
        self.plan_chosen(scene, self.named(scene)?)
    }

    /// The choice of the budget `scene` names, for its camera and as many frames as wanted;
    /// None for the format's default, which the command line and the window apply (they
    /// choose with [`Renderer::choose`]): a library draws what the scene says unless it names
    /// a budget or the caller chooses.
    pub(super) fn named(&self, scene: &Scene) -> Result<Option<accuracy::Choice>> {
        if scene.output.is_default_budget() {
            return Ok(None);
        }
        self.choose(scene, accuracy::Views::Camera, None)
    }

    /// What rendering `scene` as `choice` chose (None: as it is) would use and leave out;
    /// refused as [`Renderer::plan`] refuses.
    pub fn plan_chosen(&self, scene: &Scene, choice: Option<accuracy::Choice>) -> Result<Plan> {
        let (drawn, choice) = self.checked(scene, choice)?;
        let (meshes, plan) = self.meshes_and_plan(&drawn, choice.as_ref());
        Ok(plan.with_budget(choice, &meshes))
    }

    /// `scene` as `choice` draws it, checked: it validates, the choice holds for it, and its
    /// meshes fit the memory budget.
    fn checked<'a>(&self, scene: &'a Scene, choice: Option<accuracy::Choice>) -> Result<(std::borrow::Cow<'a, Scene>, Option<accuracy::Choice>)> {
        scene.validate()?;
        if let Some(choice) = choice.as_ref().filter(|c| !c.holds_for(scene)) {
            return Err(Error::Changed { what: format!("the error budget's choice was made for {}, not for this scene and camera: choose again", choice.views.said()) });
        }
        let drawn = accuracy::Choice::drawn(choice.as_ref(), scene);
        MemoryEstimate::check_drawn(&drawn, self.memory_budget, |i| choice.as_ref().and_then(|c| c.objects.get(i)).is_some_and(|o| o.own_mesh()))?;
        Ok((drawn, choice))
    }

    /// The scene's meshes, and the plan made from them for this device.
    /// Objects with the same built-in mesh at the same segments (or the same model mesh) share
    /// one; one an error budget mixes by region (`choice`) has its own, its triangles ordered
    /// by region.
    fn meshes_and_plan(&self, scene: &Scene, choice: Option<&accuracy::Choice>) -> (Vec<Arc<Mesh>>, Plan) {
        let mut built: HashMap<MeshKey, Arc<Mesh>> = HashMap::new();
        let meshes: Vec<Arc<Mesh>> = scene
            .objects
            .iter()
            .enumerate()
            .map(|(i, o)| {
                let shared = Arc::clone(built.entry(MeshKey::of(o)).or_insert_with(|| o.mesh()));
                match choice.and_then(|c| c.objects.get(i)) {
                    Some(chosen) => chosen.mesh(&shared),
                    None => shared,
                }
            })
            .collect();
        let plan = Plan::new(scene, &meshes, self.device.framebuffer_sample_counts(), self.uber);
        (meshes, plan)
    }

    /// What `prepare` and `prepare_for` start from: the scene validated, as its error budget's
    /// `choice` draws it (None: as it is), within the memory budget, its meshes and plan, and
    /// the plan's shading one this device can do. A choice made for another scene or view is
    /// refused (`Error::Changed`).
    pub(super) fn checked_plan<'a>(&self, scene: &'a Scene, choice: Option<accuracy::Choice>) -> Result<(std::borrow::Cow<'a, Scene>, Vec<Arc<Mesh>>, Plan)> {
        let (drawn, choice) = self.checked(scene, choice)?;
        let (meshes, plan) = self.meshes_and_plan(&drawn, choice.as_ref());
        let plan = plan.with_budget(choice, &meshes);
        if plan.any_flat() && !self.device.has_geometry_shader() {
            return Err(Error::Unsupported {
                device: self.device_description(),
                what: "flat shading needs geometry shaders (the geometryShader feature)".into(),
            });
        }
        Ok((drawn, meshes, plan))
    }
}
