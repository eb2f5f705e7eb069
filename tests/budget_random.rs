//! Error budgets on scenes drawn at random: spheres, ellipsoids, tori and planes under one to
//! seven lights of every kind (point, directional, spots of both approaches, soft cones only:
//! a hard cone edge is said and placed per fragment), Phong and Blinn-Phong, shininess from 1
//! to 10^4, each rendered at 0.5, 2 and 8 steps and measured against the exact image, as the
//! study's scenes are.
//!
//! A fixed seed, so the suite's run is the same every time; `VKSHADE_BUDGET_SEED` and
//! `VKSHADE_BUDGET_SCENES` choose others for a longer run (docs/tests.md). A scene over its
//! budget is written to `target/tmp/budget-failures/`.

use crate::common;

use std::path::Path;

use vkshade::study::budget::{self, BUDGETS};

struct Draw(fastrand::Rng);

fn written(v: [f64; 3]) -> String {
    format!("[{:.4}, {:.4}, {:.4}]", v[0], v[1], v[2])
}

impl Draw {
    fn between(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * self.0.f64()
    }

    /// Log-uniform in [low, high].
    fn log_between(&mut self, low: f64, high: f64) -> f64 {
        (low.ln() + (high.ln() - low.ln()) * self.0.f64()).exp()
    }

    fn triple(&mut self, low: f64, high: f64) -> String {
        let v: Vec<String> = (0..3).map(|_| format!("{:.4}", self.between(low, high))).collect();
        format!("[{}]", v.join(", "))
    }

    /// A point between `near` and `far` from the origin, in a random direction.
    fn point(&mut self, near: f64, far: f64) -> [f64; 3] {
        let radius = self.between(near, far);
        let (z, a) = (self.between(-1.0, 1.0), self.between(0.0, std::f64::consts::TAU));
        let r = (1.0 - z * z).sqrt();
        [radius * r * a.cos(), radius * z, radius * r * a.sin()]
    }

    fn at(&mut self, near: f64, far: f64) -> String {
        written(self.point(near, far))
    }

    fn light(&mut self) -> String {
        let colours = format!("diffuse = {}\nspecular = {}\n", self.triple(0.1, 1.0), self.triple(0.1, 1.0));
        let attenuation = match self.0.usize(..3) {
            0 => String::new(),
            _ => format!("attenuation = [1.0, {:.4}, {:.4}]\n", self.between(0.0, 0.3), self.between(0.0, 0.1)),
        };
        match self.0.usize(..3) {
            0 => format!("[[lights]]\ntype = \"point\"\nposition = {}\n{attenuation}{colours}", self.at(1.8, 6.0)),
            1 => format!("[[lights]]\ntype = \"directional\"\ndirection = {}\n{colours}", self.at(1.0, 1.0)),
            _ => {
                let position = self.point(2.5, 6.0);
                // Towards the origin, off by a little.
                let direction = position.map(|p| -p / 4.0 + self.between(-0.3, 0.3));
                let (position, direction) = (written(position), written(direction));
                let cone = match self.0.bool() {
                    true => {
                        let inner = self.between(0.0, 30.0);
                        format!("inner_angle = {inner:.3}\nouter_angle = {:.3}\n", inner + self.between(3.0, 20.0))
                    }
                    false => format!("cutoff = 180.0\nexponent = {:.3}\n", self.log_between(0.5, 200.0)),
                };
                format!("[[lights]]\ntype = \"spot\"\nposition = {position}\ndirection = {direction}\n{cone}{attenuation}{colours}")
            }
        }
    }

    fn scene(&mut self) -> String {
        let (width, height) = (self.0.u32(160..=400), self.0.u32(120..=300));
        let model = if self.0.bool() { "phong" } else { "blinn-phong" };
        let mut text = format!(
            "format = 1\n[output]\nwidth = {width}\nheight = {height}\n[camera]\neye = {}\ntarget = [0.0, 0.0, 0.0]\nfov_y = {:.2}\n[shading]\nmodel = \"{model}\"\nglobal_ambient = {}\n",
            self.at(2.8, 6.0),
            self.between(30.0, 60.0),
            self.triple(0.0, 0.3)
        );
        text += &format!(
            "[materials.m]\nambient = {}\ndiffuse = {}\nspecular = {}\nshininess = {:.4}\n",
            self.triple(0.0, 0.3),
            self.triple(0.1, 0.9),
            self.triple(0.1, 1.0),
            self.log_between(1.0, 1.0e4)
        );
        for _ in 0..1 + self.0.usize(..7) {
            text += &self.light();
        }
        let rotation = self.triple(-90.0, 90.0);
        let object = match self.0.usize(..4) {
            0 => format!("mesh = \"sphere\"\nscale = [{0:.3}, {0:.3}, {0:.3}]\n", self.between(0.6, 1.3)),
            1 => format!("mesh = \"sphere\"\nscale = {}\nrotation = {rotation}\n", self.triple(0.4, 1.4)),
            2 => format!("mesh = \"torus\"\nscale = [{0:.3}, {0:.3}, {0:.3}]\nrotation = {rotation}\n", self.between(0.7, 1.3)),
            _ => format!("mesh = \"plane\"\nscale = [{0:.3}, 1.0, {0:.3}]\nrotation = {rotation}\n", self.between(1.0, 2.5)),
        };
        text + "[[objects]]\nmaterial = \"m\"\n" + &object
    }
}

#[test]
fn scenes_drawn_at_random_keep_their_budgets() {
    let seed = std::env::var("VKSHADE_BUDGET_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(21);
    let count = std::env::var("VKSHADE_BUDGET_SCENES").ok().and_then(|s| s.parse().ok()).unwrap_or(6);
    let Some(mut renderer) = common::renderer() else { return };
    let log = renderer.validation_log();
    let mut draw = Draw(fastrand::Rng::with_seed(seed));
    let mut broken = Vec::new();
    for i in 0..count {
        let text = draw.scene();
        let scene = vkshade::scene::from_str(&text, &format!("random {seed}/{i}")).unwrap_or_else(|e| panic!("{e}\n{text}"));
        let exact = budget::ExactOf::new(&scene).unwrap_or_else(|e| panic!("{seed}/{i}: {e}\n{text}"));
        for b in BUDGETS {
            let row = budget::measure_untimed(&mut renderer, &scene, b, &exact).unwrap_or_else(|e| panic!("{seed}/{i} at {b}: {e}\n{text}"));
            let line = crate::budget::said(&format!("{seed}/{i}"), &row);
            eprintln!("{line}");
            if row.interior > b || row.outline > scene.output.silhouette_budget {
                let kept = Path::new(env!("CARGO_TARGET_TMPDIR")).join("budget-failures").join(format!("{seed}_{i}.toml"));
                let _ = std::fs::create_dir_all(kept.parent().unwrap_or(Path::new(".")));
                let _ = std::fs::write(&kept, format!("# {line}\n{text}"));
                broken.push(format!("{line}\n  (the scene: {})", kept.display()));
            }
        }
    }
    drop(renderer);
    common::assert_validation_clean(&log);
    assert!(broken.is_empty(), "over the budget:\n{}", broken.join("\n"));
}
