use super::*;
use crate::ik::Rig;

const PENGUIN: &str = include_str!("../../../public/characters/penguin.json");

fn penguin() -> (Rig, serde_json::Value) {
    let file: serde_json::Value = serde_json::from_str(PENGUIN).unwrap();
    (Rig::from_json(&file["skeleton"].to_string()).unwrap(), file["gait"].clone())
}

#[test]
fn a_gait_document_with_a_leading_byte_order_mark_is_read() {
    let (mut rig, gait) = penguin();
    let doc = GaitDoc::from_json(&format!("\u{feff}{gait}")).unwrap();
    assert_eq!(doc, GaitDoc::from_json(&gait.to_string()).unwrap());
    let mut g = Gait::new(&mut rig, &doc).unwrap();
    g.walk(&mut rig).unwrap();
    g.finish(&mut rig).unwrap();
    assert_eq!(g.state(&rig).steps, 1);
}

#[test]
fn bad_gait_documents_name_the_place_and_the_value() {
    let e = GaitDoc::from_json("{\"leftFoot\": \"footL\",\n \"head\": 3}").unwrap_err();
    assert!(matches!(e, GaitError::Json(ref j) if j.line == 2), "{e:?}");
    assert!(e.to_string().starts_with("gait: invalid type: integer `3`, expected a string at line 2"), "{e}");
    let (mut rig, gait) = penguin();
    let mut doc = GaitDoc::from_json(&gait.to_string()).unwrap();
    doc.step_seconds = Some(1e300);
    let e = Gait::new(&mut rig, &doc).unwrap_err();
    assert_eq!(e.to_string(), "gait: stepSeconds must be a finite number in [0.05, 60], got 1e300");
    doc.step_seconds = None;
    let mut g = Gait::new(&mut rig, &doc).unwrap();
    let e = g.turn(&mut rig, f64::NAN).unwrap_err();
    assert!(e.to_string().starts_with("gait: turn angle must be a finite number in [-12.566370614359172, 12.566370614359172], got NaN"), "{e}");
}
