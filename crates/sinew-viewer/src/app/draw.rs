//! Lines: every muscle's path coloured by its activation ([`crate::colour`]), the selected
//! muscle's path points, the viewer's push on the hand and the room's load on it as arrows.

use super::{Push, Selection, Shown};
use crate::colour;
use bevy::prelude::*;

/// Muscle line width (px).
pub const MUSCLE_WIDTH: f32 = 3.0;
/// Arrow length per newton (m/N).
pub const ARROW_SCALE: f32 = 0.004;

/// Sets the lines' width; muscles are drawn a little in front of the bones they run on.
pub fn configure(mut store: ResMut<GizmoConfigStore>) {
    let (config, _) = store.config_mut::<DefaultGizmoConfigGroup>();
    config.line.width = MUSCLE_WIDTH;
    config.depth_bias = -0.002;
}

/// Each muscle's path as a line strip in its activation's colour.
pub fn muscles(shown: Res<Shown>, selection: Res<Selection>, mut gizmos: Gizmos) {
    let Some(snapshot) = &shown.0 else { return };
    for (i, muscle) in snapshot.muscles.iter().enumerate() {
        if muscle.path.len() < 2 {
            continue;
        }
        let [r, g, b] = colour::activation(muscle.activation);
        gizmos.linestrip(muscle.path.iter().map(|p| Vec3::from_array(*p)), Color::srgb(r, g, b));
        if selection.muscle == Some(i) {
            for p in &muscle.path {
                gizmos.sphere(Isometry3d::from_translation(Vec3::from_array(*p)), 0.006, Color::srgb(1.0, 1.0, 0.3));
            }
        }
    }
}

/// The push on the hand (yellow, while dragging) and the room's load on the hand (green).
pub fn arrows(shown: Res<Shown>, push: Res<Push>, mut gizmos: Gizmos) {
    let Some(snapshot) = &shown.0 else { return };
    let hand = Vec3::from_array(snapshot.hand);
    let pushed = if push.dragging { push.force } else { Vec3::from_array(snapshot.push) };
    if pushed.length() > 0.5 {
        gizmos.arrow(hand, hand + pushed * ARROW_SCALE, Color::srgb(1.0, 0.85, 0.1));
    }
    let room = Vec3::from_array(snapshot.hand_load) - Vec3::from_array(snapshot.push);
    if room.length() > 0.5 {
        gizmos.arrow(hand, hand + room * ARROW_SCALE, Color::srgb(0.2, 0.9, 0.4));
    }
}
