//! The ride model's parameter registry (docs/brief.md §3): every parameter's
//! name, unit, default, valid range, typical range and meaning, in one
//! table, generating the per-scenario `#[repr(C)]` struct [`RideParams`]
//! exactly as [`crate::models::crash::params`] generates `CrashParams`: every field a scalar
//! of the engine's float type, booleans 0/1, choices the index of the value
//! in [`Kind::Choice`].
//!
//! Where a default comes from, and which defaults were calibrated, is in
//! docs/ride.md §8.6–§8.7. Names shared with the crash registry
//! (`wheelbase_m`, `seat_height_m`, `rolling_resistance`, `dt_ms`, ...) mean
//! the same thing; a few have different defaults because the ride reference
//! is Luo et al.'s powered chair, not a manual chair in a rail vehicle.
//!
//! The road profile of `profile = "file"` is not a per-scenario number: it is
//! loaded once per study into [`super::RideTables`].

use crate::registry::{Kind, ParamSpec, param_registry};

/// Values of `profile`.
pub const PROFILES: &[&str] = &["ditch", "step", "combined", "file", "flat"];
pub const PROFILE_DITCH: u32 = 0;
pub const PROFILE_STEP: u32 = 1;
pub const PROFILE_COMBINED: u32 = 2;
pub const PROFILE_FILE: u32 = 3;
pub const PROFILE_FLAT: u32 = 4;

/// Values of `obstacle_side`: which wheel track a built-in obstacle spans.
pub const OBSTACLE_SIDES: &[&str] = &["both", "left", "right"];
pub const SIDE_BOTH: u32 = 0;
pub const SIDE_LEFT: u32 = 1;
pub const SIDE_RIGHT: u32 = 2;

/// Values of `drive_position`: which axle the drive wheels are on.
pub const DRIVE_POSITIONS: &[&str] = &["rear", "front"];
pub const DRIVE_REAR: u32 = 0;
pub const DRIVE_FRONT: u32 = 1;

/// Values of `suspension`.
pub const SUSPENSIONS: &[&str] = &["none", "independent"];
pub const SUSPENSION_NONE: u32 = 0;
pub const SUSPENSION_INDEPENDENT: u32 = 1;

/// Values of `accelerometer`: what the chest and head signals are.
pub const ACCELEROMETERS: &[&str] = &["inertial", "strapdown"];
pub const ACCEL_INERTIAL: u32 = 0;
pub const ACCEL_STRAPDOWN: u32 = 1;

/// Luo et al. Table 3: the sum of the 18 segment masses, kg (the LifeMOD
/// occupant, 1.80 m, 50th percentile Chinese adult; the text's "65 kg" is
/// not what the table sums to).
pub const TABLE3_MASS_KG: f64 = 59.555;

/// Luo et al. §4.1: the occupant is built for 65 kg (and 1.80 m); Table 3's
/// segments are scaled to it in proportion.
pub const LUO_OCCUPANT_MASS_KG: f64 = 65.0;

param_registry! {
    /// Per-scenario ride parameters, one scalar per field in registry
    /// order, mirrored field for field by the WGSL kernel.
    struct RideParams;
    /// The ride model's numeric parameters, in struct order.
    const RIDE_PARAMS;
    profile: Kind::Choice(PROFILES), "choice", 0, [0, 4], [0, 4],
        "Road profile: Luo et al. §5.1's \"ditch\" or \"step\", \"combined\" (the ditch road continuing into the step road), \"file\" (profile_file, one table per wheel track) or \"flat\".";
    obstacle_side: Kind::Choice(OBSTACLE_SIDES), "choice", 0, [0, 2], [0, 2],
        "Which wheel track a built-in obstacle spans: \"both\" (full width, Luo et al.), or only the \"left\" or \"right\" track (excites roll).";
    speed_mps: Kind::Real, "m/s", 0.28, [0.02, 3.0], [0.15, 1.5],
        "Set forward speed of the drive axle (Luo et al.: 1.57 rad/s of its drive wheel = 0.28 m/s).";
    drive_time_constant_s: Kind::Real, "s", 0, [0, 10], [0.05, 1.0],
        "Time constant of the drive's speed loop (traction = total mass / τ × speed error, capped at mu_tyre_ground × drive-wheel load); 0 = ideal drive, speed held exactly through obstacles.";
    duration_s: Kind::Real, "s", 0, [0, 600], [0, 60],
        "Record length; 0 = the whole road: until the front axle, which starts at the road's origin, reaches its end.";
    ditch_run_in_m: Kind::Real, "m", 2.5, [0.2, 50], [1.0, 5.0],
        "Ditch road: level run-in before the ditch (Luo et al.: 2500 mm).";
    ditch_width_m: Kind::Real, "m", 0.10, [0.001, 2.0], [0.03, 0.3],
        "Ditch width along the road (Luo et al.: 100 mm), vertical walls.";
    ditch_depth_m: Kind::Real, "m", 0.05, [0, 0.5], [0.01, 0.1],
        "Ditch depth (Luo et al.: 50 mm), flat bottom.";
    ditch_run_out_m: Kind::Real, "m", 1.4, [0.2, 50], [1.0, 5.0],
        "Ditch road: level run-out after the ditch (Luo et al.: 1400 mm).";
    step_run_in_m: Kind::Real, "m", 1.4, [0.2, 50], [1.0, 5.0],
        "Step road: level run-in before the step (Luo et al.: 1400 mm); in \"combined\" it follows the ditch.";
    step_height_m: Kind::Real, "m", 0.04, [0, 0.3], [0.01, 0.08],
        "Height of the step's front face above the run-in (Luo et al.: 40 mm), vertical.";
    step_length_m: Kind::Real, "m", 0.70, [0.01, 20], [0.2, 2.0],
        "Length of the step's top (Luo et al.: 700 mm).";
    step_back_height_m: Kind::Real, "m", 0.03, [-0.3, 0.3], [0, 0.05],
        "Height of the back section (run-out) above the run-in (Luo et al.: 30 mm; docs/ride.md §8.1 gives the reading), reached by a vertical drop.";
    step_run_out_m: Kind::Real, "m", 2.0, [0.2, 50], [1.0, 5.0],
        "Length of the back section after the step (Luo et al.: 2000 mm).";
    drive_position: Kind::Choice(DRIVE_POSITIONS), "choice", 1, [0, 1], [0, 1],
        "Which axle carries the drive wheels: \"front\" (Luo et al.'s prototype: drive wheels leading, castors behind) or \"rear\" (castors leading).";
    wheelbase_m: Kind::Real, "m", 0.65, [0.2, 1.2], [0.40, 0.65],
        "Horizontal distance between the drive axle and the castor axles (powered chairs 0.5–0.6 m, manual 0.4–0.45 m).";
    drive_track_m: Kind::Real, "m", 0.55, [0.2, 1.2], [0.45, 0.65],
        "Lateral distance between the two drive-wheel contacts.";
    castor_track_m: Kind::Real, "m", 0.48, [0.2, 1.2], [0.35, 0.60],
        "Lateral distance between the two castor contacts.";
    drive_wheel_radius_m: Kind::Real, "m", 0.178, [0.03, 0.5], [0.15, 0.33],
        "Drive wheel radius (Luo et al.: 0.28 m/s at 1.57 rad/s ⇒ 0.178 m, a 14-inch wheel; manual chairs 0.30 m).";
    castor_radius_m: Kind::Real, "m", 0.10, [0.02, 0.4], [0.05, 0.13],
        "Castor wheel radius (8-inch castor; 6-inch 0.075 m).";
    drive_tyre_stiffness_n_per_m: Kind::Real, "N/m", 1.0e5, [1e3, 1e7], [5e4, 2.5e5],
        "Radial (vertical) stiffness of one drive tyre.";
    drive_tyre_damping_ns_per_m: Kind::Real, "N s/m", 200, [0, 1e5], [50, 600],
        "Radial damping of one drive tyre.";
    castor_tyre_stiffness_n_per_m: Kind::Real, "N/m", 1.5e5, [1e3, 1e7], [5e4, 4e5],
        "Radial (vertical) stiffness of one castor tyre (solid or semi-pneumatic).";
    castor_tyre_damping_ns_per_m: Kind::Real, "N s/m", 150, [0, 1e5], [50, 600],
        "Radial damping of one castor tyre.";
    drive_tyre_contact_length_m: Kind::Real, "m", 0.085, [0, 0.3], [0, 0.1],
        "Drive tyre tandem-cam spacing (its contact-patch length): the effective road is the mean of two wheel-radius envelopes this far apart; 0 = one rigid circle.";
    castor_tyre_contact_length_m: Kind::Real, "m", 0.075, [0, 0.3], [0, 0.08],
        "Castor tyre tandem-cam spacing (contact-patch length); 0 = one rigid circle.";
    suspension: Kind::Choice(SUSPENSIONS), "choice", 1, [0, 1], [0, 1],
        "\"independent\": each wheel on its own spring–damper with bump and rebound stops, the seat on the sprung frame (Luo et al. §2.1); \"none\": wheels fixed to a rigid frame.";
    drive_unsprung_mass_kg: Kind::Real, "kg", 8.0, [0.1, 40], [4, 14],
        "Unsprung mass at one drive wheel (wheel, tyre, hub motor and gearbox, part of the swing arm); part of wheelchair_mass_kg.";
    castor_unsprung_mass_kg: Kind::Real, "kg", 1.5, [0.05, 20], [0.5, 3],
        "Unsprung mass at one castor (wheel, fork, part of the arm); part of wheelchair_mass_kg.";
    drive_suspension_hz: Kind::Real, "Hz", 3.6, [0.5, 30], [2.5, 8],
        "Natural frequency of the sprung mass on one drive-wheel spring, √(k/m)/2π with m the corner's static sprung load / g: the spring rate is set for the occupant's weight, as manufacturers set it.";
    castor_suspension_hz: Kind::Real, "Hz", 8.0, [0.5, 30], [2.5, 8],
        "Natural frequency of the sprung mass on one castor spring (as drive_suspension_hz).";
    drive_suspension_damping_ratio: Kind::Real, "-", 0.7, [0, 3], [0.1, 0.7],
        "Damping of one drive-wheel suspension as a fraction of critical for its corner's sprung mass.";
    castor_suspension_damping_ratio: Kind::Real, "-", 0.6, [0, 3], [0.1, 0.7],
        "Damping of one castor suspension as a fraction of critical for its corner's sprung mass.";
    drive_suspension_travel_m: Kind::Real, "m", 0.025, [0, 0.2], [0.01, 0.05],
        "Bump travel of a drive-wheel suspension: compression from the static ride height to its bump stop.";
    castor_suspension_travel_m: Kind::Real, "m", 0.025, [0, 0.2], [0.01, 0.05],
        "Bump travel of a castor suspension: compression from the static ride height to its bump stop.";
    suspension_rebound_m: Kind::Real, "m", 0.015, [0, 0.2], [0.005, 0.03],
        "Rebound travel of every suspension: extension from the static ride height to its stop (a preloaded spring holds the wheel there when it leaves the ground).";
    bump_stop_stiffness_n_per_m: Kind::Real, "N/m", 2.0e5, [1e3, 1e8], [5e4, 1e6],
        "Stiffness of the elastomer stops at the ends of every suspension's travel (unilateral, added to the spring).";
    wheelchair_mass_kg: Kind::Real, "kg", 50, [4, 300], [15, 120],
        "Wheelchair mass, wheels, unsprung masses and batteries included.";
    wheelchair_cg_x_m: Kind::Real, "m", 0.32, [-0.3, 1.0], [0.05, 0.45],
        "Wheelchair (empty) centre of gravity ahead of the rear axle (drive or castor, as drive_position puts them).";
    wheelchair_cg_height_m: Kind::Real, "m", 0.30, [0.05, 1.0], [0.20, 0.45],
        "Wheelchair (empty) centre of gravity height above the ground.";
    wheelchair_pitch_inertia_kgm2: Kind::Real, "kg m^2", 5.0, [0.05, 100], [0.5, 10],
        "Pitch moment of inertia of the wheelchair frame (the empty chair less its unsprung masses; with suspension = \"none\", the whole chair) about its own centre of gravity.";
    wheelchair_roll_inertia_kgm2: Kind::Real, "kg m^2", 4.0, [0.05, 100], [0.5, 10],
        "Roll moment of inertia of the wheelchair frame (as the pitch one) about its own centre of gravity.";
    seat_height_m: Kind::Real, "m", 0.50, [0.2, 1.0], [0.42, 0.58],
        "Height of the uncompressed cushion top under the ischial tuberosities.";
    seat_x_m: Kind::Real, "m", 0.45, [-0.3, 0.8], [0.0, 0.50],
        "Ischial tuberosities ahead of the rear axle (drive or castor, as drive_position puts them).";
    occupant_mass_kg: Kind::Real, "kg", LUO_OCCUPANT_MASS_KG, [20, 200], [45, 110],
        "Occupant mass (Luo et al. §4.1: 65 kg); Luo et al. Table 3's segments (59.555 kg in all) scaled in proportion.";
    cushion_stiffness_n_per_m: Kind::Real, "N/m", 2.3e4, [1e3, 1e7], [1e4, 8e4],
        "Vertical stiffness of the seat cushion and buttock tissue in series under the pelvis (unilateral).";
    cushion_damping_ns_per_m: Kind::Real, "N s/m", 500, [0, 1e5], [200, 2500],
        "Vertical damping of the cushion and buttock tissue.";
    spine_stiffness_n_per_m: Kind::Real, "N/m", 1.0e5, [1e3, 1e7], [4e4, 3e5],
        "Axial stiffness between pelvis and chest (lumbar spine, abdomen).";
    spine_damping_ns_per_m: Kind::Real, "N s/m", 1500, [0, 1e5], [300, 4000],
        "Axial damping between pelvis and chest.";
    neck_axial_stiffness_n_per_m: Kind::Real, "N/m", 1.5e5, [1e3, 1e7], [5e4, 4e5],
        "Axial stiffness between chest and head (cervical spine).";
    neck_axial_damping_ns_per_m: Kind::Real, "N s/m", 300, [0, 1e5], [50, 1000],
        "Axial damping between chest and head.";
    lumbar_pitch_stiffness_nm_per_rad: Kind::Real, "N m/rad", 150, [0, 1e5], [150, 2000],
        "Chest flexion–extension stiffness about the lumbar joint: spine, muscle tone and backrest support, small amplitude.";
    lumbar_pitch_damping_nms_per_rad: Kind::Real, "N m s/rad", 50, [0, 1e4], [10, 150],
        "Chest flexion–extension damping about the lumbar joint.";
    lumbar_roll_stiffness_nm_per_rad: Kind::Real, "N m/rad", 300, [0, 1e5], [150, 2000],
        "Chest lateral-bending stiffness about the lumbar joint (with backrest and armrest support).";
    lumbar_roll_damping_nms_per_rad: Kind::Real, "N m s/rad", 50, [0, 1e4], [10, 150],
        "Chest lateral-bending damping about the lumbar joint.";
    neck_pitch_stiffness_nm_per_rad: Kind::Real, "N m/rad", 75, [0, 1e4], [30, 200],
        "Head flexion–extension stiffness about C7/T1.";
    neck_pitch_damping_nms_per_rad: Kind::Real, "N m s/rad", 5.4, [0, 1e3], [0.5, 10],
        "Head flexion–extension damping about C7/T1.";
    neck_roll_stiffness_nm_per_rad: Kind::Real, "N m/rad", 85, [0, 1e4], [30, 200],
        "Head lateral-bending stiffness about C7/T1.";
    neck_roll_damping_nms_per_rad: Kind::Real, "N m s/rad", 4.0, [0, 1e3], [0.5, 10],
        "Head lateral-bending damping about C7/T1.";
    mu_tyre_ground: Kind::Real, "-", 0.7, [0, 2], [0.4, 0.9],
        "Tyre–ground adhesion of the drive wheels (dry concrete 0.7–0.9, wet 0.4–0.6): the drive's traction cap and the slip angles.";
    rolling_resistance: Kind::Real, "-", 0.02, [0, 0.5], [0.005, 0.05],
        "Rolling resistance coefficient of the free-rolling castors; for the slip angles only.";
    accelerometer: Kind::Choice(ACCELEROMETERS), "choice", 0, [0, 1], [0, 1],
        "Chest and head signals: \"inertial\" acceleration (gravity excluded, road axes) or \"strapdown\" (specific force along the segment's own axes, as a body-worn accelerometer without gravity compensation reads it).";
    dt_ms: Kind::Real, "ms", 0.5, [0.02, 2.0], [0.25, 1.0],
        "Fixed integration step (defended by the dt-convergence test); the weighting filters run at about 1 kHz.";
}

/// Looks a ride parameter up by name.
pub fn ride_spec(name: &str) -> Option<&'static ParamSpec> {
    RIDE_PARAMS.iter().find(|s| s.name == name)
}

/// The file-valued ride parameter (loaded once per study, not per scenario).
pub const RIDE_PATH_PARAMS: &[ParamSpec] = &[ParamSpec {
    name: "profile_file",
    unit: "path",
    kind: Kind::Path,
    default: 0.0,
    min: 0.0,
    max: 0.0,
    typical_min: 0.0,
    typical_max: 0.0,
    doc: "CSV road profile with columns x_m,left_z_m,right_z_m (x non-decreasing from 0; a repeated x is a vertical face); used when profile = \"file\".",
}];

/// Every ride parameter, numeric and file-valued.
pub fn ride_param_specs() -> impl Iterator<Item = &'static ParamSpec> {
    RIDE_PARAMS.iter().chain(RIDE_PATH_PARAMS.iter())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_lie_in_their_valid_ranges() {
        let p = RideParams::defaults();
        crate::registry::assert_defaults_in_range(RIDE_PARAMS, |n| p.get(n));
    }

    #[test]
    fn struct_is_one_scalar_per_registered_parameter() {
        assert_eq!(
            std::mem::size_of::<RideParams<f32>>(),
            4 * RIDE_PARAMS.len()
        );
        assert_eq!(
            std::mem::size_of::<RideParams<f64>>(),
            8 * RIDE_PARAMS.len()
        );
    }

    #[test]
    fn names_are_unique_and_set_get_round_trip() {
        let mut names: Vec<_> = ride_param_specs().map(|s| s.name).collect();
        names.sort();
        let n = names.len();
        names.dedup();
        assert_eq!(n, names.len());
        let mut p = RideParams::defaults();
        for (i, spec) in RIDE_PARAMS.iter().enumerate() {
            assert!(p.set(spec.name, i as f64 + 0.5));
            assert_eq!(p.get(spec.name), Some(i as f64 + 0.5));
        }
        assert!(!p.set("no_such_parameter", 1.0));
    }

    #[test]
    fn table_3_masses_sum_to_the_default_occupant() {
        let sum: f64 = super::super::setup::TABLE3.iter().map(|s| s.mass_kg).sum();
        assert!((sum - TABLE3_MASS_KG).abs() < 1e-9, "{sum}");
    }
}
