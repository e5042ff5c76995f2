use sinew::model::embedded;
use sinew::path::PathSet;
fn main() {
    let model = embedded::default_model();
    let paths = PathSet::new(&model).unwrap();
    let sk = paths.skeleton();
    let free_names: Vec<String> = sk.free_coordinates().iter().map(|&i| model.coordinates[i].name.clone()).collect();
    let defaults: Vec<f64> = sk.free_coordinates().iter().map(|&i| model.coordinates[i].default_value).collect();
    let cases = [("FCU","elbow_flexion",0.0,None),("FCU","elbow_flexion",0.001,None),("FCU","elbow_flexion",-0.001,None),("ECRL","elbow_flexion",0.0,None),("TMIN","shoulder_elv",41.538461538,None),("TRIlong","shoulder_elv",83.076923,None),("DELT1","shoulder_rot",-45.0,None),
      ("TMIN","shoulder_rot",-3.4615385,None),("INFSP","shoulder_rot",24.230769,None),("SUP","pro_sup",-34.615385,Some(85.0)),("SUP","pro_sup",20.769231,Some(85.0)),("SUP","pro_sup",48.461538,Some(85.0))];
    let mut st = sk.new_state();
    let mut res = paths.new_results();
    for (m, c, deg, elbow) in cases {
        let mi = paths.names().iter().position(|n| n == m).unwrap();
        let j = free_names.iter().position(|n| n == c).unwrap();
        let mut q = defaults.clone();
        if let Some(e) = elbow { q[3] = f64::to_radians(e); } else if c != "elbow_flexion" { q[4] = 0.0; }
        q[j] = f64::to_radians(deg);
        let eval = |q: &[f64], st: &mut sinew::model::KinematicState, res: &mut Vec<sinew::path::PathResult>| { sk.update(q, st); paths.evaluate(st, mi, &mut res[mi]); (res[mi].length, res[mi].moment_arms[j]) };
        let (l0, r0) = eval(&q, &mut st, &mut res);
        let mut fd = vec![];
        for h in [1e-5, 1e-7] {
            let mut qp = q.clone(); qp[j] += h; let mut qm = q.clone(); qm[j] -= h;
            let (lp, _) = eval(&qp, &mut st, &mut res); let (lm, _) = eval(&qm, &mut st, &mut res);
            fd.push((-(lp - lm) / (2.0*h), -(lp - l0)/h, -(l0 - lm)/h));
        }
        println!("{m} {c} {deg}: L {l0:.6} analytic {r0:.6} fd(1e-5) c/r/l {:.6} {:.6} {:.6}  fd(1e-7) {:.6} {:.6} {:.6}", fd[0].0, fd[0].1, fd[0].2, fd[1].0, fd[1].1, fd[1].2);
    }
}
