use sinew_model::{embedded, Skeleton};
use nalgebra::Point3;
fn main() {
    let model = embedded::default_model();
    let sk = Skeleton::new(&model).unwrap();
    let names: Vec<String> = sk.free_coordinates().iter().map(|&i| model.coordinates[i].name.clone()).collect();
    println!("{names:?} defaults {:?}", sk.free_coordinates().iter().map(|&i| model.coordinates[i].default_value.to_degrees()).collect::<Vec<_>>());
    println!("ranges {:?}", sk.free_coordinates().iter().map(|&i| [model.coordinates[i].range[0].to_degrees(), model.coordinates[i].range[1].to_degrees()]).collect::<Vec<_>>());
    let hand = model.body_index("hand").unwrap();
    let hum = model.body_index("humerus").unwrap();
    let args: Vec<f64> = std::env::args().skip(1).map(|a| a.parse::<f64>().unwrap().to_radians()).collect();
    let mut st = sk.new_state();
    sk.update(&args, &mut st);
    let p = st.poses[hand] * Point3::from(nalgebra::Vector3::from(model.bodies[hand].mass_center));
    println!("hand com {:.3?} shoulder {:.3?}", p.coords, st.poses[hum].translation.vector);
}
