//! Static stability limits of the wheelchair–occupant system (Luo et al. §2):
//! the roll limit α1 with suspension and tyre compliance, the pitch (tip)
//! limits uphill and downhill, and the slip angles uphill and downhill.
//!
//! Each limit is re-derived from its force and moment balance; where seed
//! 001's printed formula fails a check it is corrected here, and
//! docs/ride.md §4 sets the printed form beside the corrected one. In short:
//!
//! * **Pitch, uphill** `tan β = a/h`: as printed.
//! * **Pitch, downhill** `tan β = (L − a)/h`: the seed says "the same as
//!   uphill", true only with the CG midway between the axles.
//! * **Slip, uphill**: the printed `tan β1 = (2μ1 a − μ1 L)/(2hμ1 − L)` is
//!   the rear-drive case with one coefficient μ1 for both traction and
//!   rolling resistance; [`uphill_slip_angle`] keeps the two apart and lets
//!   either axle drive.
//! * **Slip, downhill**: the printed `tan β2 = (μ1 − μ2)a/((μ1 − μ2)h − L)`
//!   gives β2 = 0 for μ1 = μ2 = μ, where the balance gives tan β = μ: its
//!   numerator lost the term μ1 L, and its lever arm is the CG's distance
//!   to the front axle, L − a, not a. Corrected:
//!   `tan β2 = (μ1 a + μ2 (L − a)) / (L − (μ1 − μ2) h)`.
//! * **Roll**: the sprung mass's moment about the roll centre uses its
//!   height above the roll centre h1, not its height above the ground h,
//!   and acts on the suspension's own roll Φ2 (the seed writes Φ1, the
//!   axle's roll on the tyres); so the h in `K_r/(G_s h cos α1)` of the
//!   final equation is h1. The printed roll stiffness `k_s (Bm/n)²` counts
//!   both sides' springs twice: [`suspension_roll_stiffness`].
//!
//! Angles are in radians; lengths in m; weights (G = m g) in N; stiffnesses
//! in N/m (linear) and N·m/rad (angular).

/// The longitudinal geometry for the pitch and slip limits (Luo et al. Fig. 1D–E).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PitchGeometry {
    /// a: horizontal distance from the combined CG to the rear axle, m.
    pub cg_to_rear_axle_m: f64,
    /// h: height of the combined CG above the ground, m.
    pub cg_height_m: f64,
    /// L: wheelbase (rear axle to front castor axle), m.
    pub wheelbase_m: f64,
}

impl PitchGeometry {
    /// The CG's distance to the front axle, L − a.
    fn cg_to_front_axle_m(&self) -> f64 {
        self.wheelbase_m - self.cg_to_rear_axle_m
    }
}

/// Rearward tipping limit facing uphill: the front wheels unload when the
/// moment of G sin β at height h about the rear contact exceeds that of
/// G cos β at lever a: `F_front L = G (a cos β − h sin β) ≥ 0` ⇒ tan β ≤ a/h.
pub fn uphill_pitch_limit(g: &PitchGeometry) -> f64 {
    g.cg_to_rear_axle_m.atan2(g.cg_height_m)
}

/// Forward tipping limit facing downhill, about the front contact:
/// `F_rear L = G ((L − a) cos β − h sin β) ≥ 0` ⇒ tan β ≤ (L − a)/h.
/// (Luo et al. say "the same as uphill": only for a = L/2.) This is
/// docs/brief.md's `tip_threshold_g` statics on a slope.
pub fn downhill_pitch_limit(g: &PitchGeometry) -> f64 {
    g.cg_to_front_axle_m().atan2(g.cg_height_m)
}

/// Which wheels drive.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DriveAxle {
    /// Rear wheels drive, front castors roll (the case Luo et al. print).
    Rear,
    /// Front wheels drive, rear wheels roll (Luo et al.'s prototype).
    Front,
    /// Every wheel drives.
    All,
}

/// Steepest slope the chair can climb at constant speed without its driven
/// wheels slipping back.
///
/// Normal loads facing uphill (moments about each contact):
/// `N_rear = G ((L − a) cos β + h sin β)/L`, `N_front = G (a cos β − h sin β)/L`.
/// The driven wheels' adhesion must carry the slope and the free wheels'
/// rolling resistance: `μ N_driven ≥ f N_free + G sin β`, so
///
/// * rear drive: `tan β ≤ (μ (L − a) − f a) / (L − (μ + f) h)`
///   — with μ = f = μ1 exactly Luo et al.'s `(2μ1 a − μ1 L)/(2hμ1 − L)`;
/// * front drive: `tan β ≤ (μ a − f (L − a)) / (L + (μ + f) h)`;
/// * all-wheel drive: `tan β ≤ μ`.
///
/// `mu` is the tyre–ground adhesion coefficient, `rolling` the rolling
/// resistance coefficient of the free wheels. Returns 0 when the chair
/// cannot even hold the level (numerator ≤ 0) and π/2 when weight transfer
/// onto the driven axle grows faster than the demand (denominator ≤ 0): then
/// tipping, [`uphill_pitch_limit`], governs. The balance assumes both axles
/// loaded, so the result means something only up to the pitch limit.
pub fn uphill_slip_angle(g: &PitchGeometry, drive: DriveAxle, mu: f64, rolling: f64) -> f64 {
    let (a, h, l) = (g.cg_to_rear_axle_m, g.cg_height_m, g.wheelbase_m);
    let (num, den) = match drive {
        DriveAxle::Rear => (mu * (l - a) - rolling * a, l - (mu + rolling) * h),
        DriveAxle::Front => (mu * a - rolling * (l - a), l + (mu + rolling) * h),
        DriveAxle::All => (mu, 1.0),
    };
    slope_angle(num, den)
}

/// Steepest slope the chair can stand on (or descend at constant speed)
/// facing downhill without sliding.
///
/// Normal loads facing downhill: `N_front = G (a cos β + h sin β)/L`,
/// `N_rear = G ((L − a) cos β − h sin β)/L`. The retarding forces must hold
/// the slope: `μ1 N_front + μ2 N_rear ≥ G sin β`, so
///
/// `tan β2 ≤ (μ1 a + μ2 (L − a)) / (L − (μ1 − μ2) h)`.
///
/// `mu_front` (Luo et al.'s μ1) is the front wheels' retarding coefficient
/// (rolling resistance of free castors), `mu_rear` (μ2) the rear wheels'
/// (static friction when braked). Checks: μ1 = μ2 = μ gives tan β = μ (the
/// printed formula gives 0); h = 0 gives the static-load-weighted mean
/// coefficient. Clamped to [0, π/2] like [`uphill_slip_angle`]; meaningful
/// up to [`downhill_pitch_limit`].
pub fn downhill_slip_angle(g: &PitchGeometry, mu_front: f64, mu_rear: f64) -> f64 {
    let (a, h, l) = (g.cg_to_rear_axle_m, g.cg_height_m, g.wheelbase_m);
    slope_angle(
        mu_front * a + mu_rear * (l - a),
        l - (mu_front - mu_rear) * h,
    )
}

/// β with tan β = num/den from a condition `num cos β ≥ den sin β`,
/// restricted to [0, π/2]: 0 if it fails on the level, π/2 if it never fails.
fn slope_angle(num: f64, den: f64) -> f64 {
    if num <= 0.0 {
        0.0
    } else if den <= 0.0 {
        std::f64::consts::FRAC_PI_2
    } else {
        num.atan2(den)
    }
}

/// Roll stiffness of an independent suspension from its springs (Luo et al.
/// Fig. 1C): a spring of stiffness `k_s` (N/m) at lateral distance `m` from
/// the chair's plane of symmetry acts at the wheel, at distance `n`, as a
/// wheel rate `k_s (m/n)²`; a body roll dΦ deflects each side's wheel rate
/// by ±(B/2) dΦ, so `K_r = 2 k_s (m/n)² (B/2)² = ½ k_s (B m/n)²` (N·m/rad).
/// Luo et al. print `k_s (B m/n)²`: they apply their two-sided rate
/// `2 k_s (m/n)²` at each side, counting the springs twice. With n = B/2
/// this is `2 k_s m²`, the direct count (each spring deflects m dΦ).
pub fn suspension_roll_stiffness(k_s: f64, m: f64, n: f64, track_m: f64) -> f64 {
    0.5 * k_s * (track_m * m / n).powi(2)
}

/// The transverse (roll) model of Luo et al. §2.1, Fig. 1A: sprung mass on a
/// suspension of roll stiffness K_r about a roll centre, unsprung mass on
/// tyres of vertical stiffness k_t per side, on a side slope of angle α.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RollModel {
    /// G_s: weight of the sprung mass (frame, seat and occupant), N.
    pub sprung_weight_n: f64,
    /// G_u: weight of the unsprung mass (wheels, axles), N.
    pub unsprung_weight_n: f64,
    /// B: track (lateral distance between the wheel contacts), m.
    pub track_m: f64,
    /// h: height of the sprung CG above the ground, m.
    pub sprung_cg_height_m: f64,
    /// h2: height of the roll centre above the ground, m (h1 = h − h2).
    pub roll_centre_height_m: f64,
    /// h3: height of the unsprung CG above the ground, m.
    pub unsprung_cg_height_m: f64,
    /// K_r: suspension roll stiffness, N·m/rad (∞ for a rigid frame).
    pub roll_stiffness_nm_per_rad: f64,
    /// k_t: vertical stiffness of the tyres of one side, N/m (∞ for rigid).
    pub tyre_stiffness_n_per_m: f64,
}

/// The quasi-static roll state on a side slope (small deflections).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RollState {
    /// Φ1: roll of the axle on the tyres (toward the downhill side), rad.
    pub axle_roll_rad: f64,
    /// Φ2: roll of the sprung mass relative to the axle, rad.
    pub suspension_roll_rad: f64,
    /// F1: normal load on the uphill tyres, N (≤ 0: lifted off).
    pub uphill_load_n: f64,
    /// F2: normal load on the downhill tyres, N.
    pub downhill_load_n: f64,
}

impl RollModel {
    fn weight(&self) -> f64 {
        self.sprung_weight_n + self.unsprung_weight_n
    }

    /// h1: the sprung CG's height above the roll centre.
    fn h1(&self) -> f64 {
        self.sprung_cg_height_m - self.roll_centre_height_m
    }

    /// h_g = (G_u h3 + G_s h)/G: the whole chair's CG height.
    pub fn cg_height_m(&self) -> f64 {
        (self.unsprung_weight_n * self.unsprung_cg_height_m
            + self.sprung_weight_n * self.sprung_cg_height_m)
            / self.weight()
    }

    /// The rigid-body limit tan α = B/(2 h_g): the combined CG over the
    /// downhill contact.
    pub fn rigid_roll_limit(&self) -> f64 {
        (0.5 * self.track_m).atan2(self.cg_height_m())
    }

    /// The equilibrium on a slope α from the two moment balances, linear
    /// in the small deflections Φ1, Φ2 (lateral CG shifts in the slope
    /// frame: unsprung h3 Φ1, roll centre h2 Φ1, sprung h Φ1 + h1 Φ2):
    ///
    /// * sprung mass about the roll centre:
    ///   `K_r Φ2 = G_s h1 (sin α + (Φ1 + Φ2) cos α)`;
    /// * whole chair about the track's mid-point on the ground, with the
    ///   tyre load difference `F2 − F1 = k_t B Φ1`:
    ///   `k_t B² Φ1/2 = (G_u h3 + G_s h)(sin α + Φ1 cos α) + G_s h1 Φ2 cos α`;
    ///
    /// and `F1 + F2 = G cos α`. Returns `None` if the deflections have no
    /// stable solution (the suspension or tyres too soft to hold the level).
    pub fn equilibrium(&self, alpha: f64) -> Option<RollState> {
        let (s, c) = alpha.sin_cos();
        let (gs, gu) = (self.sprung_weight_n, self.unsprung_weight_n);
        let h1 = self.h1();
        let kt = self.tyre_stiffness_n_per_m;
        let b = self.track_m;
        let mh = gu * self.unsprung_cg_height_m + gs * self.sprung_cg_height_m;
        // [p11 p12; p21 p22] (Φ1, Φ2) = (r1, r2), each row divided by its
        // stiffness so that infinite stiffnesses are exact (rows → Φ = 0).
        let kr = self.roll_stiffness_nm_per_rad;
        let (p11, p12, r1) = (
            1.0 - 2.0 * mh * c / (kt * b * b),
            -2.0 * gs * h1 * c / (kt * b * b),
            2.0 * mh * s / (kt * b * b),
        );
        let (p21, p22, r2) = (-gs * h1 * c / kr, 1.0 - gs * h1 * c / kr, gs * h1 * s / kr);
        let det = p11 * p22 - p12 * p21;
        if !(det > 0.0 && p11 > 0.0 && p22 > 0.0) {
            return None;
        }
        let phi1 = (r1 * p22 - p12 * r2) / det;
        let phi2 = (p11 * r2 - p21 * r1) / det;
        let half = 0.5 * self.weight() * c;
        let dload = 0.5 * kt * b * phi1;
        // k_t = ∞ makes kt·Φ1 ∞·0: take the load transfer from the moment
        // balance instead, (F2 − F1) B/2 = moment of the weights.
        let dload = if dload.is_finite() {
            dload
        } else {
            (mh * (s + phi1 * c) + gs * h1 * phi2 * c) / b
        };
        Some(RollState {
            axle_roll_rad: phi1,
            suspension_roll_rad: phi2,
            uphill_load_n: half - dload,
            downhill_load_n: half + dload,
        })
    }

    /// The residual of Luo et al.'s final roll-limit equation with h1 in the
    /// suspension term (corrected), divided by k_t B so rigid tyres work:
    ///
    /// `R(α) = (G cos²α/(k_t B) + sin α) M(α) − ½ B G cos α`,
    /// `M(α) = G h_g + G_s h1 / (K_r/(G_s h1 cos α) − 1)`.
    ///
    /// It follows from [`Self::equilibrium`] by eliminating Φ2 and setting
    /// F1 = 0 (Φ1 = G cos α/(k_t B)). Negative while the uphill wheels stay
    /// down. The seed's printed form has h for h1 inside `K_r/(G_s h cos α)`.
    pub fn roll_limit_residual(&self, alpha: f64) -> f64 {
        let (s, c) = alpha.sin_cos();
        let g = self.weight();
        let gs = self.sprung_weight_n;
        let h1 = self.h1();
        // G_s h1/(K_r/(G_s h1 cos α) − 1) = (G_s h1)² cos α/(K_r − G_s h1 cos α):
        // → 0 for a rigid suspension without ∞/∞.
        let suspension = (gs * h1).powi(2) * c / (self.roll_stiffness_nm_per_rad - gs * h1 * c);
        let m = g * self.cg_height_m() + suspension;
        (g * c * c / (self.tyre_stiffness_n_per_m * self.track_m) + s) * m
            - 0.5 * self.track_m * g * c
    }

    /// The roll limit α1: the side slope at which the uphill wheels lift
    /// (F1 = 0), from [`Self::roll_limit_residual`] by bisection on
    /// [0, B/(2 h_g)] — compliance only lowers the rigid limit, and R ≥ 0 at
    /// the rigid limit. 0 when the chair cannot stand level (suspension roll
    /// stiffness at or below G_s h1, or tyres with k_t B²/2 at or below the
    /// gravity moment M(0)).
    pub fn roll_limit(&self) -> f64 {
        let gs_h1 = self.sprung_weight_n * self.h1();
        if self.roll_stiffness_nm_per_rad <= gs_h1 || self.roll_limit_residual(0.0) >= 0.0 {
            return 0.0;
        }
        let (mut lo, mut hi) = (0.0, self.rigid_roll_limit());
        if self.roll_limit_residual(hi) < 0.0 {
            // Cannot happen for h1 ≥ 0 (M ≥ G h_g); a roll centre above the
            // sprung CG is outside the model.
            return hi;
        }
        while hi - lo > 1e-14 {
            let mid = 0.5 * (lo + hi);
            if self.roll_limit_residual(mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_angle_edges() {
        assert_eq!(slope_angle(-1.0, 1.0), 0.0);
        assert_eq!(slope_angle(1.0, -1.0), std::f64::consts::FRAC_PI_2);
        assert!((slope_angle(1.0, 1.0) - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
    }
}
