"""Reference implementation of the Gillissen-Ness-Peterson-Wilson-Cates (PRL 2019)
constitutive model for shear-thickening suspensions in homogeneous flow.

The physics functions keep the names used by the OpenFOAM library
(``closureContract``, ``splitE``, ``jammingCoordinate``, ...) so that a line of
C++ and a line of Python can be compared directly.
"""
from .params import Parameters, ParameterError
from .local import (closureContract, splitE, jammingCoordinate, frictionFraction,
                    jammingPoint, contactStiffness, particleStress, particlePressure)
from .pressure import solvePi, selectBranch, JammingError
from .microstructure import (operator, steadyState, propagate, integrateSmooth,
                             xiSteadyShear)
from . import flows, protocols

__all__ = [
    "Parameters", "ParameterError", "closureContract", "splitE", "jammingCoordinate",
    "frictionFraction", "jammingPoint", "contactStiffness", "particleStress",
    "particlePressure", "solvePi", "selectBranch", "JammingError", "operator",
    "steadyState", "propagate", "integrateSmooth", "xiSteadyShear", "flows", "protocols",
]
