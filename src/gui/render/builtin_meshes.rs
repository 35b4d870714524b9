//! The built-in URDF's meshes, compiled in (as the URDF is) so the binary
//! renders its default scene from any directory. `tests/render_cpu.rs` checks
//! that this list is every file in `assets/meshes`.

/// (file name as the URDF writes it, OBJ text).
pub const BUILTIN_MESHES: &[(&str, &str)] = &[
    (
        "meshes/boat_landing.obj",
        include_str!("../../../assets/meshes/boat_landing.obj"),
    ),
    ("meshes/console.obj", include_str!("../../../assets/meshes/console.obj")),
    ("meshes/king.obj", include_str!("../../../assets/meshes/king.obj")),
    ("meshes/ladder.obj", include_str!("../../../assets/meshes/ladder.obj")),
    (
        "meshes/landing_zone_black.obj",
        include_str!("../../../assets/meshes/landing_zone_black.obj"),
    ),
    (
        "meshes/landing_zone_yellow.obj",
        include_str!("../../../assets/meshes/landing_zone_yellow.obj"),
    ),
    (
        "meshes/luff_boom.obj",
        include_str!("../../../assets/meshes/luff_boom.obj"),
    ),
    (
        "meshes/luff_floor.obj",
        include_str!("../../../assets/meshes/luff_floor.obj"),
    ),
    (
        "meshes/luff_handrails.obj",
        include_str!("../../../assets/meshes/luff_handrails.obj"),
    ),
    (
        "meshes/pedestal.obj",
        include_str!("../../../assets/meshes/pedestal.obj"),
    ),
    (
        "meshes/pedestal_stair.obj",
        include_str!("../../../assets/meshes/pedestal_stair.obj"),
    ),
    (
        "meshes/platform_frame.obj",
        include_str!("../../../assets/meshes/platform_frame.obj"),
    ),
    (
        "meshes/platform_grating.obj",
        include_str!("../../../assets/meshes/platform_grating.obj"),
    ),
    (
        "meshes/slew_ring.obj",
        include_str!("../../../assets/meshes/slew_ring.obj"),
    ),
    (
        "meshes/tele_boom.obj",
        include_str!("../../../assets/meshes/tele_boom.obj"),
    ),
    (
        "meshes/tele_grating.obj",
        include_str!("../../../assets/meshes/tele_grating.obj"),
    ),
    (
        "meshes/tele_handrails.obj",
        include_str!("../../../assets/meshes/tele_handrails.obj"),
    ),
    (
        "meshes/vessel_deck.obj",
        include_str!("../../../assets/meshes/vessel_deck.obj"),
    ),
    (
        "meshes/vessel_hull.obj",
        include_str!("../../../assets/meshes/vessel_hull.obj"),
    ),
    (
        "meshes/vessel_superstructure.obj",
        include_str!("../../../assets/meshes/vessel_superstructure.obj"),
    ),
    (
        "meshes/vessel_windows.obj",
        include_str!("../../../assets/meshes/vessel_windows.obj"),
    ),
];
