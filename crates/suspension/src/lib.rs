//! # suspension
//!
//! Numerical core of the `suspension` toolkit: the quarter-car model of the thesis
//! "A model analysis of an active vehicle suspension system using hydraulic control",
//! a continuous-time algebraic Riccati equation (CARE) solver with accuracy diagnostics,
//! a Lyapunov solver, and the LQR designs of thesis chapters 2 and 4.1.
//!
//! The library never prints and never touches files; every quantity is SI and its unit
//! is stated in the name or the doc comment. Errors are typed and carry the offending
//! value with its unit.

pub mod analysis;
pub mod baseline;
pub mod comfort;
pub mod config;
pub mod hydraulic;
pub mod identify;
pub mod linalg;
pub mod lqr;
pub mod ode;
pub mod params;
pub mod quarter_car;
pub mod random;
pub mod riccati;
pub mod road;

pub use nalgebra;
pub use nalgebra::{Complex, DMatrix, DVector};
