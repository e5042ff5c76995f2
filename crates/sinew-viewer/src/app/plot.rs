//! The activation plot: the selected muscles' activations over the last seconds, drawn into a
//! small image shown in a corner, with a legend.

use super::{Selection, Shown, ViewerSource};
use bevy::asset::RenderAssetUsages;
use bevy::prelude::*;
use bevy::render::render_resource::{Extent3d, TextureDimension, TextureFormat};

/// Plot size (px).
pub const WIDTH: u32 = 300;
/// Plot height (px).
pub const HEIGHT: u32 = 110;
/// Seconds shown.
pub const SPAN: f64 = 5.0;
const COLOURS: [[u8; 3]; 4] = [[255, 255, 255], [255, 200, 40], [80, 230, 120], [230, 90, 230]];

/// The plot's image and the history it draws.
#[derive(Resource)]
pub struct Plot {
    image: Handle<Image>,
    /// Per plotted muscle: `(time, activation)` samples, oldest first.
    history: Vec<(usize, Vec<(f64, f64)>)>,
}

/// A legend line: plotted muscle `0`.
#[derive(Component, Debug, Clone, Copy)]
pub struct Legend(pub usize);

/// Spawns the plot's image node and legend.
pub fn spawn(mut commands: Commands, mut images: ResMut<Assets<Image>>) {
    let size = Extent3d { width: WIDTH, height: HEIGHT, depth_or_array_layers: 1 };
    let image = images.add(Image::new_fill(size, TextureDimension::D2, &[20, 22, 28, 255], TextureFormat::Rgba8UnormSrgb, RenderAssetUsages::default()));
    let node = Node {
        position_type: PositionType::Absolute,
        right: Val::Px(10.0),
        bottom: Val::Px(40.0),
        width: Val::Px(WIDTH as f32),
        height: Val::Px(HEIGHT as f32),
        ..default()
    };
    commands.spawn((ImageNode::new(image.clone()), node));
    for (k, &[r, g, b]) in COLOURS.iter().enumerate() {
        let node = Node {
            position_type: PositionType::Absolute,
            right: Val::Px(10.0 + WIDTH as f32 + 8.0),
            bottom: Val::Px(40.0 + HEIGHT as f32 - 16.0 * (k as f32 + 1.0)),
            ..default()
        };
        commands.spawn((Text::new(""), TextFont::from_font_size(12.0), TextColor(Color::srgb_u8(r, g, b)), node, Legend(k)));
    }
    commands.insert_resource(Plot { image, history: Vec::new() });
}

/// Draws a line into RGBA `pixels` (Bresenham), clipped to the image.
fn line(pixels: &mut [u8], (x0, y0): (i32, i32), (x1, y1): (i32, i32), colour: [u8; 3]) {
    let (dx, dy) = ((x1 - x0).abs(), -(y1 - y0).abs());
    let (sx, sy) = (if x0 < x1 { 1 } else { -1 }, if y0 < y1 { 1 } else { -1 });
    let (mut x, mut y, mut error) = (x0, y0, dx + dy);
    loop {
        if (0..WIDTH as i32).contains(&x) && (0..HEIGHT as i32).contains(&y) {
            let i = 4 * (y as usize * WIDTH as usize + x as usize);
            pixels[i..i + 4].copy_from_slice(&[colour[0], colour[1], colour[2], 255]);
        }
        if x == x1 && y == y1 {
            break;
        }
        let e2 = 2 * error;
        if e2 >= dy {
            error += dy;
            x += sx;
        }
        if e2 <= dx {
            error += dx;
            y += sy;
        }
    }
}

/// Adds the snapshot's activations to the history and redraws the plot.
pub fn update(
    shown: Res<Shown>,
    selection: Res<Selection>,
    source: Res<ViewerSource>,
    mut plot: ResMut<Plot>,
    mut images: ResMut<Assets<Image>>,
    mut legends: Query<(&Legend, &mut Text)>,
) {
    if !shown.is_changed() && !selection.is_changed() {
        return;
    }
    let Some(snapshot) = &shown.0 else { return };
    let t = snapshot.time;
    plot.history.retain(|(m, _)| selection.plotted.contains(m));
    for &m in &selection.plotted {
        if !plot.history.iter().any(|(h, _)| *h == m) {
            plot.history.push((m, Vec::new()));
        }
    }
    plot.history.sort_by_key(|(m, _)| selection.plotted.iter().position(|p| p == m));
    for (m, samples) in &mut plot.history {
        if samples.last().is_some_and(|&(last, _)| t < last) {
            samples.clear(); // scrubbed back
        }
        if let Some(muscle) = snapshot.muscles.get(*m) {
            samples.push((t, muscle.activation));
        }
        samples.retain(|&(s, _)| s >= t - SPAN);
    }
    let Some(mut image) = images.get_mut(&plot.image) else { return };
    let Some(pixels) = image.data.as_mut() else { return };
    for px in pixels.chunks_exact_mut(4) {
        px.copy_from_slice(&[20, 22, 28, 255]);
    }
    for level in [0.0, 0.5, 1.0] {
        let y = ((1.0 - level) * (HEIGHT - 1) as f64) as i32;
        line(pixels, (0, y), (WIDTH as i32 - 1, y), [70, 72, 80]);
    }
    let to_px = |(s, a): (f64, f64)| (((s - (t - SPAN)) / SPAN * (WIDTH - 1) as f64) as i32, ((1.0 - a.clamp(0.0, 1.0)) * (HEIGHT - 1) as f64) as i32);
    for (k, (_, samples)) in plot.history.iter().enumerate() {
        for pair in samples.windows(2) {
            line(pixels, to_px(pair[0]), to_px(pair[1]), COLOURS[k % COLOURS.len()]);
        }
    }
    let names = &source.0.layout().muscle_names;
    for (legend, mut text) in &mut legends {
        let label = selection.plotted.get(legend.0).and_then(|&m| names.get(m)).cloned().unwrap_or_default();
        if text.0 != label {
            text.0 = label;
        }
    }
}
