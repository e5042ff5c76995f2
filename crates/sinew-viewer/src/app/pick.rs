//! The mouse on the scene: a click (press and release without moving) selects the muscle
//! nearest the cursor on screen; a press on the hand drags it, pushing with a spring from the
//! hand to the cursor (live runs only).

use super::{Push, Selection, Shown, ViewerSource};
use bevy::prelude::*;
use bevy::window::PrimaryWindow;

/// How near a muscle's drawn line a click must be (px).
pub const PICK_RADIUS: f32 = 10.0;
/// How near the hand a press must be to drag it (px).
pub const GRAB_RADIUS: f32 = 24.0;
/// The drag's spring (N per m from the hand to the cursor) and its force limit (N).
pub const DRAG_STIFFNESS: f32 = 300.0;
/// The largest push (N).
pub const DRAG_LIMIT: f32 = 150.0;

/// The distance from `p` to the segment `a`-`b` (screen px).
fn segment_distance(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let ab = b - a;
    let t = if ab.length_squared() > 0.0 { ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0) } else { 0.0 };
    (a + ab * t).distance(p)
}

/// The muscle whose drawn path passes nearest `cursor`, within [`PICK_RADIUS`].
fn nearest_muscle(cursor: Vec2, camera: &Camera, at: &GlobalTransform, shown: &Shown) -> Option<usize> {
    let snapshot = shown.0.as_ref()?;
    let mut best: Option<(f32, usize)> = None;
    for (i, muscle) in snapshot.muscles.iter().enumerate() {
        let screen: Vec<Option<Vec2>> = muscle.path.iter().map(|p| camera.world_to_viewport(at, Vec3::from_array(*p)).ok()).collect();
        for pair in screen.windows(2) {
            if let [Some(a), Some(b)] = pair {
                let d = segment_distance(cursor, *a, *b);
                if d < PICK_RADIUS && best.is_none_or(|(bd, _)| d < bd) {
                    best = Some((d, i));
                }
            }
        }
    }
    best.map(|(_, i)| i)
}

/// Where the mouse went down, to tell a click from a drag.
#[derive(Default)]
pub struct PressedAt(Option<Vec2>);

/// Selects the muscle under a click; clicking empty space clears the selection. A selected
/// muscle joins the plot.
pub fn click(
    buttons: Res<ButtonInput<MouseButton>>,
    windows: Query<&Window, With<PrimaryWindow>>,
    cameras: Query<(&Camera, &GlobalTransform)>,
    shown: Res<Shown>,
    push: Res<Push>,
    mut selection: ResMut<Selection>,
    mut pressed: Local<PressedAt>,
) {
    let Ok(window) = windows.single() else { return };
    let Some(cursor) = window.cursor_position() else { return };
    if buttons.just_pressed(MouseButton::Left) {
        pressed.0 = Some(cursor);
    }
    if !buttons.just_released(MouseButton::Left) || push.dragging {
        return;
    }
    let Some(start) = pressed.0.take() else { return };
    if start.distance(cursor) > 4.0 {
        return; // a drag of the camera
    }
    let Ok((camera, at)) = cameras.single() else { return };
    selection.muscle = nearest_muscle(cursor, camera, at, &shown);
    if let Some(m) = selection.muscle {
        if !selection.plotted.contains(&m) {
            selection.plotted.push(m);
            if selection.plotted.len() > 4 {
                selection.plotted.remove(0);
            }
        }
    }
}

/// Drags the hand: the push is a spring from the hand to the cursor's point on the plane
/// through the hand facing the camera.
pub fn drag(
    buttons: Res<ButtonInput<MouseButton>>,
    windows: Query<&Window, With<PrimaryWindow>>,
    cameras: Query<(&Camera, &GlobalTransform)>,
    shown: Res<Shown>,
    source: Res<ViewerSource>,
    mut push: ResMut<Push>,
) {
    let released = !buttons.pressed(MouseButton::Left);
    if released {
        if push.dragging {
            *push = Push::default();
        }
        return;
    }
    let (Ok(window), Ok((camera, at)), Some(snapshot)) = (windows.single(), cameras.single(), shown.0.as_ref()) else { return };
    let Some(cursor) = window.cursor_position() else { return };
    let hand = Vec3::from_array(snapshot.hand);
    if buttons.just_pressed(MouseButton::Left) && source.0.can_push() {
        if let Ok(on_screen) = camera.world_to_viewport(at, hand) {
            push.dragging = on_screen.distance(cursor) < GRAB_RADIUS;
        }
    }
    if !push.dragging {
        return;
    }
    let Ok(ray) = camera.viewport_to_world(at, cursor) else { return };
    let normal = at.forward();
    let Some(distance) = ray.intersect_plane(hand, InfinitePlane3d::new(*normal)) else { return };
    let target = ray.get_point(distance);
    push.force = ((target - hand) * DRAG_STIFFNESS).clamp_length_max(DRAG_LIMIT);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_to_a_segment() {
        assert_eq!(segment_distance(Vec2::new(5.0, 3.0), Vec2::ZERO, Vec2::new(10.0, 0.0)), 3.0);
        assert_eq!(segment_distance(Vec2::new(13.0, 4.0), Vec2::ZERO, Vec2::new(10.0, 0.0)), 5.0);
        assert_eq!(segment_distance(Vec2::new(3.0, 4.0), Vec2::ZERO, Vec2::ZERO), 5.0);
    }
}
