//! Runs FK of a 128-bone rig N times (for instruction counting with callgrind).
fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1000);
    let s = ossa_model::rigs::tentacle();
    let q = s.rest_pose();
    let mut world = vec![glam::Affine3A::IDENTITY; s.len()];
    for _ in 0..n {
        ossa_model::fk::forward(
            &s,
            std::hint::black_box(&q),
            glam::Affine3A::IDENTITY,
            &mut world,
        );
    }
    println!("{:?}", world[s.len() - 1].translation);
}
