//! Issue 23 item 26 (files): the 10^6-frame limit is one check at load, typed, for BVH as for
//! project files, and a project is never written that could not be read back.

use ossa_io::bvh::{ParseError, parse_document};
use ossa_model::animation::MAX_FRAMES;

/// A one-joint BVH of `frames` frames at 120 fps.
fn bvh(frames: usize) -> String {
    let mut text = String::from(
        "HIERARCHY\nROOT hip\n{\n OFFSET 0 0 0\n CHANNELS 3 Zrotation Xrotation Yrotation\n End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\n",
    );
    text.push_str(&format!("Frames: {frames}\nFrame Time: 0.008333333\n"));
    text.reserve(frames * 6);
    for _ in 0..frames {
        text.push_str("0 0 0\n");
    }
    text
}

#[test]
fn a_bvh_of_one_frame_more_than_the_limit_is_refused_on_load() {
    let err = parse_document(&bvh(MAX_FRAMES + 1), "long", None)
        .map(|_| ())
        .unwrap_err();
    match &err {
        ParseError::TooManyFrames { line, frames, .. } => {
            assert_eq!((*line, *frames), (12, MAX_FRAMES + 1));
        }
        other => panic!("{other}"),
    }
    let text = err.to_string();
    assert!(
        text.contains("line 12") && text.contains("1000000"),
        "{text}"
    );
}

#[test]
fn a_bvh_at_the_limit_loads_and_its_clip_can_be_written() {
    let doc = parse_document(&bvh(MAX_FRAMES), "at_limit", None).unwrap();
    let clip = doc.clip.as_ref().unwrap();
    assert_eq!(clip.frame_count().unwrap(), MAX_FRAMES);
    // The project writer accepts what the loader accepted …
    let dir = std::env::temp_dir().join(format!("ossa-frame-limit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("at_limit.ossa");
    ossa_io::project::save(&doc, &path).unwrap();
    // … and refuses a clip one frame longer, writing nothing.
    let mut longer = doc.clone();
    let c = longer.clip.as_mut().unwrap();
    c.duration += 1.0 / c.frame_rate;
    let refused = dir.join("longer.ossa");
    let err = ossa_io::project::save(&longer, &refused).unwrap_err();
    assert!(
        err.message.contains("more than the limit"),
        "{}",
        err.message
    );
    assert!(!refused.exists(), "nothing is written");
    std::fs::remove_dir_all(&dir).ok();
}
