//! What the model needs to run, and nothing of the application's settings (the step, the
//! route, the mirror, the keys, the climates live in `config`, which builds these).

use super::cabin::{AmbientParams, CabinParams};
use super::comfort::ComfortParams;
use super::condensation::CondensationParams;
use super::control::ControlParams;
use super::convection::ConvectionParams;
use super::glazing::GlazingParams;
use super::hvac::HvacParams;
use super::hvac::heat_source::EvParams;
use super::model::SolverParams;
use super::occupants::OccupantParams;
use super::powertrain::EngineParams;
use super::radiation::RadiationParams;
use super::sun::SunParams;
use super::surface::Surfaces;
use super::vehicle::VehicleParams;
use super::ventilation::VentilationParams;

/// Every parameter of the model, by part (each section is the config section of its name).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelParams {
    /// How the model is integrated (config `sim.integrator`, `sim.tol`).
    pub solver: SolverParams,
    pub ambient: AmbientParams,
    pub cabin: CabinParams,
    pub surfaces: Surfaces,
    pub occupants: OccupantParams,
    pub ventilation: VentilationParams,
    pub hvac: HvacParams,
    pub control: ControlParams,
    pub convection: ConvectionParams,
    pub sun: SunParams,
    pub vehicle: VehicleParams,
    pub engine: EngineParams,
    pub ev: EvParams,
    pub condensation: CondensationParams,
    /// The occupant whose comfort the signals report (not part of the heat balance).
    pub comfort: ComfortParams,
    /// Long wave of the walls (config `[radiation]`) and glass optics (`[glazing]`).
    pub radiation: RadiationParams,
    pub glazing: GlazingParams,
}

impl ModelParams {
    /// Every range, in the order of the config's sections; the first failure names its key.
    pub fn validate(&self) -> Result<(), String> {
        self.ambient.validate()?;
        self.cabin.validate()?;
        self.surfaces.validate()?;
        self.occupants.validate()?;
        self.ventilation.validate()?;
        self.hvac.validate()?;
        self.control.validate(self.hvac.fan_max_kg_s)?;
        self.convection.validate()?;
        self.sun.validate()?;
        self.vehicle.validate()?;
        self.engine.validate()?;
        self.ev.validate()?;
        self.condensation.validate()?;
        self.comfort.validate()?;
        self.radiation.validate()?;
        self.glazing.validate()?;
        self.surfaces.validate_optics(&self.glazing)
    }
}
