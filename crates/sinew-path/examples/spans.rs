use sinew_model::embedded;
use sinew_path::PathSet;
fn halton(mut index: usize, base: usize) -> f64 {
    let (mut value, mut scale) = (0.0, 1.0);
    while index > 0 { scale /= base as f64; value += scale * (index % base) as f64; index /= base; }
    value
}
fn main() {
    let model = embedded::default_model();
    let paths = PathSet::new(&model).unwrap();
    let sk = paths.skeleton();
    let free = sk.free_coordinates().to_vec();
    let ranges: Vec<[f64; 2]> = free.iter().map(|&c| model.coordinates[c].range).collect();
    println!("{:?}", free.iter().map(|&c| (&model.coordinates[c].name, model.coordinates[c].range)).collect::<Vec<_>>());
    let mut state = sk.new_state();
    let mut results = paths.new_results();
    let primes = [2, 3, 5, 7, 11, 13, 17];
    let n = 400;
    let mut maxr = vec![vec![0.0f64; 7]; 50];
    let mut lens = vec![vec![]; 50];
    let t = std::time::Instant::now();
    for s in 1..=n {
        let pose: Vec<f64> = (0..7).map(|d| ranges[d][0] + (ranges[d][1] - ranges[d][0]) * halton(s, primes[d])).collect();
        sk.update(&pose, &mut state);
        paths.evaluate_all(&state, &mut results);
        for m in 0..50 { lens[m].push(results[m].length); for j in 0..7 { maxr[m][j] = maxr[m][j].max(results[m].moment_arms[j].abs()); } }
    }
    println!("{:?} per pose", t.elapsed() / n as u32);
    for m in 0..50 {
        let mut l = lens[m].clone(); l.sort_by(f64::total_cmp);
        let med = l[l.len()/2];
        let bogus = l.iter().filter(|&&x| (x - med).abs() > 0.5 * med).count();
        let span: Vec<usize> = (0..7).filter(|&j| maxr[m][j] > 1e-6).collect();
        println!("{:8} span {:?} min {:.3} med {:.3} max {:.3} far {}", paths.names()[m], span, l[0], med, l[l.len()-1], bogus);
    }
}
