//! `detector`: sensorless collision detection with the energy residual σ (paper eq. 11), the
//! momentum residual r (eq. 15) and a reduced-order velocity observer (eq. 19).

pub mod bounds;
pub mod kinematics;
pub mod trajectory;
