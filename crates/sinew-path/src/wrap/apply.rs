//! Applying a path's wrap assignments to its active points: OpenSim 4.x's
//! `GeometryPath::applyWrapObjects` and `calcLengthAfterPathComputation`, step for step.
//!
//! For each assignment in order, every segment between the first and last active point of its
//! range is tried; the first mandatory wrap wins, else the wrap adding the least length. With
//! two or more assignments the whole pass repeats (at most 8 times) until the length changes by
//! less than 0.5 mm, and after the first pass the first two swap when the first did not wrap
//! and the second had a point inside its surface. OpenSim caches each tangent point's ground
//! position the first time it is asked for and does not refresh it when a later pass moves the
//! point; lengths depend on that, so it is kept (`frozen`).

use super::{Outcome, Surface};
use nalgebra::{Isometry3, Point3, Vector3};
use sinew_model::WrapMethod;

/// One wrap assignment of a path, at the current state.
pub struct WrapInput<'a> {
    /// The surface.
    pub surface: &'a Surface,
    /// Pose in ground of the body the surface is fixed on.
    pub body_pose: Isometry3<f64>,
    /// First and last path point (0-based, over all the path's points) the wrap may span.
    pub first: usize,
    /// See `first`.
    pub last: usize,
    /// Ellipsoid method.
    pub method: WrapMethod,
}

/// An element of the evaluated path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Element {
    /// Path point `i` (index among all the path's points).
    Point(usize),
    /// Tangent point `second as usize` (0: where the path meets the surface) of assignment `wrap`.
    Tangent {
        /// The assignment.
        wrap: usize,
        /// Whether it is the second tangent point (where the path leaves the surface).
        second: bool,
    },
}

/// Per-assignment tangent points: locations in the surface's body frame, the arc length, and
/// the ground positions frozen at their first use.
#[derive(Clone, Debug, Default)]
pub struct TangentPoints {
    /// Tangent locations in the body frame.
    pub location: [Vector3<f64>; 2],
    /// Arc length over the surface (m).
    pub arc: f64,
    frozen: [Option<Vector3<f64>>; 2],
}

/// Scratch and results of one path's wrapping.
#[derive(Clone, Debug, Default)]
pub struct WrapWork {
    /// The evaluated path.
    pub path: Vec<Element>,
    /// One entry per assignment.
    pub tangents: Vec<TangentPoints>,
}

impl WrapWork {
    /// Ground position of an element as OpenSim's length uses it (frozen for tangent points).
    pub fn ground(&mut self, element: Element, points: &[Option<Vector3<f64>>], wraps: &[WrapInput]) -> Vector3<f64> {
        match element {
            Element::Point(i) => points[i].expect("active point"),
            Element::Tangent { wrap, second } => {
                let t = &mut self.tangents[wrap];
                *t.frozen[second as usize].get_or_insert_with(|| (wraps[wrap].body_pose * Point3::from(t.location[second as usize])).coords)
            }
        }
    }

    /// Current (not frozen) ground position of an element.
    fn current(&self, element: Element, points: &[Option<Vector3<f64>>], wraps: &[WrapInput]) -> Vector3<f64> {
        match element {
            Element::Point(i) => points[i].expect("active point"),
            Element::Tangent { wrap, second } => (wraps[wrap].body_pose * Point3::from(self.tangents[wrap].location[second as usize])).coords,
        }
    }

    /// The path's length: straight segments between elements, arcs between an assignment's two
    /// tangent points.
    pub fn length(&mut self, points: &[Option<Vector3<f64>>], wraps: &[WrapInput]) -> f64 {
        let positions: Vec<Vector3<f64>> = (0..self.path.len()).map(|k| self.ground(self.path[k], points, wraps)).collect();
        let mut length = 0.0;
        for k in 1..self.path.len() {
            length += match (self.path[k - 1], self.path[k]) {
                (Element::Tangent { wrap: a, .. }, Element::Tangent { wrap: b, second }) if same_surface(wraps, a, b) => {
                    if second { self.tangents[b].arc } else { 0.0 }
                }
                _ => (positions[k] - positions[k - 1]).norm(),
            };
        }
        length
    }

    /// Builds the path from the active points (`points[i]` is `None` for an inactive one) and
    /// wraps it; returns its length.
    pub fn apply(&mut self, points: &[Option<Vector3<f64>>], wraps: &[WrapInput]) -> f64 {
        self.path.clear();
        self.path.extend((0..points.len()).filter(|&i| points[i].is_some()).map(Element::Point));
        self.tangents.clear();
        self.tangents.resize(wraps.len(), TangentPoints::default());
        let count = wraps.len();
        if count == 0 {
            return self.length(points, wraps);
        }
        let single_wrap = count == 1;
        let mut order: Vec<usize> = (0..count).collect();
        let mut codes = vec![Code::NoWrap; count];
        let passes = if count < 2 { 1 } else { 8 };
        let mut last_length = f64::INFINITY;
        for pass in 0..passes {
            for i in 0..count {
                let k = order[i];
                codes[i] = Code::NoWrap;
                self.remove(k);
                if !wraps[k].surface.active {
                    continue;
                }
                match self.process(k, points, wraps, single_wrap) {
                    Some(code) => codes[i] = code,
                    None => return self.length(points, wraps), // no active point in range
                }
            }
            let length = self.length(points, wraps);
            if (length - last_length).abs() < 0.0005 {
                break;
            }
            last_length = length;
            if pass == 0 && count > 1 && codes[0] == Code::NoWrap && codes[1] == Code::Inside {
                order.swap(0, 1);
                self.remove(0);
            }
        }
        self.length(points, wraps)
    }

    fn remove(&mut self, wrap: usize) {
        if let Some(k) = self.path.iter().position(|e| *e == Element::Tangent { wrap, second: false }) {
            let end = (k + 2).min(self.path.len());
            self.path.drain(k..end);
        }
    }

    /// Wraps assignment `k` over the current path; `None` when its range has no active point.
    fn process(&mut self, k: usize, points: &[Option<Vector3<f64>>], wraps: &[WrapInput], single_wrap: bool) -> Option<Code> {
        let input = &wraps[k];
        let last = input.last.min(points.len() - 1);
        let start_point = (input.first..=last).find(|&j| points[j].is_some())?;
        let end_point = (input.first..=last).rev().find(|&j| points[j].is_some())?;
        let start = self.path.iter().position(|e| *e == Element::Point(start_point))?;
        let end = self.path.iter().position(|e| *e == Element::Point(end_point))?;
        let surface_pose = input.body_pose * input.surface.placement;
        let mut code = Code::NoWrap;
        let mut best: Option<(usize, Vector3<f64>, Vector3<f64>, f64)> = None;
        let mut least_change = f64::INFINITY;
        for p in start..end {
            let (a, b) = (self.path[p], self.path[p + 1]);
            if let (Element::Tangent { wrap: wa, .. }, Element::Tangent { wrap: wb, .. }) = (a, b) {
                if same_surface(wraps, wa, wb) {
                    continue; // another assignment's arc
                }
            }
            let (pa, pb) = (self.current(a, points, wraps), self.current(b, points, wraps));
            let outcome = input.surface.wrap_segment(&surface_pose, &pa, &pb, input.method, single_wrap);
            code = outcome.code();
            let to_body = |r: Vector3<f64>| input.surface.placement * Point3::from(r);
            match outcome {
                Outcome::Mandatory(t) => {
                    best = Some((p, to_body(t.r1).coords, to_body(t.r2).coords, t.arc));
                    break;
                }
                Outcome::Wrapped(Some(t)) => {
                    let (r1, r2) = (surface_pose * Point3::from(t.r1), surface_pose * Point3::from(t.r2));
                    let (ga, gb) = (self.ground(a, points, wraps), self.ground(b, points, wraps));
                    let change = (ga - r1.coords).norm() + t.arc + (gb - r2.coords).norm() - (ga - gb).norm();
                    if change < least_change {
                        least_change = change;
                        best = Some((p, to_body(t.r1).coords, to_body(t.r2).coords, t.arc));
                    }
                }
                _ => {}
            }
        }
        if let Some((p, r1, r2, arc)) = best {
            let tangents = &mut self.tangents[k];
            tangents.location = [r1, r2];
            tangents.arc = arc;
            self.path.insert(p + 1, Element::Tangent { wrap: k, second: false });
            self.path.insert(p + 2, Element::Tangent { wrap: k, second: true });
        }
        Some(code)
    }
}

fn same_surface(wraps: &[WrapInput], a: usize, b: usize) -> bool {
    std::ptr::eq(wraps[a].surface, wraps[b].surface)
}

/// OpenSim's wrap return codes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Code {
    /// No wrap.
    NoWrap,
    /// An endpoint inside the surface.
    Inside,
    /// Wrapped (optional).
    Wrapped,
    /// Wrapped (compulsory).
    Mandatory,
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Rotation3, Translation3, UnitQuaternion};
    use sinew_model::{Placement, Quadrant, WrapShape};

    fn v3(v: &serde_json::Value) -> Vector3<f64> {
        Vector3::new(v[0].as_f64().unwrap(), v[1].as_f64().unwrap(), v[2].as_f64().unwrap())
    }

    fn quadrant(q: &str) -> Quadrant {
        match q {
            "+x" | "x" => Quadrant::PosX,
            "-x" => Quadrant::NegX,
            "+y" | "y" => Quadrant::PosY,
            "-y" => Quadrant::NegY,
            "+z" | "z" => Quadrant::PosZ,
            "-z" => Quadrant::NegZ,
            _ => Quadrant::All,
        }
    }

    /// Runs cases in the format of the OpenSim-generated vectors; returns (worst error, failures).
    pub(crate) fn run_cases(cases: &[serde_json::Value], tolerance: f64) -> (f64, Vec<String>) {
        let mut worst = 0.0f64;
        let mut failures = Vec::new();
        for (n, case) in cases.iter().enumerate() {
            let points: Vec<Option<Vector3<f64>>> = case["points"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| p["active"].as_bool().unwrap().then(|| v3(&p["ground"])))
                .collect();
            let wrap_specs = case["wraps"].as_array().unwrap();
            let surfaces: Vec<Surface> = wrap_specs
                .iter()
                .map(|w| {
                    let shape = match w["kind"].as_str().unwrap() {
                        "sphere" => WrapShape::Sphere { radius: w["radius"].as_f64().unwrap() },
                        _ => WrapShape::Cylinder { radius: w["radius"].as_f64().unwrap(), length: w["length"].as_f64().unwrap() },
                    };
                    let r = v3(&w["xyz_body_rotation"]);
                    Surface {
                        body: None,
                        placement: Placement { translation: v3(&w["translation"]).into(), rotation_xyz: r.into() }.isometry(),
                        shape,
                        quadrant: quadrant(w["quadrant"].as_str().unwrap()),
                        active: w["active"].as_bool().unwrap(),
                    }
                })
                .collect();
            let inputs: Vec<WrapInput> = wrap_specs
                .iter()
                .zip(&surfaces)
                .map(|(w, surface)| {
                    let rows: Vec<Vector3<f64>> = w["frame_R_ground"].as_array().unwrap().iter().map(v3).collect();
                    let m = Matrix3::from_rows(&[rows[0].transpose(), rows[1].transpose(), rows[2].transpose()]);
                    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m));
                    let range = w["range"].as_array().unwrap();
                    let (r0, r1) = (range[0].as_i64().unwrap(), range[1].as_i64().unwrap());
                    WrapInput {
                        surface,
                        body_pose: Isometry3::from_parts(Translation3::from(v3(&w["frame_p_ground"])), rotation),
                        first: if r0 < 1 { 0 } else { r0 as usize - 1 },
                        last: if r1 < 1 { points.len() - 1 } else { r1 as usize - 1 },
                        method: WrapMethod::Hybrid,
                    }
                })
                .collect();
            let mut work = WrapWork::default();
            let length = work.apply(&points, &inputs);
            let expected = case["expected_length"].as_f64().unwrap();
            let error = (length - expected).abs();
            if !(error <= tolerance) {
                failures.push(format!("case {n} ({}): {length} vs {expected}", case["scenario"]));
            }
            if error.is_finite() {
                worst = worst.max(error);
            }
        }
        (worst, failures)
    }

    #[test]
    fn scratch_sphere_cylinder_vectors() {
        let Ok(text) = std::fs::read_to_string("/tmp/specs/path_sphere_cylinder_testvectors.json") else { return };
        let all: serde_json::Value = serde_json::from_str(&text).unwrap();
        let (worst, failures) = run_cases(all["cases"].as_array().unwrap(), 1e-9);
        eprintln!("worst {worst:e}, {} failures", failures.len());
        for f in failures.iter().take(15) {
            eprintln!("{f}");
        }
    }
}
