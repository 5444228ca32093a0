"""The fit's output in OpenFOAM: the shearThickeningCoeffs block of `shearthickening
fit`, pasted into a case, reproduces what the fit predicts.

* wide gap: torque data (R2/R1 = 2) fitted through the model's wide-gap
  solution; the wedge (cases/wideGapCouette) with the fitted block gives the
  fitted torque within its own time error;
* plane Couette (cases/couette): the worked example of the README, from the
  CSV in docs/fit_example/ to the steady wall stress.
"""
import math

import numpy as np

from shearthickening import fit, fitreport, rheodata, spatial, foamcase, casecheck
from shearthickening import fitexample as ex
from shearthickening.cases import runCase
import shearthickening as st
import pytest

pytestmark = pytest.mark.foam   # runs OpenFOAM


def test_wide_gap_fit_torque_on_the_openfoam_wedge(tmp_path):
    # Case units (etaS = density = 1, so nu = 1; R1 = 1, R2 = 2, depth 0.1), truth
    # away from the paper's values in alpha, chi0 and the jamming points; 1 % noise
    # on the torque over Omega 0.002..0.4. phi and beta (which alone set the steady
    # <nn>) are the paper's, because the case starts from the paper's steady <nn>:
    # with beta = 40 the torque still fell 3 % over the last 0.1/Omega of the run.
    # The wedge's steady torque does not depend on dt (balanced split of the nn
    # update and its advection), so what is left is the mesh error (n = 20, 1.5e-3
    # measured on the paper's parameters). The fitted PiStar is not 1, so the case
    # runs at the same reduced rate as the data. Measured: -1.41e-3 at 200 steps
    # per 1/Omega, -1.40e-3 at 800 of the fitted model's torque (before the
    # balanced split -2.25 % and -0.67 %).
    true = dict(phi=0.56, alpha=100.0, chi0=3.0, beta=50.0, xiJ1=0.9, xiJ2=0.785, PiStar=1.0)
    p = st.Parameters(etaS=1.0, **true)
    Om = np.array([0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.4])
    rng = np.random.default_rng(21)
    T = spatial.wideGapTorque(p, Om, 1.0, 2.0, 0.1) * np.exp(0.01 * rng.standard_normal(Om.size))
    free = ["PiStar", "xiJ1", "xiJ2"]
    res = fit.fit(fit.Data(torque=rheodata.Torque("t", Om, T), R1=1.0, R2=2.0, height=0.1), 1.0, free,
                  dict(true, PiStar=0.3, xiJ1=0.88, xiJ2=0.78), nStarts=3)
    block = fitreport.coeffsBlock(res, 1.0, 1.0)
    tau = {}
    for sp in (200, 800):
        case, _, _ = runCase("wideGapCouette", tmp_path / f"s{sp}", "Omega=0.1", "t1=1", f"stepsPerUnit={sp}",
                             edit=lambda c: foamcase.pasteCoeffs(c, block))
        t, tauSeries = casecheck.torqueSeries(case)
        assert np.all(np.isfinite(tauSeries))
        tau[sp] = tauSeries[-1]
    want = spatial.wideGapTorque(res.params, [0.1], 1.0, 2.0, 1.0)[0] / (2 * math.pi)   # tau1
    e200, e800 = tau[200] / want - 1, tau[800] / want - 1
    assert abs(tau[200] / tau[800] - 1) < 1e-4, (e200, e800)     # no time-step error
    assert abs(e800) < 3e-3, (e200, e800)                          # the mesh error


def test_worked_example_csv_to_couette(tmp_path):
    # README's example: docs/fit_example/flow_curve.csv (what scripts/fit_example.py
    # make writes) fitted by the command, the block pasted into cases/couette at
    # gap 1 mm and 300 1/s. Plane Couette's steady state is exact on the mesh (a
    # linear profile, uniform stress), so the wall stress times the density is the
    # fitted model's stress to the decay of the start-up by strain 10 (measured
    # 3.7e-9); the data there scatter by their 2 % noise.
    assert ex.make(tmp_path / "again.csv").read_text() == ex.CSV.read_text()
    coeffs, js, text = ex.fitCsv(tmp_path)
    assert "PiStar" in text
    import json
    v = json.loads(js.read_text())
    for k in ("PiStar", "xiJ1", "xiJ2"):
        assert abs(v["parameters"][k] - ex.TRUTH[k]) < 3 * v["std"][k], (k, v["parameters"][k], v["std"][k])
    p = st.Parameters(etaS=ex.ETAS, **v["parameters"])
    model = ex.ETAS * ex.RATE * (1 + fit.steadyShear(p, np.array([ex.RATE * ex.ETAS / p.PiStar]))[0]["eta_r"][0, 0])
    case, tau = ex.couette(coeffs.read_text(), tmp_path / "couette", nCells=10)
    for wall, t in tau.items():
        assert abs(t / model - 1) < 1e-6, (wall, t, model)
    data = rheodata.readFlowCurve(ex.CSV, {"rate": "Shear Rate [1/s]", "viscosity": "Viscosity [Pa.s]"})
    near = np.interp(np.log(ex.RATE), np.log(data.rate), np.log(data.viscosity))
    assert abs(np.log(tau["top"] / ex.RATE) - near) < 3 * 0.02
