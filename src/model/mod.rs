//! The physics: one module per load model, each a set of pure functions of
//! (parameters, state, time) → loads, in SI units and f64.
//!
//! Conventions shared by every module (see [`frame`]):
//! - inertial axes: x downwind (wind and waves at 0° travel along +x), y to port, z up,
//!   origin on the undisplaced platform centreline at the still-water level (SWL);
//! - the platform reference point (PRP) is the body-frame origin: centreline at SWL, as
//!   OpenFAST reports platform motions;
//! - loads are returned as a [`frame::Wrench`]: force and moment about the displaced PRP,
//!   both in inertial axes, so that every model's loads simply add.

pub mod airfoil;
pub mod bem;
pub mod catenary;
pub mod controller;
pub mod coupled;
pub mod divergence;
pub mod dynamic_inflow;
pub mod energy;
pub mod frame;
pub mod hydrostatics;
pub mod morison;
pub mod rigid_body;
pub mod rk4;
pub mod skew;
pub mod spar;
pub mod structural;
pub mod structure;
pub mod tower_influence;
pub mod trim;
pub mod unsteady_airfoil;
pub mod waves;
pub mod wind;
pub mod wind_field;

/// The physical environment shared by all load models.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Environment {
    /// Gravitational acceleration, m/s².
    pub gravity: f64,
    /// Sea-water density, kg/m³.
    pub water_density: f64,
    /// Air density, kg/m³.
    pub air_density: f64,
    /// Water depth below SWL (seabed at z = −depth), m.
    pub water_depth: f64,
}

impl Default for Environment {
    /// OC3 values (Jonkman 2010, NREL/TP-500-47535; r-test `.fst`): g 9.80665, ρw 1025,
    /// ρa 1.225, depth 320 m.
    fn default() -> Self {
        Self {
            gravity: 9.80665,
            water_density: 1025.0,
            air_density: 1.225,
            water_depth: 320.0,
        }
    }
}
