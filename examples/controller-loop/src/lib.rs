//! A robot's own crate, as a controller links it: the arm's dynamics generated from its URDF
//! at build time (`build.rs`, `panda.toml`), a [`dynamics::DynamicsModel`] like the built-in
//! models, for the detector core. `examples/controller_loop.rs` runs it in a 1 kHz loop.

/// The generated model: [`panda::Panda`] implements `DynamicsModel<7>`, friction and
/// armature included.
#[allow(missing_docs)]
pub mod panda {
    include!(concat!(env!("OUT_DIR"), "/panda.rs"));
}
