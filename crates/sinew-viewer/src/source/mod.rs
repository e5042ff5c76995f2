//! Where the viewer's snapshots come from: a live run, a recording, or a still scene.

pub mod live;
pub mod replay;
pub mod still;
pub mod table;

pub use live::{Live, LiveTick};
pub use replay::Replay;
pub use still::snapshot as still_snapshot;
pub use still::Still;

use crate::snapshot::Layout;

/// A source of snapshots.
pub enum Source {
    /// A simulation running now (boxed, as the others: a source is moved whole, its
    /// contents are large).
    Live(Box<Live>),
    /// A recording, played on the viewer's clock (boxed: it holds the whole recording's
    /// columns, the other sources a handle or one snapshot).
    Replay(Box<Replay>),
    /// One fixed scene (tests, screenshots of a pose).
    Still(Box<Still>),
}

impl Source {
    /// What is drawn.
    pub fn layout(&self) -> &Layout {
        match self {
            Source::Live(live) => live.layout(),
            Source::Replay(replay) => replay.layout(),
            Source::Still(still) => &still.layout,
        }
    }

    /// Whether the viewer's clock can be moved freely (scrubbing).
    pub fn can_scrub(&self) -> bool {
        matches!(self, Source::Replay(_))
    }

    /// Whether the hand can be pushed.
    pub fn can_push(&self) -> bool {
        matches!(self, Source::Live(_))
    }
}
