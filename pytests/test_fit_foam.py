"""The fit's output in OpenFOAM: the shearThickeningCoeffs block of `shearthickening
fit`, pasted into a case, reproduces what the fit predicts.

* wide gap: torque data (R2/R1 = 2) fitted through the model's wide-gap
  solution; the wedge (cases/wideGapCouette) with the fitted block gives the
  fitted torque within its own time error;
* plane Couette (cases/couette): the worked example of the README, from the
  CSV in docs/fit_example/ to the steady wall stress;
* `--case`: the cases the fit writes (plane Couette with the regularised model
  and jamming limit; wide gap at the data's radii), run by their own Allrun.
"""
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

from shearthickening import fit, fitcase, fitreport, rheodata, spatial, foamcase, casecheck
from shearthickening.cli import main
from shearthickening.params import fromCoeffsDict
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


def _runShipped(case):
    r = foamcase.run("./Allrun > log.Allrun 2>&1", case, check=False)
    assert r.returncode == 0, (Path(case) / "log.Allrun").read_text()[-3000:]


def test_fit_case_with_regularisation_and_jamming_limit_runs_the_fitted_stress(tmp_path):
    # issue 24 item 3: fit with the regularised model (gammaXi, ell) and jamming
    # limit (chiMax) from a file as an instrument writes it (';', decimal comma,
    # mPa·s); --case writes plane Couette with every entry of the fitted model
    # (toCoeffsDict) and nu; the shipped Allrun runs it at a thickened rate
    # (gammaDot_r 0.06). Plane Couette's steady state is uniform on the mesh, so the
    # wall stress is the fitted model's to the start-up's decay (measured 3.4e-9).
    true = dict(phi=0.56, alpha=100.0, chi0=3.0, beta=40.0, xiJ1=0.9, xiJ2=0.77, PiStar=50.0)
    p = st.Parameters(etaS=1e-3, gammaXi=0.005, ell=1e-5, chiMax=1e4, **true)
    rates = np.logspace(-1, 4.5, 30)
    eta = 1e-3 * (1 + fit.steadyShear(p, rates * 1e-3 / 50.0)[0]["eta_r"][:, 0])
    eta *= np.exp(0.01 * np.random.default_rng(31).standard_normal(rates.size))
    csv = tmp_path / "fc.csv"
    csv.write_text("Shear Rate [1/s];Viscosity [mPa·s]\n" + "".join(
        f"{g:.6g};{1e3 * e:.6g}\n".replace(".", ",") for g, e in zip(rates, eta)))
    case, cf = tmp_path / "case", tmp_path / "coeffs"
    rc = main(["fit", "--flow-curve", str(csv), "--etaS", "1e-3", "--alpha", "100", "--chi0", "3", "--beta", "40",
               "--gammaXi", "0.005", "--ell", "1e-5", "--chiMax", "1e4", "--fit", "PiStar,xiJ1,xiJ2", "--starts", "2",
               "--density", "1000", "--coeffs", str(cf), "--case", str(case), "--case-at", "3000", "--gap", "1e-4"])
    assert rc == 0
    block = dict(re.findall(r"^\s+(\w+)\s+([^;]+);", cf.read_text(), flags=re.M))
    kin = fromCoeffsDict(block, etaS=1e-6)
    assert (block["jamming"], block["regularisation"]) == ("limit", "xiRelaxation")
    assert (kin.chiMax, kin.gammaXi, kin.ell) == (1e4, 0.005, 1e-5)
    info = json.loads((case / "case.json").read_text())
    _runShipped(case)
    ws = foamcase.wallShearStress(case)
    for wall, (t, v) in ws.items():
        tau = 1000.0 * abs(v[-1][0])
        assert abs(tau / info["wall_shear_stress_Pa"] - 1) < 1e-6, (wall, tau, info)


def test_fit_case_wide_gap_runs_as_shipped(tmp_path):
    # torque in mN·m against speed in rpm (units from the headers), a glycerol-like
    # solvent (1 Pa s, 1260 kg/m^3); --case writes the wedge at the data's radii with
    # the fitted steady state as initial fields; at the data's first point (Reynolds
    # number 1e-4) the shipped run's torque is the fitted model's to the mesh error of
    # 20 cells (measured -1.0e-3 on the same model in reduced units)
    true = dict(phi=0.56, alpha=100.0, chi0=3.0, beta=50.0, xiJ1=0.9, xiJ2=0.785, PiStar=50.0)
    p = st.Parameters(etaS=1.0, **true)
    Om = np.logspace(-3, 1, 20)
    T = spatial.wideGapTorque(p, Om, 0.01, 0.02, 0.03) * np.exp(0.01 * np.random.default_rng(32).standard_normal(20))
    csv = tmp_path / "T.txt"
    csv.write_text("Speed [rpm]\tTorque [mN·m]\n" + "".join(
        f"{w * 30 / math.pi:.7g}\t{1e3 * t:.7g}\n" for w, t in zip(Om, T)))
    case = tmp_path / "case"
    rc = main(["fit", "--torque", str(csv), "--R1", "0.01", "--R2", "0.02", "--height", "0.03", "--etaS", "1",
               "--alpha", "100", "--chi0", "3", "--beta", "50", "--fit", "PiStar,xiJ1,xiJ2", "--starts", "2",
               "--density", "1260", "--case", str(case)])
    assert rc == 0
    info = json.loads((case / "case.json").read_text())
    assert info["Omega_rad_s"] == pytest.approx(Om[0], rel=1e-6) and not info["warnings"]
    _runShipped(case)
    assert abs(fitcase.torqueOf(case) / info["torque_Nm"] - 1) < 3e-3
