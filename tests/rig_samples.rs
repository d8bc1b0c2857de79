//! Rig inference on the samples in `tests/data/samples`: `figure.quickdraw.ndjson` gives the labels and joints
//! of `figure.quickdraw.expected.json` (joints within 10% of the torso length).

use glam::DVec2;
use motion_doodles::import::{from_file, Options};
use motion_doodles::rig::{infer, Joint, LinkRole, RigOptions};
use std::path::PathBuf;

fn samples() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/samples")
}

#[test]
fn quickdraw_figure_matches_expected() {
    let sketch = from_file(&samples().join("figure.quickdraw.ndjson"), &Options::default()).unwrap();
    let rig = infer(&sketch, &RigOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let expected: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(samples().join("figure.quickdraw.expected.json")).unwrap(),
    )
    .unwrap();
    for (stroke, label) in expected["labels"].as_object().unwrap() {
        let stroke: usize = stroke.parse().unwrap();
        let role = LinkRole::from_label(label.as_str().unwrap()).unwrap();
        assert_eq!(rig.link(role).stroke, stroke, "{role}");
    }
    let torso = rig.joints[Joint::Hip].distance(rig.joints[Joint::Neck]);
    for (name, xy) in expected["joints"].as_object().unwrap() {
        let j = Joint::from_name(name).unwrap();
        let want = DVec2::new(xy[0].as_f64().unwrap(), xy[1].as_f64().unwrap());
        let err = rig.joints[j].distance(want);
        println!("{name:>9}: got {:.1} want {want:.1}: {:.1}% of torso", rig.joints[j], 100.0 * err / torso);
        assert!(err < 0.1 * torso, "{name}: {} vs {want} ({err:.1} px, torso {torso:.1})", rig.joints[j]);
    }
}
