//! Renders the viewer off-screen (into an image, on whatever Vulkan device there is: Mesa's
//! lavapipe on CPU in CI) and checks the pictures: the arm and its muscles are drawn (the
//! frame is not blank), and the muscles turn from blue at rest to red at full activation.
//!
//! Without a Vulkan device the test says SKIPPED with the reason; in CI (`CI` set) that is a
//! failure instead, since CI installs lavapipe.

use bevy::asset::RenderAssetUsages;
use bevy::prelude::*;
use bevy::render::render_resource::{Extent3d, TextureDimension, TextureFormat, TextureUsages};
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured};
use sinew_engine::{Simulation, SimulationOptions};
use sinew_viewer::app::{Orbit, Quality, RenderToImage, ViewerPlugin, ViewerSource};
use sinew_viewer::source::{still, Source, Still};
use std::io::Write as _;
use std::sync::{Arc, Mutex};

const WIDTH: u32 = 480;
const HEIGHT: u32 = 360;
/// The clear colour's sRGB bytes (the camera's, `srgb(0.12, 0.13, 0.16)`), give or take.
const CLEAR: [u8; 3] = [31, 33, 41];

/// Counts of pixels by what they show.
#[derive(Debug, Default, Clone, Copy)]
struct Census {
    /// Pixels that are not the clear colour.
    drawn: usize,
    /// Strongly blue pixels (resting muscles).
    blue: usize,
    /// Strongly red pixels (active muscles).
    red: usize,
}

fn census(pixels: &[u8]) -> Census {
    let mut c = Census::default();
    for px in pixels.chunks_exact(4) {
        let [r, g, b] = [px[0] as i32, px[1] as i32, px[2] as i32];
        if (r - CLEAR[0] as i32).abs() + (g - CLEAR[1] as i32).abs() + (b - CLEAR[2] as i32).abs() > 24 {
            c.drawn += 1;
        }
        if b > 150 && b > r + 80 && b > g + 40 {
            c.blue += 1;
        }
        if r > 150 && r > g + 90 && r > b + 90 {
            c.red += 1;
        }
    }
    c
}

/// A still of the default model, a few ticks in (paths evaluated), at activation `a`.
fn scene(sim: &mut Simulation, model: &sinew_model::Model, a: f64) -> Source {
    let n = sim.muscle_names().len();
    sim.set_activations(&vec![a; n]).expect("activations in range");
    sim.compute_muscle_forces().expect("muscle forces at the default pose");
    let mut s = Still::of(sim, model, [0.0, 1.3, 0.0], &[]);
    s.snapshot = still::snapshot(sim, model, [0.0, 1.3, 0.0]);
    Source::Still(Box::new(s))
}

/// The app rendering into an image; the image's handle.
fn app(source: Source) -> (App, Handle<Image>) {
    let mut app = App::new();
    // Pipelines compiled before the frame that needs them is drawn: with bevy's default
    // (compiled in the background) a slow CPU renderer's first frames miss some materials (the
    // bones were seen missing from a capture while the muscles were drawn).
    let render = bevy::render::RenderPlugin { synchronous_pipeline_compilation: true, ..default() };
    app.add_plugins(sinew_viewer::app::plugins(None).set(render));
    // As the viewer runs on a software renderer.
    app.insert_resource(Quality { msaa: !sinew_viewer::probe::software_only() });
    let size = Extent3d { width: WIDTH, height: HEIGHT, depth_or_array_layers: 1 };
    let mut image = Image::new_fill(size, TextureDimension::D2, &[0, 0, 0, 255], TextureFormat::Rgba8UnormSrgb, RenderAssetUsages::default());
    image.texture_descriptor.usage = TextureUsages::TEXTURE_BINDING | TextureUsages::COPY_SRC | TextureUsages::COPY_DST | TextureUsages::RENDER_ATTACHMENT;
    let handle = app.world_mut().resource_mut::<Assets<Image>>().add(image);
    app.insert_resource(RenderToImage(handle.clone())).insert_resource(ViewerSource(source)).add_plugins(ViewerPlugin);
    app.finish();
    app.cleanup();
    (app, handle)
}

/// Updates until two rendered captures in a row agree (shaders compiled, scene settled), at
/// most `limit` frames; returns the last capture. A capture counts as rendered when it shows
/// both the clear colour (the camera's pass ran: until the pipelines are compiled, lavapipe's
/// first frames leave the image as it was filled, black) and something else (the arm).
fn settle(app: &mut App, image: &Handle<Image>, limit: usize) -> Image {
    let shot: Arc<Mutex<Option<Image>>> = Arc::default();
    let mut previous: Option<Image> = None;
    for frame in 0..limit {
        if frame >= 5 && frame % 3 == 0 {
            let slot = Arc::clone(&shot);
            app.world_mut().spawn(Screenshot::image(image.clone())).observe(move |captured: On<ScreenshotCaptured>| {
                *slot.lock().expect("capture slot") = Some(captured.image.clone());
            });
        }
        app.update();
        if let Some(capture) = shot.lock().expect("capture slot").take() {
            let drawn = census(pixels(&capture)).drawn;
            let rendered = drawn > 0 && drawn < (WIDTH * HEIGHT) as usize;
            if !rendered {
                continue;
            }
            if previous.as_ref().is_some_and(|p| p.data == capture.data) {
                return capture;
            }
            previous = Some(capture);
        }
    }
    previous.expect("no rendered capture (clear colour and arm both in the frame) arrived within the frame limit")
}

/// A capture's pixels, RGBA8 sRGB, row by row.
fn pixels(image: &Image) -> &[u8] {
    image.data.as_deref().unwrap_or_default()
}

/// Saves a capture beside the test's build (for a look when it fails).
fn save(image: &Image, name: &str) -> std::path::PathBuf {
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    if let Ok(picture) = image.clone().try_into_dynamic() {
        let _ = picture.to_rgb8().save(&path);
    }
    path
}

#[test]
fn renders_the_arm_and_colours_muscles_by_activation() {
    let devices = sinew_viewer::probe::vulkan_devices();
    if devices.is_empty() {
        let why = "no Vulkan device (install Mesa's lavapipe: apt-get install mesa-vulkan-drivers libvulkan1)";
        if std::env::var_os("CI").is_some() {
            panic!("{why}: CI must render");
        }
        // Past the harness's capture of `eprintln!`, so the skip shows in every run.
        let _ = writeln!(std::io::stderr(), "SKIPPED renders_the_arm_and_colours_muscles_by_activation: {why}");
        return;
    }
    eprintln!("rendering on {:?}", devices[0]);
    let model = sinew_model::embedded::default_model();
    let mut sim = Simulation::new(&model, SimulationOptions::default()).expect("the default model simulates");
    let (mut app, image) = app(scene(&mut sim, &model, 0.0));
    // Look at the arm from the front, close (the camera exists after the first update).
    app.update();
    for mut orbit in app.world_mut().query::<&mut Orbit>().iter_mut(app.world_mut()) {
        orbit.distance = 0.9;
        orbit.yaw = 0.35;
        orbit.pitch = 0.1;
        orbit.offset = Vec3::new(0.05, -0.25, 0.2);
    }
    let rest = settle(&mut app, &image, 300);
    let rest_path = save(&rest, "viewer_rest.png");
    let at_rest = census(pixels(&rest));

    app.world_mut().resource_mut::<ViewerSource>().0 = scene(&mut sim, &model, 1.0);
    let full = settle(&mut app, &image, 300);
    let full_path = save(&full, "viewer_full.png");
    let at_full = census(pixels(&full));
    eprintln!("rest {at_rest:?} ({}), full {at_full:?} ({})", rest_path.display(), full_path.display());

    let pixels = (WIDTH * HEIGHT) as usize;
    // Not blank: the arm (bones and 50 muscles) covers well over 2% of a frame framed on it.
    assert!(at_rest.drawn > pixels / 50, "the frame is nearly blank: {at_rest:?} of {pixels} px");
    // At rest the muscles are blue and none red; at full activation red, and the blue gone.
    assert!(at_rest.blue > 300 && at_rest.red < 20, "resting muscles should be blue: {at_rest:?}");
    assert!(at_full.red > 300 && at_full.blue < at_rest.blue / 10, "fully active muscles should be red: {at_full:?}");
}
