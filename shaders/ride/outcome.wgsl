// Twin of src/models/ride/outcome.rs: one ride scenario's outcome, every field
// f32 (booleans 0/1, labels as codes), in RIDE_OUTPUTS order.
// tests/suite/ride_gpu.rs checks names, offsets and size against
// RideOutcome<f32>.

struct RideOutcome {
    chest_awx: f32,
    chest_awy: f32,
    chest_awz: f32,
    head_awx: f32,
    head_awy: f32,
    head_awz: f32,
    chest_av: f32,
    head_av: f32,
    comfort_class: f32,
    annoyance_chest_pct: f32,
    annoyance_head_pct: f32,
    pitch_max_deg: f32,
    roll_max_deg: f32,
    roll_limit_deg: f32,
    roll_margin_deg: f32,
    pitch_limit_up_deg: f32,
    pitch_margin_up_deg: f32,
    pitch_limit_down_deg: f32,
    pitch_margin_down_deg: f32,
    slip_angle_up_deg: f32,
    slip_margin_up_deg: f32,
    slip_angle_down_deg: f32,
    slip_margin_down_deg: f32,
    wheel_load_min_n: f32,
    lift_off: f32,
    status: f32,
}

const STATUS_OK: u32 = 0u;
const STATUS_NONFINITE: u32 = 1u;
const STATUS_UNSTABLE: u32 = 2u;
const STATUS_NO_PROFILE: u32 = 3u;
