// Instantiate the model for incompressible single-phase solvers, the same
// way OpenFOAM instantiates its own laminar models
#include "turbulentTransportModels.H"
#include "shearThickening.H"

makeLaminarModel(shearThickening);
