//! The batched evaluation of the fitted paths (people in SIMD lanes,
//! [`FittedPaths::evaluate_batch`]) against the single-person evaluation of the same precision,
//! for batches that are not whole blocks of lanes (1, 3, 8, 13 and 40 people against blocks of 8
//! lanes, or of 16 with AVX-512), at
//! seeded random poses over the whole range of MoBL-ARMS's free coordinates, some beyond it.
//!
//! The tolerance: the two evaluations share the fit, the scaling and the basis values (bit for
//! bit: the same operations lane by lane), so they differ only in the order the products are
//! summed (term after term in each lane, against chunks of eight or sixteen terms across a
//! register then added up). Each order rounds each partial sum once per addition, so the two
//! differ by at most about `terms · ε · Σ|c_t·v_t|`. The shoulder's fits carry up to some 0.3 m of
//! coefficients beyond their leading terms and their slopes' coefficients are larger by the
//! degree squared over the half-width (a few hundred times), so in double precision
//! (`ε = 1.1e-16`, some 300 terms) the bound is a few 1e-12 m; in mixed precision the terms after
//! the eighth are summed in single (`ε = 6e-8`), which brings it to a few 1e-7 m (the same order
//! as the mixed evaluation's own distance from double, `tests/fitted_precision.rs`). The batch
//! also sums a length's highest-degree terms in single precision, which the single evaluation
//! keeps in double: those coefficients are at most about 1e-3 m each, a few hundred of them, so
//! that adds at most a few 1e-8 m to the lengths' bound. The
//! assertions: 1e-12 m (double) and 1e-6 m (mixed) in lengths and moment arms, and the worst
//! differences are printed.

mod common;

use sinew_path::fit::{FittedPaths, PathFit, MOBL_ARMS_FIT_JSON};

/// The largest length and moment-arm differences between the batched and the single evaluation
/// over `rounds` batches of `people` people.
fn worst_differences(paths: &FittedPaths, ranges: &[[f64; 2]], people: usize, rounds: usize, uniform: &mut common::Uniform) -> (f64, f64) {
    let n = ranges.len();
    let mut single = paths.new_state();
    let mut batch = paths.new_batch_state(people);
    assert_eq!(batch.people(), people);
    let (mut length_worst, mut arm_worst) = (0.0f64, 0.0f64);
    for _ in 0..rounds {
        // 10% beyond each end of the range, so that the box's faces are crossed too.
        let poses: Vec<Vec<f64>> = (0..people).map(|_| ranges.iter().map(|[low, high]| low + (high - low) * (1.2 * uniform.next() - 0.1)).collect()).collect();
        let mut free = vec![0.0; n * people];
        for (p, q) in poses.iter().enumerate() {
            for j in 0..n {
                free[j * people + p] = q[j];
            }
        }
        paths.evaluate_batch(&free, &mut batch);
        for (p, q) in poses.iter().enumerate() {
            paths.evaluate(q, &mut single);
            for m in 0..paths.muscle_count() {
                length_worst = length_worst.max((single.lengths[m] - batch.length(p, m)).abs());
                for j in 0..n {
                    arm_worst = arm_worst.max((single.moment_arms[m * n + j] - batch.moment_arm(p, m, j)).abs());
                }
            }
        }
    }
    (length_worst, arm_worst)
}

/// The tests that choose the registers (a choice for the whole process) take turns.
static REGISTERS: std::sync::Mutex<()> = std::sync::Mutex::new(());

#[test]
fn batched_paths_equal_the_single_evaluation_to_rounding() {
    // In every register width the processor has (the portable version too, which rounds each
    // product before adding it: the same bound).
    use sinew_model::lanes::{self as registers, Registers};
    let _turn = REGISTERS.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    let (ranges, double, mixed) = common::mobl_arms_fits();
    let mut uniform = common::Uniform(0x9e37_79b9_7f4a_7c15);
    let widest = registers::widest_registers();
    for width in [Registers::Portable, Registers::Avx2, Registers::Avx512].into_iter().filter(|&width| width <= widest) {
        registers::use_registers(width);
        for (name, paths, tolerance) in [("double", &double, 1e-12), ("mixed", &mixed, 1e-6)] {
            for people in [1, 3, 8, 13, 40] {
                let (length, arm) = worst_differences(paths, &ranges, people, 40, &mut uniform);
                println!(
                    "{width:?}, {name} precision, {people} people: lengths within {length:.2e} m, moment arms within {arm:.2e} m of the single evaluation"
                );
                assert!(length < tolerance, "{width:?}, {name}, {people} people: lengths {length:.3e} m apart");
                assert!(arm < tolerance, "{width:?}, {name}, {people} people: moment arms {arm:.3e} m apart");
            }
        }
    }
    registers::use_registers(widest);
}

#[test]
fn a_batch_writes_only_its_own_people() {
    // Every person's result depends on that person's pose alone: changing one person's pose
    // leaves every other person's lengths bit for bit unchanged.
    let fit = PathFit::from_json(MOBL_ARMS_FIT_JSON, "embedded").unwrap();
    let paths = FittedPaths::new(&fit).unwrap().mixed_precision();
    let people = 5;
    let n = fit.free_coordinates.len();
    let mut free: Vec<f64> = (0..n * people).map(|i| 0.1 * (i % 7) as f64).collect();
    let mut state = paths.new_batch_state(people);
    paths.evaluate_batch(&free, &mut state);
    let before = state.lengths.clone();
    for j in 0..n {
        free[j * people + 2] += 0.05;
    }
    paths.evaluate_batch(&free, &mut state);
    for m in 0..paths.muscle_count() {
        for p in (0..people).filter(|&p| p != 2) {
            assert_eq!(before[m * people + p], state.length(p, m), "muscle {m}, person {p}");
        }
    }
    assert!((0..paths.muscle_count()).any(|m| before[m * people + 2] != state.length(2, m)), "person 2's pose changed");
}

#[test]
fn every_register_width_gives_the_same_bits() {
    // The batch in 512-bit registers (blocks of sixteen people, then of eight) and in 256-bit
    // registers (blocks of eight) does the same operations lane by lane: each person's lengths
    // and moment arms are the same bits in both. Batches of 8, 13, 24 and 40 people cover a
    // block of eight alone, a part-filled block of sixteen, and both kinds together.
    use sinew_model::lanes::{self as registers, Registers};
    if registers::widest_registers() < Registers::Avx512 {
        println!("SKIPPED: this processor has no AVX-512 (it has {:?}), so there is only one width to compare", registers::widest_registers());
        return;
    }
    let _turn = REGISTERS.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    let (ranges, _, mixed) = common::mobl_arms_fits();
    let mut uniform = common::Uniform(0x2545_f491_4f6c_dd1d);
    let n = ranges.len();
    for people in [8, 13, 24, 40] {
        let free: Vec<f64> = (0..n * people)
            .map(|i| {
                let [low, high] = ranges[i / people];
                low + (high - low) * (1.2 * uniform.next() - 0.1)
            })
            .collect();
        let mut results = Vec::new();
        for width in [Registers::Avx512, Registers::Avx2] {
            let mut state = mixed.new_batch_state(people);
            assert_eq!(registers::use_registers(width), width);
            mixed.evaluate_batch(&free, &mut state);
            results.push((state.lengths, state.moment_arms));
        }
        registers::use_registers(registers::widest_registers());
        let bits = |values: &[f64]| values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&results[0].0), bits(&results[1].0), "{people} people: lengths");
        assert_eq!(bits(&results[0].1), bits(&results[1].1), "{people} people: moment arms");
    }
}
