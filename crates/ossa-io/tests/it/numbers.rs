//! Issue 23 ("Smaller"): text that is not a number is "not a number"; NaN and infinities are
//! "not a finite number" (pose files and BVH).

use ossa_io::bvh::{ParseError, parse_document};
use ossa_io::pose::{PoseError, apply_text};
use ossa_model::rigs;

#[test]
fn pose_files_tell_text_from_non_finite_numbers() {
    let s = rigs::humanoid();
    let err = |value: &str| {
        let text = format!("{{\"dofs\": {{\"spine.x\": {value}}}}}");
        apply_text(&s, &text, &mut s.rest_pose()).unwrap_err()
    };
    for text in ["\"abc\"", "true", "null", "[1]"] {
        let e = err(text);
        assert!(matches!(e, PoseError::NotANumber { .. }), "{text}: {e}");
        assert!(e.to_string().ends_with("is not a number"), "{e}");
    }
    for text in ["\"NaN\"", "\"inf\"", "\"-infinity\""] {
        let e = err(text);
        assert!(matches!(e, PoseError::NotFinite { .. }), "{text}: {e}");
        assert!(e.to_string().ends_with("is not a finite number"), "{e}");
    }
    let mut q = s.rest_pose();
    apply_text(&s, "{\"dofs\": {\"spine.x\": \"0.25\"}}", &mut q).unwrap();
    assert_eq!(q[s.layout().index("spine.x").unwrap()], 0.25);
}

#[test]
fn bvh_numbers_tell_text_from_non_finite_numbers() {
    let file = |value: &str| {
        format!(
            "HIERARCHY\nROOT hip\n{{\n OFFSET 0 {value} 0\n CHANNELS 3 Zrotation Xrotation Yrotation\n End Site\n {{\n  OFFSET 0 1 0\n }}\n}}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0 0 0\n"
        )
    };
    let e = parse_document(&file("abc"), "x", None)
        .map(|_| ())
        .unwrap_err();
    assert!(matches!(e, ParseError::NotANumber { line: 4, .. }), "{e}");
    assert!(e.to_string().ends_with("'abc' is not a number"), "{e}");
    for word in ["nan", "inf", "-inf"] {
        let e = parse_document(&file(word), "x", None)
            .map(|_| ())
            .unwrap_err();
        assert!(matches!(e, ParseError::NotFinite { line: 4, .. }), "{e}");
        assert!(e.to_string().ends_with("is not a finite number"), "{e}");
    }
}
