//! Per-scenario outputs of the ride model (docs/brief.md §3): the registry of
//! names and the `#[repr(C)]` outcome struct, built like the crash model's
//! [`crate::models::crash::outcome`] out of the shared [`OutputSpec`] and
//! [`OutputKind`] ([`crate::registry`]).

use crate::comfort::ComfortClass;
use crate::registry::{Headline, OutputKind, OutputSpec, output_registry};

/// Labels of `comfort_class`, in code order: [`ComfortClass::ALL`]'s labels
/// (Luo et al. Table 1, least severe first).
pub const COMFORT_CLASSES: &[&str] = &[
    "not_uncomfortable",
    "a_little_uncomfortable",
    "fairly_uncomfortable",
    "uncomfortable",
    "very_uncomfortable",
    "extremely_uncomfortable",
];

/// The code of a comfort class: its index in [`COMFORT_CLASSES`].
pub fn comfort_code(c: ComfortClass) -> u32 {
    ComfortClass::ALL.iter().position(|&k| k == c).unwrap_or(0) as u32
}

/// Labels of `status`, in code order.
pub const RIDE_STATUSES: &[&str] = &["ok", "nonfinite", "unstable", "no_profile", "step_too_long"];
pub const STATUS_OK: u32 = 0;
pub const STATUS_NONFINITE: u32 = 1;
pub const STATUS_UNSTABLE: u32 = 2;
/// `profile = "file"` without a loaded table.
pub const STATUS_NO_PROFILE: u32 = 3;
/// `dt_ms` is too long for the scenario's stiffest mode, an unsprung mass
/// on its tyre, spring and end stop (ω dt > [`MAX_OMEGA_DT`]): symplectic
/// Euler would run away (its limit is ω dt = 2). Refused before it runs.
pub const STATUS_STEP_TOO_LONG: u32 = 4;
/// The largest ω dt of a wheel-hop mode a scenario may run with: half the
/// integrator's stability limit, a margin for the modes' coupling.
pub const MAX_OMEGA_DT: f64 = 1.0;

output_registry! {
    /// One ride scenario's outcome, mirrored field for field by the WGSL kernel.
    struct RideOutcome;
    /// The ride model's outputs, in struct order.
    const RIDE_OUTPUTS;
    chest_awx: OutputKind::Real, "m/s^2",
        "Chest fore-aft (x) acceleration, Wd-weighted RMS over the record.";
    chest_awy: OutputKind::Real, "m/s^2",
        "Chest lateral (y) acceleration, Wd-weighted RMS.";
    chest_awz: OutputKind::Real, "m/s^2",
        "Chest vertical (z) acceleration, Wk-weighted RMS.";
    head_awx: OutputKind::Real, "m/s^2",
        "Head fore-aft (x) acceleration, Wd-weighted RMS.";
    head_awy: OutputKind::Real, "m/s^2",
        "Head lateral (y) acceleration, Wd-weighted RMS.";
    head_awz: OutputKind::Real, "m/s^2",
        "Head vertical (z) acceleration, Wk-weighted RMS.";
    chest_av: OutputKind::Real, "m/s^2",
        "Chest total value a_v = (1.4² a_wx² + 1.4² a_wy² + a_wz²)^½ (Luo et al. §3.1)."
        => Headline::quantiles(1).ranked(2);
    head_av: OutputKind::Real, "m/s^2",
        "Head total value a_v, the same factors."
        => Headline::quantiles(2).ranked(1);
    comfort_class: OutputKind::Label(COMFORT_CLASSES), "label",
        "Luo et al. Table 1 class of the larger of chest_av and head_av (where two ranges overlap, the more severe).";
    annoyance_chest_pct: OutputKind::Real, "%",
        "Annoyance rate of chest_av (Luo et al. §3.2, the reading that reproduces its Tables 4–5).";
    annoyance_head_pct: OutputKind::Real, "%",
        "Annoyance rate of head_av."
        => Headline::quantiles(3);
    pitch_max_deg: OutputKind::Real, "deg",
        "Frame pitch of largest magnitude from level, signed (positive nose-down)."
        => Headline::quantiles(4);
    roll_max_deg: OutputKind::Real, "deg",
        "Frame roll of largest magnitude from level, signed (positive left side down)."
        => Headline::quantiles(5);
    roll_limit_deg: OutputKind::Real, "deg",
        "Static roll limit α1 (Luo et al. §2.1, corrected; rigid frame on compliant tyres).";
    roll_margin_deg: OutputKind::Real, "deg",
        "roll_limit_deg minus the largest |roll| the run reached."
        => Headline::quantiles(6);
    pitch_limit_up_deg: OutputKind::Real, "deg",
        "Rearward-tip limit facing uphill, arctan(a/h) (Luo et al. §2.2).";
    pitch_margin_up_deg: OutputKind::Real, "deg",
        "pitch_limit_up_deg minus the largest nose-up pitch reached."
        => Headline::quantiles(7);
    pitch_limit_down_deg: OutputKind::Real, "deg",
        "Forward-tip limit facing downhill, arctan((L − a)/h) (corrected).";
    pitch_margin_down_deg: OutputKind::Real, "deg",
        "pitch_limit_down_deg minus the largest nose-down pitch reached."
        => Headline::quantiles(8);
    slip_angle_up_deg: OutputKind::Real, "deg",
        "Uphill slip angle with the drive wheels where drive_position puts them, castors rolling (Luo et al. §2.2, generalised).";
    slip_margin_up_deg: OutputKind::Real, "deg",
        "slip_angle_up_deg minus the largest nose-up pitch reached.";
    slip_angle_down_deg: OutputKind::Real, "deg",
        "Downhill slip angle, castors rolling, drive wheels held (Luo et al. §2.2, corrected).";
    slip_margin_down_deg: OutputKind::Real, "deg",
        "slip_angle_down_deg minus the largest nose-down pitch reached.";
    wheel_load_min_n: OutputKind::Real, "N",
        "Smallest normal load any wheel carried during the run (0: it left the ground)."
        => Headline::quantiles(9);
    lift_off: OutputKind::Bool, "bool",
        "A wheel left the ground during the run."
        => Headline::probability(1);
    status: OutputKind::Label(RIDE_STATUSES), "label",
        "\"ok\", or why the scenario failed: \"nonfinite\", \"unstable\" (left the small-angle model's reach, or cannot stand: an unstable static equilibrium, a CG outside the wheelbase), \"no_profile\" (profile = \"file\" without a table), \"step_too_long\" (dt_ms too long for the wheel hop).";
}

/// Looks a ride output up by name.
pub fn ride_output(name: &str) -> Option<(usize, &'static OutputSpec)> {
    RIDE_OUTPUTS
        .iter()
        .enumerate()
        .find(|(_, s)| s.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comfort_labels_follow_the_comfort_module() {
        assert_eq!(COMFORT_CLASSES.len(), ComfortClass::ALL.len());
        for (i, c) in ComfortClass::ALL.into_iter().enumerate() {
            assert_eq!(COMFORT_CLASSES[i], c.label());
            assert_eq!(comfort_code(c), i as u32);
        }
    }

    #[test]
    fn struct_is_one_scalar_per_output() {
        assert_eq!(
            std::mem::size_of::<RideOutcome<f32>>(),
            4 * RIDE_OUTPUTS.len()
        );
        let mut names: Vec<_> = RIDE_OUTPUTS.iter().map(|s| s.name).collect();
        names.sort();
        let n = names.len();
        names.dedup();
        assert_eq!(n, names.len());
    }
}
