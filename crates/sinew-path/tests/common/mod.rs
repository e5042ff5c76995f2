//! What the fitted-path tests share.

/// A fixed linear congruential sequence of numbers in `[0, 1)`: the same poses on every run.
pub struct Uniform(pub u64);

impl Uniform {
    /// The next number.
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// MoBL-ARMS's free coordinates' ranges and its embedded path fit prepared twice: in double
/// precision (`FittedPaths::new`) and in mixed precision (`mixed_precision`).
pub fn mobl_arms_fits() -> (Vec<[f64; 2]>, sinew_path::fit::FittedPaths, sinew_path::fit::FittedPaths) {
    use sinew_path::fit::{FittedPaths, PathFit, MOBL_ARMS_FIT_JSON};
    let model = sinew_model::embedded::default_model();
    let skeleton = sinew_model::Skeleton::new(&model).unwrap();
    let ranges = skeleton.free_coordinates().iter().map(|&i| model.coordinates[i].range).collect();
    let fit = PathFit::from_json(MOBL_ARMS_FIT_JSON, "embedded").unwrap();
    (ranges, FittedPaths::new(&fit).unwrap(), FittedPaths::new(&fit).unwrap().mixed_precision())
}
