//! The keys and the mouse: a key's action queued (or the window closed), a drag orbiting or
//! panning the camera, the wheel moving it nearer or further.

use winit::event::{ElementState, KeyEvent, MouseButton, MouseScrollDelta};
use winit::keyboard::{Key, NamedKey};

use super::Viewer;
use crate::view::camera;
use crate::view::controls::Action;

impl Viewer {
    /// A key pressed: its action queued; true where it closes the window.
    pub(super) fn key(&mut self, event: &KeyEvent) -> bool {
        let action = match &event.logical_key {
            Key::Named(NamedKey::Escape) => Some(Action::Quit),
            Key::Character(text) => crate::view::controls::action(text),
            _ => None,
        };
        // A key held down repeats: only the segments follow it (each step is a new mesh); a
        // switch or a save is one press, one step.
        let repeats = matches!(action, Some(Action::MoreSegments | Action::FewerSegments));
        match action.filter(|_| !event.repeat || repeats) {
            Some(Action::Quit) => true,
            Some(action) => {
                self.state.queue(action);
                false
            }
            None => false,
        }
    }

    /// A button pressed or let go: the left one orbits, the right and middle ones pan (not
    /// where the panel wants the pointer).
    pub(super) fn mouse_button(&mut self, state: ElementState, button: MouseButton) {
        let down = state == ElementState::Pressed && !self.egui_ctx.wants_pointer_input();
        match button {
            MouseButton::Left => self.drag.0 = down,
            MouseButton::Right | MouseButton::Middle => self.drag.1 = down,
            _ => {}
        }
    }

    /// The pointer at (x, y): the camera follows a drag.
    pub(super) fn cursor_moved(&mut self, x: f64, y: f64) {
        if let Some((px, py)) = self.cursor {
            let (dx, dy) = (x - px, y - py);
            if self.drag.0 {
                self.state.move_camera(|c| camera::orbit(c, dx, dy));
            } else if self.drag.1 {
                let height = self.size.1;
                self.state.move_camera(|c| camera::pan(c, dx, dy, height));
            }
        }
        self.cursor = Some((x, y));
    }

    /// The wheel turned: the camera nearer or further, a line a step.
    pub(super) fn wheel(&mut self, delta: MouseScrollDelta) {
        let lines = match delta {
            MouseScrollDelta::LineDelta(_, y) => f64::from(y),
            MouseScrollDelta::PixelDelta(p) => p.y / 40.0,
        };
        self.state.move_camera(|c| camera::dolly(c, lines));
    }
}
