//! Numbers: the [`real::Real`] trait (f32, f64 and eight-lane SIMD
//! [`real::Lanes`]) the models are generic over, the 2-D vector. No
//! model code: a model uses these, never the other way round.

pub mod real;
pub mod vec2;
