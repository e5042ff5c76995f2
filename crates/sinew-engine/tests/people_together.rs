//! [`step_together`]: people of one model stepped with their fitted paths evaluated eight to a
//! SIMD block, against the same people stepped one by one ([`Simulation::step`]).

mod common;

use sinew_engine::{step_together, ArmModel, PathModel, PeopleBatch, Simulation, SimulationOptions};
use std::sync::Arc;

/// `count` people on one arm model, person `p`'s muscles excited at `0.5 + 0.5 sin(2πt + 2πk/50
/// + 0.37p)` (as `sinew bench --people` drives them), `ticks` ticks from the default pose.
fn drive(count: usize, ticks: usize, options: SimulationOptions, together: bool) -> Vec<Simulation> {
    drive_with(count, ticks, options, together, true)
}

/// [`drive`], stepped together with the MuscleForce stage in lanes of people (`muscles_in_lanes`)
/// or person by person on the batch's paths.
fn drive_with(count: usize, ticks: usize, options: SimulationOptions, together: bool, muscles_in_lanes: bool) -> Vec<Simulation> {
    drive_counting(count, ticks, options, together, muscles_in_lanes).0
}

/// [`drive_with`], with how many person-ticks had their Step stage in lanes, of how many.
fn drive_counting(count: usize, ticks: usize, options: SimulationOptions, together: bool, muscles_in_lanes: bool) -> (Vec<Simulation>, (u64, u64)) {
    let model = sinew_model::embedded::default_model();
    let arm = Arc::new(ArmModel::new(&model, options.path_model, options.muscle_law).unwrap());
    let mut people: Vec<Simulation> = (0..count).map(|_| Simulation::on(arm.clone(), options).unwrap()).collect();
    let mut batch = people[0].path_fit().map(|fit| PeopleBatch::new(fit, count));
    if let Some(batch) = batch.as_mut() {
        batch.set_tick_in_lanes(muscles_in_lanes);
    }
    let n = people[0].muscle_names().len();
    for _ in 0..ticks {
        for (p, person) in people.iter_mut().enumerate() {
            let t = person.time();
            let u: Vec<f64> = (0..n).map(|k| 0.5 + 0.5 * (std::f64::consts::TAU * (t + k as f64 / n as f64) + 0.37 * p as f64).sin()).collect();
            person.set_excitations(&u).unwrap();
        }
        match (&mut batch, together) {
            (Some(batch), true) => {
                let batched = step_together(&mut people, batch).unwrap_or_else(|(p, e)| panic!("person {p}: {e}"));
                assert_eq!(batched, count, "every person's paths from the batch");
            }
            _ => people.iter_mut().for_each(|p| p.step().unwrap()),
        }
    }
    let counts = batch.map_or((0, 0), |b| b.steps_in_lanes());
    (people, counts)
}

/// 13 people (a block of eight and a partial one) for 0.3 s of vigorous motion: every person's
/// coordinates within 1e-6 rad of the same person stepped alone. The batch's paths differ from
/// a single evaluation by rounding only (at most 2.4e-7 m in moment arm, `fitted_batch.rs`),
/// which the muscles' forces carry into the motion at about that relative size; 1e-6 rad is
/// that with room for 300 ticks of growth through the light wrist's dynamics.
#[test]
fn people_stepped_together_follow_their_lone_selves() {
    let options = SimulationOptions::default();
    let (together, alone) = (drive(13, 300, options, true), drive(13, 300, options, false));
    let mut worst = 0.0f64;
    for (a, b) in together.iter().zip(&alone) {
        for (x, y) in a.coordinates().iter().zip(b.coordinates()) {
            worst = worst.max((x - y).abs());
        }
    }
    println!("13 people together against alone after 0.3 s: coordinates within {worst:.2e} rad");
    assert!(worst < 1e-6, "{worst:.3e} rad apart");
    // They did move, and apart from each other.
    let spread = (together[0].coordinates()[6] - together[7].coordinates()[6]).abs();
    assert!(spread > 1e-3, "people 0 and 7 moved alike ({spread:.2e} rad)");
}

/// The MuscleForce and Step stages in lanes of people give each person the numbers of its own
/// stages on the batch's paths, bit for bit (the same operations in the same order): 13 people
/// (a block of eight and a partial one) over 0.3 s, every state and read-out compared, most
/// ticks' Step stage taken by the lanes (all but the first, and those with two steps).
#[test]
fn tick_in_lanes_is_each_persons_own() {
    let options = SimulationOptions::default();
    let ((lanes, (in_lanes, all)), alone) = (drive_counting(13, 300, options, true, true), drive_with(13, 300, options, true, false));
    println!("{in_lanes} of {all} person-ticks stepped in lanes");
    assert_eq!(all, 13 * 300);
    assert!(in_lanes as f64 > 0.5 * all as f64, "only {in_lanes} of {all} person-ticks in lanes");
    for (p, (a, b)) in lanes.iter().zip(&alone).enumerate() {
        let same = |x: &[f64], y: &[f64]| x.iter().zip(y).all(|(x, y)| x.to_bits() == y.to_bits()) && x.len() == y.len();
        assert!(same(a.coordinates(), b.coordinates()), "person {p}: coordinates {:?} and {:?}", a.coordinates(), b.coordinates());
        assert!(same(a.speeds(), b.speeds()), "person {p}: speeds");
        assert!(same(a.activations(), b.activations()), "person {p}: activations");
        assert!(same(a.muscle_lengths(), b.muscle_lengths()), "person {p}: lengths");
        assert!(same(a.muscle_speeds(), b.muscle_speeds()), "person {p}: muscle speeds");
        assert!(same(a.muscle_forces(), b.muscle_forces()), "person {p}: tensions");
        assert!(same(a.muscle_torques(), b.muscle_torques()), "person {p}: torques");
        for m in 0..a.muscle_names().len() {
            assert!(same(a.moment_arms(m), b.moment_arms(m)), "person {p}: muscle {m}'s moment arms");
        }
    }
    let spread = (lanes[0].coordinates()[6] - lanes[7].coordinates()[6]).abs();
    assert!(spread > 1e-3, "people 0 and 7 moved alike ({spread:.2e} rad)");
}

/// People whose paths cannot come from the batch (exact paths) are stepped as `step` steps
/// them: bit for bit.
#[test]
fn people_on_exact_paths_are_stepped_alone() {
    let options = SimulationOptions { path_model: PathModel::Exact, ..SimulationOptions::default() };
    let first = common::simulation(SimulationOptions::default());
    let fit = first.path_fit().unwrap();
    let mut people: Vec<Simulation> = (0..3).map(|_| common::simulation(options)).collect();
    let mut reference = people.clone();
    let mut batch = PeopleBatch::new(fit, 3);
    for _ in 0..20 {
        assert_eq!(step_together(&mut people, &mut batch).unwrap(), 0, "exact paths are not batched");
        reference.iter_mut().for_each(|p| p.step().unwrap());
    }
    for (a, b) in people.iter().zip(&reference) {
        assert_eq!(a.coordinates(), b.coordinates());
    }
}

/// The kinematics each person reads out after a tick stepped together (its end state's
/// equations of motion come from the block's lanes, `WorkspaceLanes`) are those of its own
/// coordinates: every body's pose equal to the skeleton's at them. Lane by lane the lanes give
/// the single-person numbers bit for bit (sinew-dynamics's `tests/lanes_match.rs`); 1e-12 m
/// leaves room only for the two routes' rounding of the pose's composition.
#[test]
fn people_stepped_together_read_out_their_own_kinematics() {
    let people = drive(11, 40, SimulationOptions::default(), true);
    let mut worst = 0.0f64;
    for person in &people {
        let skeleton = person.skeleton();
        let all = skeleton.complete(person.coordinates());
        for (read, fresh) in person.body_poses().iter().zip(skeleton.body_poses(&all)) {
            worst = worst.max((read.translation.vector - fresh.translation.vector).norm());
            worst = worst.max(read.rotation.angle_to(&fresh.rotation));
        }
    }
    println!("11 people together: read-out poses within {worst:.2e} (m, rad) of their coordinates'");
    assert!(worst < 1e-12, "poses {worst:.3e} from the people's own coordinates");
}
