//! The flexible structure as ElastoDyn models it (Jonkman 2007, NREL/TP-500-41958): assumed
//! bending modes of the tower and the blades and the drivetrain's torsion.
//!
//! - [`beam`]: distributed properties of towers and blades and the data file naming them;
//! - [`floating`]: the floating platform as the tower base's support (BModes' floating base);
//! - [`modes`]: mode shapes computed from those properties (a finite-element cantilever, as
//!   BModes) and the ElastoDyn polynomial fitted to them;
//! - [`generalised`]: ElastoDyn's generalised mass, stiffness and damping of the modes;
//! - [`system`]: the linearised structural model of the land-based turbine and its natural
//!   modes;
//! - [`tower`]: the flexible tower's modes in the coupled model of the floating turbine;
//! - [`blade`]: the flexible blades' flap and edge modes in the coupled model;
//! - [`drivetrain`]: the drivetrain's torsion DOF in the coupled model.

pub mod beam;
pub mod blade;
pub mod drivetrain;
pub mod floating;
pub mod generalised;
pub mod modes;
pub mod system;
pub mod tower;
