use sinew::model::embedded;
use sinew::path::PathSet;
fn main() {
    let base = embedded::default_model();
    for variant in 0..4 {
        let mut model = base.clone();
        let m = model.muscles.iter().position(|x| x.name == "FCU").unwrap();
        match variant {
            1 => { model.muscles[m].path.wraps.remove(1); }
            2 => { model.muscles[m].path.wraps.remove(0); }
            3 => { model.muscles[m].path.wraps.clear(); }
            _ => {}
        }
        let paths = PathSet::new(&model).unwrap();
        let sk = paths.skeleton();
        let mut q: Vec<f64> = sk.free_coordinates().iter().map(|&i| model.coordinates[i].default_value).collect();
        q[4] = 0.0;
        let mut st = sk.new_state();
        let mut res = paths.new_results();
        for j in [1usize, 3] {
            let eval = |q: &[f64], st: &mut sinew::model::KinematicState, res: &mut Vec<sinew::path::PathResult>| { sk.update(q, st); paths.evaluate(st, m, &mut res[m]); (res[m].length, res[m].moment_arms[j], res[m].nodes.len()) };
            let (l0, r0, nodes) = eval(&q, &mut st, &mut res);
            let h = 1e-6;
            let mut qp = q.clone(); qp[j] += h; let mut qm = q.clone(); qm[j] -= h;
            let (lp, _, _) = eval(&qp, &mut st, &mut res); let (lm, _, _) = eval(&qm, &mut st, &mut res);
            println!("variant {variant} coord {j}: nodes {nodes} L {l0:.6} analytic {r0:.6} fd {:.6}", -(lp - lm) / (2.0 * h));
        }
    }
}
