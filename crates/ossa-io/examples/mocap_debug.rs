//! Temporary debugging of cleanup.
#![allow(clippy::unwrap_used, missing_docs)]
use ossa_model::mocap::*;
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let doc = ossa_io::load_document(&path).unwrap();
    let s = &doc.skeleton;
    let h = skeleton_height(s);
    let clip = doc.clip.as_ref().unwrap();
    let mut motion = MotionFrames::from_clip(clip, &doc.pose);
    let feet = find_feet(s);
    let travel = travel_joint(s, &motion, feet[0].bone).unwrap();
    let start = s.layout().bone_dofs(travel).start;
    for f in 0..motion.frames() {
        let q = motion.pose_mut(f);
        q[start] *= 0.9;
        q[start + 2] *= 0.9;
    }
    let t = std::time::Instant::now();
    let r = clean(
        s,
        &motion,
        &feet,
        None,
        PlantSettings::default(),
        CleanupSettings::default(),
    )
    .unwrap();
    println!("height {h}, took {:?}", t.elapsed());
    let after = WorldPositions::of(s, &r.output.motion);
    for (i, p) in r.plants.iter().enumerate() {
        let target = r.output.targets[i];
        let worst = p
            .frames()
            .map(|f| (after.at(f, p.foot) - target).length())
            .fold(0.0f32, f32::max);
        println!(
            "plant {i} {} {}..={} drift {:.4} -> {:.4} H, off target {:.4} H",
            feet.iter().find(|f| f.bone == p.foot).unwrap().name,
            p.start,
            p.end,
            r.before.drift[i] / h,
            r.after.drift[i] / h,
            worst as f64 / h
        );
        if std::env::args().nth(2).as_deref() == Some(&i.to_string()) {
            for f in p.frames() {
                println!(
                    "  {f}: {:?} root {:?}",
                    after.at(f, p.foot) - target,
                    r.output.root_correction[f]
                );
            }
        }
    }
}
