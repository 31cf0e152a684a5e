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
    let mut rng = ossa_model::random::Rng::new(7);
    for f in 0..motion.frames() {
        let q = motion.pose_mut(f);
        for c in &mut q[start..start + 3] {
            *c += (rng.next_f64() * 2.0 - 1.0) * 0.0005 * h;
        }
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
    let before = WorldPositions::of(s, &motion);
    for (name, w) in [("before", &before), ("after", &after)] {
        let mut worst = (0.0f32, 0, 0);
        for f in 1..w.frames() {
            for b in 0..w.bones {
                let d = (w.at(f, b) - w.at(f - 1, b)).length();
                if d > worst.0 {
                    worst = (d, f, b);
                }
            }
        }
        println!(
            "{name}: largest jump {:.4} H at frame {} bone {}",
            worst.0 as f64 / h,
            worst.1,
            s.bones()[worst.2].name
        );
        let f = worst.1;
        for g in f.saturating_sub(3)..(f + 3).min(w.frames()) {
            println!(
                "   {g}: before {:.4} after {:.4}  root {:?}",
                (before.at(g, worst.2) - before.at(g.max(1) - 1, worst.2)).length() as f64 / h,
                (after.at(g, worst.2) - after.at(g.max(1) - 1, worst.2)).length() as f64 / h,
                r.output.root_correction[g]
            );
        }
    }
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
