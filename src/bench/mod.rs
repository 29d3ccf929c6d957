//! What `chairsim bench` measures with, beside the runner itself:
//! [`flops::Counted`], a number that counts the crash model's floating-point
//! operations, for the fraction of the machine's peak.

pub mod flops;
