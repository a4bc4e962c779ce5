//! The layout of every array that crosses the WASM boundary, defined once, by name.
//!
//! Each layout is a module of offsets (`gait_state::HEAD` is where the head's x lies; a field
//! of width 3 holds x, y, z) and `LEN`; each code set is a module of the numbers a buffer or a
//! call uses for an enum. The Raw* types write and read through these names only, and
//! TypeScript reads web/src/generated/layout.ts, which the test below renders from the
//! same definitions (with the shared limits of [`crate::limits`]) and fails when that file is
//! stale; regenerate it with
//! `SKEG_WRITE_LAYOUT=1 cargo test --manifest-path rust/Cargo.toml --lib layout`.

/// Defines a field's offset as the previous offset plus the previous width, then `LEN`.
macro_rules! offsets {
    ($at:expr;) => {
        /// Number of elements.
        pub const LEN: usize = $at;
    };
    ($at:expr; $(#[doc = $doc:literal])* $field:ident [$width:literal] $(, $($rest:tt)*)?) => {
        $(#[doc = $doc])*
        pub const $field: usize = $at;
        offsets!($field + $width; $($($rest)*)?);
    };
}

/// Defines each layout as a module of offsets and lists them all in [`LAYOUTS`].
macro_rules! layouts {
    ($( $(#[doc = $doc:literal])* $module:ident / $ts:ident : $elem:literal { $( $(#[doc = $fdoc:literal])* $field:ident [$width:literal] ),+ $(,)? } )*) => {
        $(
            $(#[doc = $doc])*
            pub mod $module {
                offsets!(0; $( $(#[doc = $fdoc])* $field [$width] ),+);
            }
        )*

        /// Every layout, for the TypeScript renderer.
        #[cfg(test)]
        const LAYOUTS: &[Layout] = &[$(
            Layout {
                module: stringify!($module),
                name: stringify!($ts),
                doc: concat!($($doc, "\n"),*),
                elem: $elem,
                len: $module::LEN,
                fields: &[$( Entry { name: stringify!($field), value: $module::$field, width: $width, doc: concat!($($fdoc, "\n"),*) } ),+],
            },
        )*];
    };
}

/// Defines each code set as a module of `u32` constants and lists them all in [`CODES`].
macro_rules! codes {
    ($( $(#[doc = $doc:literal])* $module:ident / $ts:ident { $( $(#[doc = $fdoc:literal])* $name:ident = $value:literal ),+ $(,)? } )*) => {
        $(
            $(#[doc = $doc])*
            pub mod $module {
                $( $(#[doc = $fdoc])* pub const $name: u32 = $value; )+
            }
        )*

        /// Every code set, for the TypeScript renderer.
        #[cfg(test)]
        const CODES: &[Layout] = &[$(
            Layout {
                module: stringify!($module),
                name: stringify!($ts),
                doc: concat!($($doc, "\n"),*),
                elem: "u32",
                len: 0,
                fields: &[$( Entry { name: stringify!($name), value: $module::$name as usize, width: 1, doc: concat!($($fdoc, "\n"),*) } ),+],
            },
        )*];
    };
}

/// A layout or a code set, as the renderer sees it.
#[cfg(test)]
struct Layout {
    /// The Rust module (`gait_state`) and the TypeScript name (`GAIT_STATE`).
    module: &'static str,
    name: &'static str,
    doc: &'static str,
    /// The element type (a layout) or "u32" (a code set).
    elem: &'static str,
    /// Elements in the array; 0 for a code set.
    len: usize,
    fields: &'static [Entry],
}

/// One field of a layout (offset and width) or one code of a set (value, width 1).
#[cfg(test)]
struct Entry {
    name: &'static str,
    value: usize,
    width: usize,
    doc: &'static str,
}

layouts! {
    /// The walk's state, `RawGait.statePtr` / `stateLen`, refreshed by every call
    /// that moves the walk.
    gait_state / GAIT_STATE: "f64" {
        /// The phase, a [`super::gait_phase`] code.
        PHASE[1],
        /// 0 to 1 through the phase.
        PROGRESS[1],
        /// Radians from +z towards +x.
        HEADING[1],
        /// Steps completed.
        STEPS[1],
        /// Steps queued behind the current one (0 or 1).
        PENDING[1],
        /// Presses dropped while a step was already queued.
        DROPPED[1],
        /// 1 while walking continuously, else 0.
        WALKING[1],
        /// The supporting foot, a [`super::gait_support`] code.
        SUPPORT[1],
        /// The head joint: x, y, z (metres, model space).
        HEAD[3],
        /// Largest dip of the head below its height at a step's start, metres.
        MAX_DIP[1],
        /// Largest distance of a foot from its rail at a step's end, metres.
        MAX_RAIL_ERROR[1],
        /// A point on the left foot's rail: x, y, z (metres).
        RAIL_LEFT[3],
        /// A point on the right foot's rail: x, y, z (metres).
        RAIL_RIGHT[3],
        /// The rails' common direction: x, y, z (unit vector).
        RAIL_DIRECTION[3],
    }

    /// The walk's joints (joint indices): `RawGait.joints()`.
    gait_joints / GAIT_JOINTS: "u32" {
        /// The left foot.
        LEFT_FOOT[1],
        /// The right foot.
        RIGHT_FOOT[1],
        /// The head.
        HEAD[1],
    }

    /// The solver settings, `RawRig.settings()`, and the order of the arguments of
    /// `RawRig.setSettings`.
    solver_settings / SOLVER_SETTINGS: "f64" {
        /// Largest joint rotation per step, radians.
        STEP_ANGLE[1],
        /// Far targets are taken at most this far per iteration, metres.
        TARGET_STEP[1],
        /// Damping λ = max(dampingMin, dampingGain × |error|).
        DAMPING_GAIN[1],
        /// Metres.
        DAMPING_MIN[1],
        /// Pull towards the rest pose in the goals' null space, per iteration.
        REST_GAIN[1],
    }

    /// The last grid, `RawBody.gridStats()`.
    grid_stats / GRID_STATS: "f32" {
        /// Cells along x, y, z.
        CELLS[3],
        /// Cell size, metres.
        CELL_SIZE[1],
        /// Bricks in the grid box.
        BRICKS[1],
        /// Bricks some source's support reaches.
        TOUCHED[1],
        /// Bricks whose field was evaluated (not skipped by the bound).
        EVALUATED[1],
    }

    /// One part of a mesh made in parts, `RawBody.partRange(p)`.
    part_range / PART_RANGE: "u32" {
        /// The part's first vertex.
        FIRST_VERTEX[1],
        /// Its vertex count.
        VERTICES[1],
        /// Its first triangle.
        FIRST_TRIANGLE[1],
        /// Its triangle count.
        TRIANGLES[1],
    }
}

codes! {
    /// The walk's phase, in [`super::gait_state::PHASE`].
    gait_phase / GAIT_PHASE {
        /// Both feet down, not walking.
        STANDING = 0,
        /// A foot moves along its arc.
        SWING = 1,
        /// The weight shifts to the foot that landed.
        SHIFT = 2,
    }

    /// The supporting foot, in [`super::gait_state::SUPPORT`].
    gait_support / GAIT_SUPPORT {
        /// The left foot.
        LEFT = 0,
        /// The right foot.
        RIGHT = 1,
    }

    /// A goal's kind, the last argument of `RawRig.setGoal`.
    goal_kind / GOAL_KIND {
        /// The joint's coordinates equal the target's.
        EQUALITY = 0,
        /// Each selected coordinate ≥ the target's.
        AT_LEAST = 1,
        /// Each selected coordinate ≤ the target's.
        AT_MOST = 2,
    }

    /// How a solve ended, returned by `RawRig.solve`.
    solve_status / SOLVE_STATUS {
        /// Every goal within tolerance.
        CONVERGED = 0,
        /// No more progress.
        STALLED = 1,
        /// Some goal is out of reach.
        UNREACHABLE = 2,
        /// Out of steps.
        MAX_STEPS = 3,
    }
}

#[cfg(test)]
/// A doc string as a JSDoc block at `indent` (nothing for an empty doc), Rust names turned
/// into their TypeScript names (`gait_state::PHASE` → `GAIT_STATE.PHASE`).
fn jsdoc(out: &mut String, doc: &str, indent: &str) {
    let mut text = doc.lines().map(str::trim).collect::<Vec<_>>().join(" ").replace("[`super::", "[`").replace("[`", "`").replace("`]", "`");
    for set in LAYOUTS.iter().chain(CODES) {
        text = text.replace(&format!("`{}::", set.module), &format!("`{}.", set.name)).replace(&format!("`{}`", set.module), &format!("`{}`", set.name));
    }
    let text = text.trim();
    if !text.is_empty() {
        out.push_str(&format!("{indent}/** {text} */\n"));
    }
}

#[cfg(test)]
/// web/src/generated/layout.ts: every layout, code set and shared limit as `as const` objects.
fn render_typescript() -> String {
    let mut out = String::from(
        "// Generated from rust/src/wasm/layout.rs and rust/src/limits.rs: do not edit. Regenerate with\n\
         // `SKEG_WRITE_LAYOUT=1 cargo test --manifest-path rust/Cargo.toml --lib layout`\n\
         // (`cargo test` fails while this file and the Rust definitions disagree).\n",
    );
    for set in LAYOUTS.iter().chain(CODES) {
        out.push('\n');
        let doc = set.doc.trim().trim_end_matches('.');
        let doc = if set.len > 0 { format!("{doc}; {} elements ({}).", set.len, set.elem) } else { format!("{doc}.") };
        jsdoc(&mut out, &doc, "");
        out.push_str(&format!("export const {} = {{\n", set.name));
        for e in set.fields {
            let doc = e.doc.trim();
            let doc = if set.len > 0 && e.width > 1 { format!("{}; {} elements from here.", doc.trim_end_matches('.'), e.width) } else { doc.to_string() };
            jsdoc(&mut out, &doc, "  ");
            out.push_str(&format!("  {}: {},\n", e.name, e.value));
        }
        if set.len > 0 {
            out.push_str(&format!("  /** Number of elements. */\n  LEN: {},\n", set.len));
        }
        out.push_str("} as const;\n");
    }
    out.push_str("\n/** Limits shared with the Rust core (rust/src/limits.rs). */\nexport const LIMITS = {\n");
    for (name, value, doc) in crate::limits::ALL {
        jsdoc(&mut out, doc, "  ");
        out.push_str(&format!("  {name}: {value},\n"));
    }
    out.push_str("} as const;\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const TS_PATH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../web/src/generated/layout.ts");

    #[test]
    fn committed_typescript_matches_the_rust_layouts() {
        let rendered = render_typescript();
        // Writing is never a pass: a run with the switch regenerates the file and fails, so the
        // comparison below is only ever made against the file as committed.
        if std::env::var_os("SKEG_WRITE_LAYOUT").is_some() {
            std::fs::write(TS_PATH, &rendered).expect("write web/src/generated/layout.ts");
            panic!(
                "SKEG_WRITE_LAYOUT is set: web/src/generated/layout.ts was written; run the tests \
                 again without it to check the file"
            );
        }
        let committed = std::fs::read_to_string(TS_PATH).unwrap_or_default();
        assert!(
            committed == rendered,
            "web/src/generated/layout.ts differs from the Rust layouts: regenerate it with \
             `SKEG_WRITE_LAYOUT=1 cargo test --manifest-path rust/Cargo.toml --lib layout`"
        );
    }

    #[test]
    fn codes_of_a_set_differ() {
        for set in CODES {
            let mut values: Vec<usize> = set.fields.iter().map(|e| e.value).collect();
            values.sort_unstable();
            values.dedup();
            assert_eq!(values.len(), set.fields.len(), "{} codes must differ", set.name);
        }
    }
}
