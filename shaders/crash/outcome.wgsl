// Twin of src/models/crash/outcome.rs: one scenario's outcome, every field f32
// (booleans 0/1, labels as codes), in CRASH_OUTPUTS order. tests/suite/gpu.rs
// checks names, offsets and size against CrashOutcome<f32>.

struct CrashOutcome {
    head_excursion_m: f32,
    knee_excursion_m: f32,
    pelvis_excursion_m: f32,
    pelvis_slide_m: f32,
    torso_flexion_max_deg: f32,
    wheelchair_travel_m: f32,
    wheelchair_pitch_max_deg: f32,
    wheelchair_pitch_forward_max_deg: f32,
    wheelchair_pitch_rearward_max_deg: f32,
    tipped_over: f32,
    wheelie: f32,
    ejected: f32,
    contact: f32,
    contact_part: f32,
    contact_time_s: f32,
    impact_speed_mps: f32,
    contact_force_peak_n: f32,
    head_peak_g: f32,
    hic15: f32,
    hic36: f32,
    tip_threshold_g: f32,
    slide_threshold_g: f32,
    tip_angle_forward_deg: f32,
    tip_angle_rearward_deg: f32,
    end_time_s: f32,
    truncated: f32,
    status: f32,
}

const STATUS_OK: u32 = 0u;
const STATUS_NONFINITE: u32 = 1u;
const STATUS_UNSTABLE: u32 = 2u;
const STATUS_JOINT_LIMIT: u32 = 3u;
const STATUS_PENETRATED: u32 = 4u;
const STATUS_ENERGY_GAIN: u32 = 5u;
