//! The finite elements of the paper: the 2-D frame element of the bridge, and the moving
//! wheel, spring-damper and lumped-mass elements of section 4 from which vehicles are built.
pub mod beam;
pub mod mass;
pub mod spring_damper;
pub mod wheel;
