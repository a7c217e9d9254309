//! `detector`: sensorless collision detection with the energy residual σ (paper eq. 11), the
//! momentum residual r (eq. 15) and a reduced-order velocity observer (eq. 19).
#![warn(missing_docs)]

pub mod bounds;
pub mod collision;
pub mod control;
pub mod cycle;
pub mod detection;
pub mod estimate;
pub mod experiment;
pub mod identification;
pub mod kinematics;
pub mod linalg;
pub mod report;
pub mod residual;
pub mod scenario;
pub mod sensor;
pub mod simulation;
pub mod sweep;
pub mod trajectory;

#[cfg(test)]
mod test_model;
