//! The integration tests of `dynamics-gen`: one test binary, a module per topic.

mod armature_reference;
mod common;
mod derivation;
mod description_errors;
mod forms;
mod fuzz_descriptions;
mod generate;
mod generated_vs_generic;
mod golden;
mod no_alloc;
mod puma560_toolbox;
mod robot_folder;
mod robot_names;
mod simplify_rules;
mod urdf_elbow3r;
mod urdf_errors;
mod urdf_long_chains;
mod urdf_merge;
mod urdf_panda7;
