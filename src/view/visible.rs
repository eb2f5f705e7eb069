//! Whether the window can be seen: X11 unmaps a minimised (iconified) window, and winit says
//! nothing of it, so its map state is asked of the X server (on a connection of its own, a few
//! times a second). While the window is unmapped (or winit says it is covered) the viewer
//! draws nothing and waits.

use std::time::{Duration, Instant};

use x11rb::connection::Connection as _;
use x11rb::protocol::xproto::{ConnectionExt as _, MapState};
use x11rb::rust_connection::RustConnection;

/// How often the map state is asked.
const EVERY: Duration = Duration::from_millis(100);

pub(crate) struct Visibility {
    /// The connection and the window; None where the window is not an X11 one, or the server
    /// could not be reached a second time (then the window is taken as seen).
    x11: Option<(RustConnection, u32)>,
    last: Option<(Instant, bool)>,
    /// What winit said last (`Occluded`).
    pub(crate) occluded: bool,
}

impl Visibility {
    pub(crate) fn new(window: u64) -> Self {
        let x11 = u32::try_from(window).ok().filter(|&w| w != 0).and_then(|w| x11rb::connect(None).ok().map(|(c, _)| (c, w)));
        Visibility { x11, last: None, occluded: false }
    }

    /// Whether the window is mapped and not covered (asked at most every 100 ms).
    pub(crate) fn seen(&mut self) -> bool {
        if self.occluded {
            return false;
        }
        if let Some((at, seen)) = self.last {
            if at.elapsed() < EVERY {
                return seen;
            }
        }
        let seen = match &self.x11 {
            Some((connection, window)) => {
                let reply = connection.get_window_attributes(*window).ok().and_then(|cookie| cookie.reply().ok());
                let _ = connection.flush();
                reply.is_none_or(|r| r.map_state == MapState::VIEWABLE)
            }
            None => true,
        };
        self.last = Some((Instant::now(), seen));
        seen
    }

    /// How long to wait before asking again.
    pub(crate) fn wait() -> Duration {
        EVERY
    }
}
