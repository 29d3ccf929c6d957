//! Ride comfort and stability of the wheelchair–occupant system on uneven
//! pavement (Luo et al. 2023; docs/brief.md §3), as functions usable on
//! any signal or geometry:
//!
//! * [`weighting`]: the ISO 2631-1 frequency weightings Wk, Wd, Wc, We, Wj,
//!   Wf, analog and digital;
//! * [`iso2631`]: weighted RMS, running RMS and MTVV, VDV, total value a_v,
//!   the comfort class of Luo et al. Table 1;
//! * [`annoyance`]: the annoyance rate of Luo et al. §3.2;
//! * [`stability`]: roll, pitch and slip limits of Luo et al. §2.
//!
//! The derivations, the checks against the standard's tables and the seed's
//! Tables 4–5, and the corrections to the seed's printed formulas are in
//! docs/ride.md.

pub mod annoyance;
pub mod iso2631;
pub mod stability;
pub mod weighting;

pub use annoyance::Annoyance;
pub use iso2631::{ComfortClass, ComfortSite, Evaluation, evaluate};
pub use weighting::{Weighting, WeightingError, WeightingFilter};
