// Twin of src/models/crash/geometry.rs: from one scenario's CrashParams to the
// derived constants the step uses. Runs once per invocation.
//
// Constants are abstract floats, so a product of constants folds in f64 and
// rounds once to f32, exactly as the Rust twin's `f(A * B)`.

// Occupant segments.
const PELVIS: u32 = 0u;
const TORSO: u32 = 1u;
const HEAD: u32 = 2u;
const SHANK: u32 = 3u;

const MASS_FRACTION_PELVIS = 0.3949;
const MASS_FRACTION_TORSO = 0.4217;
const MASS_FRACTION_HEAD = 0.0694;
const MASS_FRACTION_SHANK = 0.1140;

const THIGH_LENGTH = 0.245;
const SHANK_LENGTH = 0.246;
const FOOT_LENGTH = 0.152;
const ANKLE_HEIGHT = 0.039;
const HIP_TO_SHOULDER = 0.288;
const NECK_TO_HEAD_CG = 0.070;
const HIP_HEIGHT = 0.055;
const HIP_FORWARD_OF_BACK = 0.060;
const TORSO_HALF_DEPTH = 0.065;
// The thigh top the chest lands on, and the chest-on-thigh law (twins of
// geometry.rs).
const THIGH_TOP_ABOVE_HIP = 0.039;
const THIGH_TOP_START = 0.05;
const CHEST_THIGH_STIFFNESS = 5.0e4;
const CHEST_THIGH_DAMPING = 500.0;

const HEAD_RADIUS = 0.055;
const CHEST_RADIUS = 0.060;
const KNEE_RADIUS = 0.030;
const TOE_RADIUS = 0.020;
const BUTTOCK_RADIUS = 0.035;

const LUMBAR_EXTENSION_STOP_RAD = -0.5;
const LUMBAR_STOP_STIFFNESS = 2000.0;
const LUMBAR_STOP_DAMPING = 20.0;
const NECK_EXTENSION_STOP_RAD = -1.3;
const NECK_STOP_STIFFNESS = 300.0;
const NECK_STOP_DAMPING = 2.0;
const KNEE_FLEXION_STOP_RAD = 0.8;
const KNEE_STOP_STIFFNESS = 300.0;
const KNEE_STOP_DAMPING = 3.0;
// The knee's extension stop lies this far short of a straight knee.
const KNEE_EXTENSION_STOP_SHORT_RAD = 0.087;
// The anatomical range of motion, with a hard stop at its ends, and the
// anatomical limits, margin included (twins of geometry.rs, which cites
// them): lumbar and neck relative angles, knee flexion from straight.
const LUMBAR_FLEXION_ROM_RAD = 1.5707963267948966;
const LUMBAR_EXTENSION_ROM_RAD = -0.5235987755982988;
const NECK_FLEXION_ROM_RAD = 1.2217304763960306;
const NECK_EXTENSION_ROM_RAD = -1.3962634015954636;
const KNEE_FLEXION_ROM_RAD = 2.792526803190927;
const KNEE_HYPEREXTENSION_ROM_RAD = -0.17453292519943295;
const JOINT_HARD_STOP_STIFFNESS = 2.0e3;
const JOINT_HARD_STOP_DAMPING = 10.0;
const LUMBAR_FLEXION_LIMIT_RAD = 1.832595714594046;
const LUMBAR_EXTENSION_LIMIT_RAD = -0.7853981633974483;
const NECK_FLEXION_LIMIT_RAD = 1.48352986419518;
const NECK_EXTENSION_LIMIT_RAD = -1.658062789394613;
const KNEE_FLEXION_LIMIT_RAD = 3.0543261909900767;
const KNEE_HYPEREXTENSION_LIMIT_RAD = -0.43633231299858233;

const BELT_DAMPING = 300.0;
const BELT_UNLOADING_DAMPING = 1.0e4;
const MAX_PENETRATION_M = 0.08;
const ENTRY_SLACK_M = 1.0e-3;
// The padding's compressed-through depth and the shell under it (twins of
// geometry.rs CUSHION_BOTTOM_M, SHELL_STIFFNESS, SHELL_DAMPING).
const CUSHION_BOTTOM_M = 0.04;
const SHELL_STIFFNESS = 1.0e8;
const PADDED_MAX_PENETRATION_M = 0.12;
const SHELL_DAMPING = 2.0e3;
// The energy audit's allowance (twins of geometry.rs).
const ENERGY_GAIN_FRACTION = 0.05;
const ENERGY_GAIN_FLOOR_J = 10.0;
const TIP_LIFT_M = 0.05;
// The rest criterion that ends a run (twins of geometry.rs).
const REST_SPEED_MPS = 0.05;
const REST_RATE_RAD_PER_S = 0.5;
const REST_HOLD_S = 0.1;
const SETTLE_TAU_S = 0.04;

struct Surface {
    origin: vec2<f32>,
    tangent: vec2<f32>,
    normal: vec2<f32>,
    length: f32,
}

struct ObstacleBox {
    x0: f32,
    x1: f32,
    z0: f32,
    z1: f32,
}

struct Tether {
    anchor: vec2<f32>,
    point: vec2<f32>,
    free_length: f32,
    stiffness: f32,
    on: f32,
}

struct ContactLaw {
    stiffness: f32,
    damping: f32,
    mu: f32,
}

// Everything the step needs, derived once per scenario. The Rust twin's
// `occ_free` pins exist for the physics tests only and are not mirrored.
struct Setup {
    facing: f32,
    pulse: Pulse,
    gravity: vec2<f32>,
    dt: f32,
    settle_steps: u32,
    sim_steps: u32,
    rigid: bool,
    chair_free: f32,

    chair_mass: f32,
    chair_inertia: f32,
    chair_cg0: vec2<f32>,
    rear_wheel: vec2<f32>,
    castor: vec2<f32>,
    plate_edge: vec2<f32>,
    back_top: vec2<f32>,
    seat: Surface,
    back: Surface,
    plate: Surface,
    tyre: ContactLaw,
    mu_rear: f32,
    castor_mu: f32,
    tiedown_rear: Tether,
    tiedown_front: Tether,

    seg_mass: array<f32, 4>,
    seg_inertia: array<f32, 4>,
    occ_mass: f32,
    hip0: vec2<f32>,
    cg: array<vec2<f32>, 4>,
    neck: vec2<f32>,
    knee: vec2<f32>,
    ischial: vec2<f32>,
    thigh_tangent: vec2<f32>,
    thigh_normal: vec2<f32>,
    thigh_length: f32,
    seat_edge: vec2<f32>,
    torso_front: Surface,
    thigh_top: Surface,
    pelvis_back: vec2<f32>,
    lumbar: vec2<f32>,
    upper_back: vec2<f32>,
    chest: vec2<f32>,
    abdomen: vec2<f32>,
    heel: vec2<f32>,
    ball: vec2<f32>,
    toe: vec2<f32>,
    sole_tangent: vec2<f32>,
    sole_normal: vec2<f32>,
    foot_length: f32,
    feet_on: f32,

    radius_head: f32,
    radius_chest: f32,
    radius_knee: f32,
    radius_toe: f32,
    radius_buttock: f32,

    seat_law: ContactLaw,
    back_law: ContactLaw,
    foot_law: ContactLaw,
    floor_law: ContactLaw,
    obstacle_law: ContactLaw,
    obstacle_tabulated: bool,

    lap_belt: Tether,
    shoulder_belt: Tether,

    lumbar_k: f32,
    lumbar_c: f32,
    lumbar_flex_stop: f32,
    neck_k: f32,
    neck_c: f32,
    neck_flex_stop: f32,
    knee_k: f32,
    knee_c: f32,
    knee_ext_stop: f32,

    obstacle_on: f32,
    obstacle: ObstacleBox,

    tip_threshold_g: f32,
    slide_threshold_g: f32,
    tip_angle_forward: f32,
    tip_angle_rearward: f32,
}

fn flag(v: f32) -> bool {
    return v > 0.5;
}

fn deg(v: f32) -> f32 {
    return v * (PI / 180.0);
}

fn rotate_about(q: vec2<f32>, pivot: vec2<f32>, angle: f32) -> vec2<f32> {
    return pivot + rotated(q - pivot, angle);
}

fn r2(q: vec2<f32>) -> f32 {
    return dot2(q, q);
}

fn one_if(b: bool) -> f32 {
    return select(0.0, 1.0, b);
}

fn steps_of(ms: f32, dt: f32) -> u32 {
    return u32(round_half_away(ms * 1e-3 / dt));
}

// Setup::new.
fn setup(p: CrashParams) -> Setup {
    var o: Setup;
    let h = p.occupant_stature_m;
    let m = p.occupant_mass_kg;
    let rigid = code(p.occupant_model) == OCCUPANT_RIGID;
    let tiedowns = code(p.tiedowns);
    let facing = select(1.0, -1.0, code(p.facing) == FACING_REARWARD);
    let floor_pitch = deg(p.floor_pitch_deg);
    let gravity = vec2<f32>(G * sin(floor_pitch), -G * cos(floor_pitch));

    // --- Wheelchair, chair-local (origin: front castor contact). ---
    let wheelbase = p.wheelbase_m;
    let chair_cg = vec2<f32>(-p.wheelchair_cg_x_m, p.wheelchair_cg_height_m);
    let castor = vec2<f32>(0.0, 0.0);
    let rear_wheel = vec2<f32>(-wheelbase, 0.0);
    let seat_front = vec2<f32>(p.seat_front_x_m, p.seat_height_m);
    let seat_rear0 = seat_front - vec2<f32>(p.seat_depth_m, 0.0);
    let tilt = -deg(p.tilt_deg);
    let pivot = (seat_front + seat_rear0) * 0.5;
    let recline = deg(p.recline_deg);
    let back_dir0 = vec2<f32>(-sin(recline), cos(recline));
    let back_normal0 = vec2<f32>(cos(recline), sin(recline));

    // --- Occupant posture before tilt. ---
    let hip0 = seat_rear0
        + vec2<f32>(HIP_FORWARD_OF_BACK * h / max(cos(recline), 0.3), HIP_HEIGHT * h);
    let thigh = THIGH_LENGTH;
    let knee0 = hip0 + vec2<f32>(thigh * h, 0.0);
    let ischial0 = hip0 - vec2<f32>(0.0, HIP_HEIGHT * h);
    let torso_len = HIP_TO_SHOULDER * h;
    let neck0 = hip0 + back_dir0 * torso_len;
    let head_cg0 = neck0 + back_dir0 * (NECK_TO_HEAD_CG * h);
    let pelvis_back0 = seat_rear0 + back_dir0 * 0.08;
    let lumbar0 = seat_rear0 + back_dir0 * 0.22;
    let upper_back0 = seat_rear0 + back_dir0 * max(min(0.42, p.backrest_height_m - 0.02), 0.23);
    let chest0 = hip0 + back_dir0 * (0.72 * torso_len) + back_normal0 * 0.02;
    let abdomen0 = hip0 + back_dir0 * (0.35 * torso_len) + back_normal0 * 0.02;
    let feet_on = flag(p.feet_on_footrest);
    let legrest = select(tilt, deg(p.legrest_angle_deg), feet_on);
    let shank_dir = vec2<f32>(sin(legrest), -cos(legrest));
    let ankle = knee0 + shank_dir * (SHANK_LENGTH * h);
    let plate_angle = deg(p.footrest_angle_deg) + tilt;
    let sole_t0 = vec2<f32>(cos(plate_angle), sin(plate_angle));
    let sole_up0 = vec2<f32>(-sin(plate_angle), cos(plate_angle));
    let foot_len = FOOT_LENGTH * h;
    let heel0 = ankle - sole_up0 * (ANKLE_HEIGHT * h) - sole_t0 * (0.25 * foot_len);
    let ball0 = heel0 + sole_t0 * (0.8 * foot_len);
    let toe0 = heel0 + sole_t0 * foot_len;
    let plate_rear0 = heel0 - sole_t0 * 0.03;
    let plate_front0 = heel0 + sole_t0 * (0.70 * foot_len);
    let back_top0 = seat_rear0 + back_dir0 * p.backrest_height_m;

    // Apply tilt to the seating system and the occupant.
    let seat_rear = rotate_about(seat_rear0, pivot, tilt);
    let seat_front_t = rotate_about(seat_front, pivot, tilt);
    let plate_rear = rotate_about(plate_rear0, pivot, tilt);
    let plate_front = rotate_about(plate_front0, pivot, tilt);
    let back_top = rotate_about(back_top0, pivot, tilt);
    let hip = rotate_about(hip0, pivot, tilt);
    let knee = rotate_about(knee0, pivot, tilt);
    let ischial = rotate_about(ischial0, pivot, tilt);
    let neck = rotate_about(neck0, pivot, tilt);
    let head_cg = rotate_about(head_cg0, pivot, tilt);
    let pelvis_back = rotate_about(pelvis_back0, pivot, tilt);
    let lumbar = rotate_about(lumbar0, pivot, tilt);
    let upper_back = rotate_about(upper_back0, pivot, tilt);
    let chest = rotate_about(chest0, pivot, tilt);
    let abdomen = rotate_about(abdomen0, pivot, tilt);
    let heel = rotate_about(heel0, pivot, tilt);
    let ball = rotate_about(ball0, pivot, tilt);
    let toe = rotate_about(toe0, pivot, tilt);
    let sole_t = rotated(sole_t0, tilt);
    let sole_up = rotated(sole_up0, tilt);
    let seat_t = rotated(vec2<f32>(1.0, 0.0), tilt);
    let seat_n = rotated(vec2<f32>(0.0, 1.0), tilt);
    let back_t = rotated(back_dir0, tilt);
    let back_n = rotated(back_normal0, tilt);
    let thigh_dir = seat_t;

    // --- Segment masses, CGs and inertias (de Leva radii of gyration). ---
    let seg_mass = array<f32, 4>(
        m * MASS_FRACTION_PELVIS,
        m * MASS_FRACTION_TORSO,
        m * MASS_FRACTION_HEAD,
        m * MASS_FRACTION_SHANK,
    );
    let thigh_m = m * (2.0 * 0.1416);
    let pelvis_m = m * 0.1117;
    let thigh_cg = thigh_dir * ((0.4095 * THIGH_LENGTH) * h);
    let pelvis_cg = back_t * (0.04 * h) - thigh_dir * (0.01 * h);
    let cg_pelvis = (thigh_cg * thigh_m + pelvis_cg * pelvis_m) * (1.0 / (thigh_m + pelvis_m));
    let i_pelvis = thigh_m
        * ((0.329 * 0.329 * THIGH_LENGTH * THIGH_LENGTH) * h * h + r2(thigh_cg - cg_pelvis))
        + pelvis_m * ((0.045 * 0.045) * h * h + r2(pelvis_cg - cg_pelvis));
    let cg_torso = back_t * (0.5 * torso_len);
    let i_torso = seg_mass[TORSO] * ((0.30 * 0.30) * torso_len * torso_len);
    let cg_head = head_cg - neck;
    let i_head = seg_mass[HEAD] * (0.041 * 0.041) * h * h;
    let shank_m = m * (2.0 * 0.0433);
    let foot_m = m * (2.0 * 0.0137);
    // Both ends tilted (`knee` is already the tilted knee here).
    let ankle_t = rotate_about(ankle, pivot, tilt);
    let shank_cg = (ankle_t - knee) * 0.4459;
    let foot_cg = ankle_t - knee + sole_t * (0.19 * foot_len)
        - sole_up * ((0.5 * ANKLE_HEIGHT) * h);
    let cg_shank = (shank_cg * shank_m + foot_cg * foot_m) * (1.0 / (shank_m + foot_m));
    let sl = SHANK_LENGTH * h;
    let i_shank = shank_m * ((0.251 * 0.251) * sl * sl + r2(shank_cg - cg_shank))
        + foot_m * ((0.257 * 0.257) * foot_len * foot_len + r2(foot_cg - cg_shank));

    // --- Anchors. Belts are vehicle-anchored (ISO 7176-19 WTORS). ---
    let slack = p.belt_slack_m;
    let lap_point = hip + thigh_dir * 0.05 + seat_n * 0.02;
    let lap_angle = deg(p.lap_belt_angle_deg);
    let lap_len = 0.30;
    let lap_anchor = lap_point - vec2<f32>(cos(lap_angle), sin(lap_angle)) * lap_len;
    let sb_point = neck - back_t * 0.10 + back_n * 0.10;
    let sb_angle = deg(p.shoulder_belt_angle_deg);
    let sb_len = 0.50;
    let sb_anchor = sb_point + vec2<f32>(-cos(sb_angle), sin(sb_angle)) * sb_len;
    let tie_angle = deg(p.tiedown_angle_deg);
    let tie_h = 0.25;
    let tie_len = tie_h / sin(tie_angle);
    let tie_rear_pt = vec2<f32>(-wheelbase + 0.05, tie_h);
    let tie_front_pt = vec2<f32>(-0.02, tie_h);
    let straps = one_if(tiedowns == TIEDOWNS_STRAPS);
    o.tiedown_rear = Tether(
        tie_rear_pt - vec2<f32>(cos(tie_angle), sin(tie_angle)) * tie_len,
        tie_rear_pt - chair_cg,
        tie_len,
        p.tiedown_stiffness_n_per_m,
        straps,
    );
    o.tiedown_front = Tether(
        tie_front_pt + vec2<f32>(cos(tie_angle), -sin(tie_angle)) * tie_len,
        tie_front_pt - chair_cg,
        tie_len,
        p.tiedown_stiffness_n_per_m,
        straps,
    );

    // --- Obstacle, ahead of the initial knee front. ---
    let obstacle_code = code(p.obstacle);
    let knee_front = knee.x + KNEE_RADIUS * h;
    let x0 = knee_front + p.obstacle_distance_m;
    let hgt = p.obstacle_height_m;
    switch obstacle_code {
        case OBSTACLE_TABLE: {
            o.obstacle = ObstacleBox(x0, x0 + 0.8, hgt - 0.03, hgt);
        }
        case OBSTACLE_BULKHEAD: {
            o.obstacle = ObstacleBox(x0, x0 + 0.2, 0.0, 2.5);
        }
        case OBSTACLE_SEATBACK: {
            o.obstacle = ObstacleBox(x0, x0 + 0.1, 0.0, hgt);
        }
        default: {
            o.obstacle = ObstacleBox(1e3, 1e3 + 1.0, 0.0, 0.0);
        }
    }
    let obstacle_on = one_if(obstacle_code != OBSTACLE_NONE);

    // --- Static tip threshold of the combined CG about the leading contact. ---
    let occ_cg = (hip + cg_pelvis) * seg_mass[PELVIS]
        + (hip + cg_torso) * seg_mass[TORSO]
        + head_cg * seg_mass[HEAD]
        + (knee + cg_shank) * seg_mass[SHANK];
    let total = m + p.wheelchair_mass_kg;
    let cg_all = (occ_cg + chair_cg * p.wheelchair_mass_kg) * (1.0 / total);
    let load = facing;
    let lever = select(cg_all.x - rear_wheel.x, castor.x - cg_all.x, load > 0.0);
    let tip_threshold_g =
        (lever * cos(floor_pitch) - load * cg_all.y * sin(floor_pitch)) / cg_all.y;
    // The pitch at which the combined CG passes over a wheel contact.
    let tip_angle_forward = atan2(castor.x - cg_all.x, cg_all.y) - floor_pitch;
    let tip_angle_rearward = atan2(cg_all.x - rear_wheel.x, cg_all.y) + floor_pitch;
    // Sliding: static wheel loads times the wheels' friction.
    let castor_share = min(max((cg_all.x - rear_wheel.x) / (castor.x - rear_wheel.x), 0.0), 1.0);
    let mu_rear = select(p.rolling_resistance, p.mu_wheel_floor, flag(p.rear_brakes));
    let mu_wheels = mu_rear * (1.0 - castor_share) + p.rolling_resistance * castor_share;
    let slide_threshold_g = mu_wheels * cos(floor_pitch) - load * sin(floor_pitch);

    let dt = p.dt_ms * 1e-3;
    let brakes = flag(p.rear_brakes);

    o.facing = facing;
    o.pulse = pulse_new(
        code(p.pulse_shape),
        p.pulse_peak_g,
        p.pulse_duration_ms,
        p.pulse_delta_v_mps,
        p.pulse_rise_fraction,
    );
    o.gravity = gravity;
    o.dt = dt;
    o.settle_steps = steps_of(p.settle_ms, dt);
    o.sim_steps = steps_of(p.sim_duration_ms, dt);
    o.rigid = rigid;
    o.chair_free = one_if(tiedowns != TIEDOWNS_DOCKING);
    o.chair_mass = p.wheelchair_mass_kg;
    o.chair_inertia = p.wheelchair_pitch_inertia_kgm2;
    o.chair_cg0 = chair_cg;
    o.rear_wheel = rear_wheel - chair_cg;
    o.castor = castor - chair_cg;
    o.plate_edge = plate_front - chair_cg;
    o.back_top = back_top - chair_cg;
    o.seat = Surface(seat_rear - chair_cg, seat_t, seat_n, norm(seat_front_t - seat_rear));
    o.back = Surface(seat_rear - chair_cg, back_t, back_n, p.backrest_height_m);
    o.plate = Surface(plate_rear - chair_cg, sole_t, sole_up, norm(plate_front - plate_rear));
    o.tyre = ContactLaw(p.tyre_stiffness_n_per_m, p.tyre_damping_ns_per_m, p.mu_wheel_floor);
    o.mu_rear = select(p.rolling_resistance, p.mu_wheel_floor, brakes);
    o.castor_mu = p.rolling_resistance;
    o.seg_mass = seg_mass;
    o.seg_inertia = array<f32, 4>(i_pelvis, i_torso, i_head, i_shank);
    o.occ_mass = m;
    o.hip0 = hip;
    o.cg = array<vec2<f32>, 4>(cg_pelvis, cg_torso, cg_head, cg_shank);
    o.neck = neck - hip;
    o.knee = knee - hip;
    o.ischial = ischial - hip;
    o.thigh_tangent = seat_t;
    o.thigh_normal = -seat_n;
    o.thigh_length = (THIGH_LENGTH + 0.02) * h;
    o.seat_edge = seat_front_t - chair_cg;
    o.torso_front = Surface(
        back_t * (0.15 * torso_len) + back_n * (TORSO_HALF_DEPTH * h),
        back_t,
        back_n,
        0.75 * torso_len,
    );
    o.thigh_top = Surface(
        seat_t * (THIGH_TOP_START * h) + seat_n * (THIGH_TOP_ABOVE_HIP * h),
        seat_t,
        seat_n,
        (THIGH_LENGTH - THIGH_TOP_START) * h,
    );
    o.pelvis_back = pelvis_back - hip;
    o.lumbar = lumbar - hip;
    o.upper_back = upper_back - hip;
    o.chest = chest - hip;
    o.abdomen = abdomen - hip;
    o.heel = heel - knee;
    o.ball = ball - knee;
    o.toe = toe - knee;
    o.sole_tangent = sole_t;
    o.sole_normal = -sole_up;
    o.foot_length = foot_len;
    o.feet_on = one_if(feet_on);
    o.radius_head = HEAD_RADIUS * h;
    o.radius_chest = CHEST_RADIUS * h;
    o.radius_knee = KNEE_RADIUS * h;
    o.radius_toe = TOE_RADIUS * h;
    o.radius_buttock = BUTTOCK_RADIUS * h;
    o.seat_law = ContactLaw(p.seat_stiffness_n_per_m, p.seat_damping_ns_per_m, p.mu_seat);
    o.back_law = ContactLaw(
        p.backrest_stiffness_n_per_m,
        p.backrest_damping_ns_per_m,
        p.mu_backrest,
    );
    o.foot_law = ContactLaw(
        p.footrest_stiffness_n_per_m,
        p.footrest_damping_ns_per_m,
        p.mu_footrest,
    );
    o.floor_law = ContactLaw(p.floor_stiffness_n_per_m, p.floor_damping_ns_per_m, p.mu_body_floor);
    o.obstacle_law = ContactLaw(
        p.obstacle_stiffness_n_per_m,
        p.obstacle_damping_ns_per_m,
        p.mu_obstacle,
    );
    o.obstacle_tabulated = false;
    o.lap_belt = Tether(
        lap_anchor,
        lap_point - hip,
        lap_len + slack,
        p.lap_belt_stiffness_n_per_m,
        one_if(flag(p.lap_belt)),
    );
    o.shoulder_belt = Tether(
        sb_anchor,
        sb_point - hip,
        sb_len + slack,
        p.shoulder_belt_stiffness_n_per_m,
        one_if(flag(p.shoulder_belt)),
    );
    o.lumbar_k = p.lumbar_stiffness_nm_per_rad;
    o.lumbar_c = p.lumbar_damping_nms_per_rad;
    o.lumbar_flex_stop = deg(p.lumbar_flexion_stop_deg);
    o.neck_k = p.neck_stiffness_nm_per_rad;
    o.neck_c = p.neck_damping_nms_per_rad;
    o.neck_flex_stop = deg(p.neck_flexion_stop_deg);
    o.knee_k = p.knee_stiffness_nm_per_rad;
    o.knee_c = p.knee_damping_nms_per_rad;
    // Full extension: shank in line with the thigh, 5° short of it.
    o.knee_ext_stop = -((PI / 2.0) - legrest) + KNEE_EXTENSION_STOP_SHORT_RAD;
    o.obstacle_on = obstacle_on;
    o.tip_threshold_g = max(tip_threshold_g, 0.0);
    o.slide_threshold_g = max(slide_threshold_g, 0.0);
    o.tip_angle_forward = tip_angle_forward;
    o.tip_angle_rearward = tip_angle_rearward;
    return o;
}
