//! Issue 15's bad input through the one tick (`Pipeline::tick`) with computed muscle control:
//! NaN targets keep the last good ones (counted), targets beyond the ranges are clamped with
//! a warning, a load too heavy for the muscles shows as residuals, and nothing panics.

use sinew_engine::{CmcGains, ControllerChoice, Simulation, SimulationOptions, TargetFrame};
use sinew_lab::motion::TargetLengths;
use sinew_lab::{Lab, LabError, LoadedScenario, Pipeline, TargetSource};
use sinew_model::embedded;

/// Holds `pose`, with the elbow's target replaced on chosen ticks.
struct Scripted {
    pose: Vec<f64>,
    elbow: usize,
    tick: usize,
    elbow_at: fn(usize) -> Option<f64>,
}

impl TargetSource for Scripted {
    fn targets(&mut self, _lab: &Lab, _lengths: Option<&mut TargetLengths>, frame: &mut TargetFrame) -> Result<(), LabError> {
        *frame = TargetFrame::still(&self.pose);
        if let Some(q) = (self.elbow_at)(self.tick) {
            frame.pose[self.elbow] = q;
        }
        self.tick += 1;
        Ok(())
    }
}

fn pipeline() -> (Pipeline, Vec<f64>, usize) {
    let model = embedded::default_model();
    let loaded = LoadedScenario::bare("bad-targets", "mobl_arms", 1.0);
    let sim = Simulation::new(&model, SimulationOptions::default()).expect("simulation");
    let elbow = sim.coordinate_index("elbow_flexion").unwrap();
    let mut pose = sim.coordinates().to_vec();
    pose[elbow] = 60f64.to_radians();
    let lab = Lab::new(&loaded, &model, sim, &pose).expect("lab");
    (Pipeline::new(lab, &ControllerChoice::Cmc(CmcGains::default())), pose, elbow)
}

#[test]
fn nan_targets_keep_the_last_good_ones_and_are_counted() {
    let (mut pipeline, pose, elbow) = pipeline();
    // Every third tick from 100 to 400 a NaN elbow target (a lost keypoint).
    let mut source = Scripted { pose: pose.clone(), elbow, tick: 0, elbow_at: |t| ((100..400).contains(&t) && t % 3 == 0).then_some(f64::NAN) };
    for _ in 0..500 {
        pipeline.tick(&mut source).expect("ticks");
    }
    assert_eq!(pipeline.target_guard().not_finite, 100);
    let warnings = pipeline.target_warnings();
    assert!(warnings.iter().any(|w| w.starts_with("100 ticks' targets were not finite")), "{warnings:?}");
    // The arm held its pose (the last good target is the pose itself): within 0.5°.
    let q = pipeline.lab().simulation().coordinates()[elbow];
    assert!((q - pose[elbow]).abs() < 0.5f64.to_radians(), "elbow at {}°", q.to_degrees());
    assert!(pipeline.lab().simulation().coordinates().iter().all(|q| q.is_finite()));
}

#[test]
fn targets_beyond_the_range_are_clamped_with_a_warning() {
    let (mut pipeline, pose, elbow) = pipeline();
    let high = pipeline.lab().simulation().coordinate_ranges()[elbow][1];
    // 200 ticks asking for 200° of elbow flexion (MoBL-ARMS's range ends at 130°).
    let mut source = Scripted { pose, elbow, tick: 0, elbow_at: |t| (t < 200).then_some(200f64.to_radians()) };
    for _ in 0..1500 {
        pipeline.tick(&mut source).expect("ticks");
    }
    let count = pipeline.target_guard().clamped[elbow];
    assert_eq!(count.ticks, 200);
    assert!((count.largest - (200f64.to_radians() - high)).abs() < 1e-12);
    let warnings = pipeline.target_warnings();
    assert!(warnings.iter().any(|w| w.contains("clamped") && w.contains("elbow_flexion on 200 ticks")), "{warnings:?}");
    // The elbow went towards the range's end, never past it by more than the limit spring
    // lets it (1°), and came back to 60° once the targets did.
    let q = pipeline.lab().simulation().coordinates()[elbow];
    assert!((q.to_degrees() - 60.0).abs() < 1.0, "elbow at {}°", q.to_degrees());
}

#[test]
fn a_load_too_heavy_for_the_muscles_shows_as_residuals_without_a_panic() {
    let (mut pipeline, pose, elbow) = pipeline();
    let mut source = Scripted { pose, elbow, tick: 0, elbow_at: |_| None };
    // 2 kN down on the hand: far beyond what the arm can hold.
    pipeline.lab_mut().set_hand_push(nalgebra::Vector3::new(0.0, -2000.0, 0.0));
    let mut outcome = Ok(());
    for _ in 0..300 {
        outcome = pipeline.tick(&mut source);
        if outcome.is_err() {
            break;
        }
    }
    let summary = pipeline.controller().residual_summary().expect("CMC keeps residual statistics");
    println!("{summary:?}; outcome {outcome:?}");
    assert!(summary.flagged_ticks > 0, "the residuals flag the ticks the muscles could not make");
    let largest = summary.largest.iter().fold(0.0f64, |m, r| m.max(r.0.abs()));
    assert!(largest > 50.0, "residuals of tens of N m at least (largest {largest} N m)");
    assert_eq!(summary.failures, 0, "the optimisation with residuals is always feasible");
}
