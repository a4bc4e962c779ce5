use super::*;

const PENGUIN: &str = r#"{
  "name": "mini",
  "joints": [
    {"name": "hip", "position": [0, 0.5, 0]},
    {"name": "neck", "position": [0, 1.0, 0], "limit": {"cone": 0.8}},
    {"name": "head", "position": [0, 1.2, 0.1]},
    {"name": "lfoot", "position": [0.2, 0, 0]},
    {"name": "rfoot", "position": [-0.2, 0, 0]}
  ],
  "bones": [["hip", "neck"], ["neck", "head"], ["hip", "lfoot"], ["rfoot", "hip"]],
  "root": "hip"
}"#;

fn err(json: &str) -> SkeletonError {
    Skeleton::from_json(json).unwrap_err()
}

fn doc(joints: &str, bones: &str) -> String {
    format!(r#"{{"joints": [{joints}], "bones": [{bones}]}}"#)
}

#[test]
fn parses_named_joints_bones_and_limits() {
    let s = Skeleton::from_json(PENGUIN).unwrap();
    assert_eq!(s.name(), "mini");
    assert_eq!(s.joint_count(), 5);
    assert_eq!(s.bone_count(), 4);
    assert_eq!(s.joint_index("head"), Some(2));
    assert_eq!(s.joint_index("tail"), None);
    assert_eq!(s.bones(), &[0, 1, 1, 2, 0, 3, 4, 0]);
    assert!((s.bone_length(1) - (0.04f64 + 0.01).sqrt()).abs() < 1e-12);
    assert_eq!(s.limit(1).unwrap().cone_angle(), 0.8);
    assert!(s.limit(0).is_none());
    assert_eq!(s.root(), 0);
    assert_eq!(s.rest_positions()[2], Vec3::new(0.0, 1.2, 0.1));
}

#[test]
fn root_defaults_to_first_joint_and_extra_top_level_fields_are_allowed() {
    let s = Skeleton::from_json(r#"{"joints":[{"name":"a","position":[0,0,0]},{"name":"b","position":[0,1,0]}],"bones":[["b","a"]],"comment":"x"}"#).unwrap();
    assert_eq!(s.root(), 0);
    assert_eq!(s.parent(1), Some(0));
    assert_eq!(s.parent_bones()[1], 0);
}

#[test]
fn order_puts_parents_before_children_for_every_root() {
    let mut s = Skeleton::from_json(PENGUIN).unwrap();
    for root in 0..s.joint_count() {
        s.set_root(root).unwrap();
        assert_eq!(s.order()[0] as usize, root);
        assert_eq!(s.parent(root), None);
        let mut seen = vec![false; s.joint_count()];
        for &j in s.order() {
            if let Some(p) = s.parent(j as usize) {
                assert!(seen[p], "root {root}: joint {j} before its parent {p}");
                let [a, c] = s.bone(s.parent_bones()[j as usize] as usize);
                assert!((a, c) == (p, j as usize) || (c, a) == (p, j as usize));
                assert_eq!(s.depth(j as usize), s.depth(p) + 1);
            }
            seen[j as usize] = true;
        }
        // Bones keep their document order and orientation whatever the root.
        assert_eq!(s.bones(), &[0, 1, 1, 2, 0, 3, 4, 0]);
    }
}

#[test]
fn subtrees_are_contiguous_and_follow_the_root() {
    let mut s = Skeleton::from_json(PENGUIN).unwrap();
    let mut sub: Vec<u32> = s.subtree(1).to_vec();
    sub.sort();
    assert_eq!(sub, vec![1, 2]);
    assert_eq!(s.subtree(0).len(), 5);
    s.set_root(2).unwrap();
    let mut sub: Vec<u32> = s.subtree(1).to_vec();
    sub.sort();
    assert_eq!(sub, vec![0, 1, 3, 4]);
    assert!(s.is_ancestor_or_self(2, 3));
    assert!(s.is_ancestor_or_self(1, 4));
    assert!(!s.is_ancestor_or_self(3, 1));
    let expected = s.bone_length(1) + s.bone_length(0) + s.bone_length(2);
    assert!((s.reach(3) - expected).abs() < 1e-12);
}

#[test]
fn set_root_out_of_range_changes_nothing() {
    let mut s = Skeleton::from_json(PENGUIN).unwrap();
    let order = s.order().to_vec();
    let e = s.set_root(9).unwrap_err();
    assert_eq!(e, SkeletonError::JointIndex { index: 9, count: 5 });
    assert_eq!(s.order(), &order[..]);
    assert_eq!(s.root(), 0);
}

#[test]
fn rejects_a_cycle_naming_its_joints() {
    let e = err(&doc(
        r#"{"name":"a","position":[0,0,0]},{"name":"b","position":[1,0,0]},{"name":"c","position":[0,1,0]},{"name":"d","position":[0,0,1]}"#,
        r#"["a","b"],["b","c"],["c","a"],["a","d"]"#,
    ));
    assert_eq!(e, SkeletonError::Cycle { joints: vec!["c".into(), "b".into(), "a".into(), "c".into()] });
    assert!(e.to_string().contains("cycle through 'c' → 'b' → 'a' → 'c'"), "{e}");
}

#[test]
fn rejects_disconnected_parts() {
    let e = err(&doc(
        r#"{"name":"a","position":[0,0,0]},{"name":"b","position":[1,0,0]},{"name":"c","position":[0,1,0]},{"name":"d","position":[0,0,1]}"#,
        r#"["a","b"],["c","d"]"#,
    ));
    assert_eq!(e, SkeletonError::Disconnected { joint: "c".into(), root: "a".into(), parts: 2 });
    assert!(e.to_string().contains("'c' is not connected to the root 'a'"));
}

#[test]
fn rejects_zero_length_and_nan_bones() {
    let e = err(&doc(r#"{"name":"a","position":[0,0,0]},{"name":"b","position":[0,0,0]}"#, r#"["a","b"]"#));
    assert!(matches!(e, SkeletonError::ZeroLengthBone { ref a, ref b, length, min } if a == "a" && b == "b" && length == 0.0 && min == Skeleton::MIN_BONE_LENGTH));
    assert!(e.to_string().contains("bone 'a'–'b' has zero length"));
    let nan = Skeleton::from_adjacency(&[0, 1, 0, 0], &[0.0, 0.0, 0.0, f32::NAN, 1.0, 0.0]).unwrap_err();
    assert_eq!(nan, SkeletonError::NonFinitePosition { joint: "j1".into() });
    let far = err(&doc(r#"{"name":"a","position":[0,0,0]},{"name":"b","position":[1e9,0,0]}"#, r#"["a","b"]"#));
    assert!(matches!(far, SkeletonError::PositionOutOfRange { .. }));
}

#[test]
fn rejects_duplicate_unknown_and_empty_names() {
    let e = err(&doc(r#"{"name":"a","position":[0,0,0]},{"name":"a","position":[0,1,0]}"#, r#"["a","a"]"#));
    assert_eq!(e, SkeletonError::DuplicateName("a".into()));
    let e = err(&doc(r#"{"name":"a","position":[0,0,0]},{"name":"b","position":[0,1,0]}"#, r#"["a","neck"]"#));
    assert_eq!(e.to_string(), "bone 0 ['a', 'neck'] names joint 'neck', which does not exist");
    let e = err(r#"{"joints":[{"name":"a","position":[0,0,0]},{"name":"b","position":[0,1,0]}],"bones":[["a","b"]],"root":"z"}"#);
    assert_eq!(e.to_string(), "the root names joint 'z', which does not exist");
    let e = err(&doc(r#"{"name":"","position":[0,0,0]},{"name":"b","position":[0,1,0]}"#, r#"["b",""]"#));
    assert_eq!(e, SkeletonError::EmptyName { index: 0 });
}

#[test]
fn rejects_self_and_repeated_bones() {
    let j = r#"{"name":"a","position":[0,0,0]},{"name":"b","position":[0,1,0]}"#;
    assert_eq!(err(&doc(j, r#"["a","a"],["a","b"]"#)), SkeletonError::SelfBone { joint: "a".into() });
    assert_eq!(err(&doc(j, r#"["a","b"],["b","a"]"#)), SkeletonError::DuplicateBone { a: "b".into(), b: "a".into() });
}

#[test]
fn rejects_empty_and_absurd_sizes() {
    assert_eq!(err(r#"{"joints":[],"bones":[]}"#), SkeletonError::Empty);
    assert_eq!(err(&doc(r#"{"name":"a","position":[0,0,0]},{"name":"b","position":[0,1,0]}"#, "")), SkeletonError::Empty);
    let n = Skeleton::MAX_JOINTS + 1;
    let e = Skeleton::from_adjacency(&[], &vec![0.0; 3 * n]).unwrap_err();
    assert_eq!(e, SkeletonError::TooManyJoints { count: n, max: Skeleton::MAX_JOINTS });
}

#[test]
fn rejects_bad_limits_and_bad_json() {
    let e = err(&doc(r#"{"name":"a","position":[0,0,0],"limit":{"cone":-1}},{"name":"b","position":[0,1,0]}"#, r#"["a","b"]"#));
    assert!(e.to_string().starts_with("joint 'a' has an invalid limit: cone must be an angle in (0, π]"), "{e}");
    let e = err(&doc(r#"{"name":"a","position":[0,0,0],"limit":{}},{"name":"b","position":[0,1,0]}"#, r#"["a","b"]"#));
    assert!(e.to_string().ends_with("a limit needs \"cone\" and/or \"twist\" (radians), or a \"hinge\""), "{e}");
    let e = err(&doc(r#"{"name":"a","position":[0,0,0],"limit":{"twist":4}},{"name":"b","position":[0,1,0]}"#, r#"["a","b"]"#));
    assert!(e.to_string().contains("twist must be an angle in [0, π]"), "{e}");
    let s = Skeleton::from_json(&doc(r#"{"name":"a","position":[0,0,0],"limit":{"twist":0.5}},{"name":"b","position":[0,1,0]}"#, r#"["a","b"]"#)).unwrap();
    assert_eq!(s.limit(0).unwrap().twist_angle(), Some(0.5));
    assert_eq!(s.limit(0).unwrap().cone_angle(), std::f64::consts::PI);
    let e = err(r#"{"joints":[{"name":"a","positon":[0,0,0]}],"bones":[]}"#);
    assert!(matches!(e, SkeletonError::Json(ref m) if m.message.contains("unknown field `positon`") && m.line == 1), "{e}");
    let e = err("{\"joints\": [");
    assert!(e.to_string().starts_with("invalid skeleton document: EOF"), "{e}");
}

#[test]
fn adjacency_builds_oriented_bones_and_checks_sizes() {
    // 0 - 1 symmetric, 2 -> 1 only: bones (0,1) and (2,1).
    let adjacency = [0, 1, 0, 1, 0, 0, 0, 1, 0];
    let s = Skeleton::from_adjacency(&adjacency, &[0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0]).unwrap();
    assert_eq!(s.bones(), &[0, 1, 2, 1]);
    assert_eq!(s.joint_names(), &["j0", "j1", "j2"]);
    assert_eq!(s.root(), 0);
    assert_eq!(
        Skeleton::from_adjacency(&[0, 1, 1], &[0.0; 6]).unwrap_err(),
        SkeletonError::AdjacencySize { joints: 2, entries: 3 }
    );
    assert_eq!(Skeleton::from_adjacency(&[0; 4], &[0.0; 7]).unwrap_err(), SkeletonError::PositionsLength { len: 7 });
    assert_eq!(Skeleton::from_adjacency(&[1, 1, 0, 0], &[0.0, 0.0, 0.0, 0.0, 1.0, 0.0]).unwrap_err(), SkeletonError::SelfBone { joint: "j0".into() });
}

#[test]
fn adjacency_orientations_are_right_in_all_eight_octants() {
    // A star: joint 0 at (1, 2, 3), joint k+1 in octant k. Each bone's spherical angles must
    // give back the bone vector, whatever the signs of x, y and z.
    let centre = [1.0f32, 2.0, 3.0];
    let mut positions = centre.to_vec();
    let n = 9;
    let mut adjacency = vec![0u8; n * n];
    for k in 0..8 {
        let s = |bit: usize| if k & bit == 0 { 1.0 } else { -1.0 };
        positions.extend_from_slice(&[centre[0] + 0.4 * s(1), centre[1] + 0.25 * s(2), centre[2] + 0.7 * s(4)]);
        adjacency[k + 1] = 1;
    }
    let s = Skeleton::from_adjacency(&adjacency, &positions).unwrap();
    for b in 0..8 {
        let [a, c] = s.bone(b);
        let v = s.rest_positions_f64()[c] - s.rest_positions_f64()[a];
        let sph = s.bone_spherical(b);
        assert!((sph.r - s.bone_length(b)).abs() < 1e-12);
        assert!(sph.to_vector().distance(v) < 1e-9, "octant {b}: {:?} -> {:?} vs {v:?}", sph, sph.to_vector());
        assert_eq!(sph.phi > 0.0, v.x > 0.0, "octant {b}");
        assert_eq!(sph.theta > std::f64::consts::FRAC_PI_2, v.y < 0.0, "octant {b}");
    }
}

#[test]
fn a_leading_byte_order_mark_is_ignored() {
    let s = Skeleton::from_json(&format!("\u{feff}{PENGUIN}")).unwrap();
    assert_eq!((s.joint_count(), s.bone_count(), s.name()), (5, 4, "mini"));
}

#[test]
fn a_bone_of_other_than_two_names_is_reported_as_such() {
    let j = r#"{"name":"a","position":[0,0,0]},{"name":"b","position":[0,1,0]},{"name":"c","position":[0,2,0]}"#;
    let e = err(&doc(j, r#"["a","b"],["b","c"],["a"],["a","b","c"]"#));
    assert_eq!(e, SkeletonError::BoneArity { bone: 2, count: 1 });
    assert_eq!(e.to_string(), "bone 2 lists 1 joint; a bone is a pair [parent, child]");
    let e = err(&doc(j, r#"["a","b"],["b","c"],["a","b","c"]"#));
    assert_eq!(e.to_string(), "bone 2 lists 3 joints; a bone is a pair [parent, child]");
    assert_eq!(err(&doc(j, r#"[]"#)).to_string(), "bone 0 lists no joints; a bone is a pair [parent, child]");
}

#[test]
fn joint_names_must_be_short_and_printable() {
    let named = |name: &str| doc(&format!(r#"{{"name":"a","position":[0,0,0]}},{{"name":{},"position":[0,1,0]}}"#, serde_json::json!(name)), r#"["a","a"]"#);
    let longest = "é".repeat(Skeleton::MAX_NAME_CHARS);
    // Counted in characters, not bytes: 256 two-byte letters are allowed (the bone fails next).
    assert_eq!(err(&named(&longest)), SkeletonError::SelfBone { joint: "a".into() });
    let e = err(&named(&format!("{longest}x")));
    assert_eq!(e.to_string(), "joint 1's name ('éééééééééééééééé…') has 257 characters; a joint name may have at most 256");
    let e = err(&named("left\nfoot"));
    assert_eq!(e, SkeletonError::ControlInName { index: 1, name: "left\nfoot".into(), code: 10 });
    assert_eq!(e.to_string(), "joint 1's name 'left\\nfoot' holds a control character (U+000A); names must be printable");
    assert!(err(&named("nul\u{0}")).to_string().contains("(U+0000)"));
    assert_eq!(err(&named("")), SkeletonError::EmptyName { index: 1 });
    // Spaces and letters of any script stay allowed.
    assert_eq!(err(&named("pied gauche ü")), SkeletonError::SelfBone { joint: "a".into() });
}

#[test]
fn limit_values_print_readably() {
    let e = err(&doc(r#"{"name":"a","position":[0,0,0],"limit":{"cone":1e300}},{"name":"b","position":[0,1,0]}"#, r#"["a","b"]"#));
    assert_eq!(e.to_string(), "joint 'a' has an invalid limit: cone must be an angle in (0, π] radians, got 1e300");
    assert_eq!(std::error::Error::source(&e).map(|s| s.to_string()), Some("cone must be an angle in (0, π] radians, got 1e300".into()));
}
