"""A fit that says when it is wrong: goodness of fit, parameters the data do not
fix, likely unit mistakes; `shearthickening fit` then warns, writes no OpenFOAM
block and exits 3 unless told to accept it.

Data: the reference model with test_fit.py's truth, 1 % log-normal noise, seeded.
"""
import json
import math

import numpy as np
import pytest

import shearthickening as st
from shearthickening import fit, fitchecks, rheodata, spatial
from shearthickening.cli import main

ETAS = 1e-3
TRUE = dict(phi=0.56, alpha=100.0, chi0=3.0, beta=40.0, xiJ1=0.9, xiJ2=0.77, PiStar=50.0)
START = dict(TRUE, PiStar=10.0, xiJ1=0.88, xiJ2=0.78)
FREE = ["PiStar", "xiJ1", "xiJ2"]
R1, R2, H = 0.01, 0.02, 0.03


def viscosity(rates, level=0.01, seed=1):
    p = st.Parameters(etaS=ETAS, **TRUE)
    obs, _ = fit.steadyShear(p, rates * ETAS / p.PiStar)
    return ETAS * (1 + obs["eta_r"][:, 0]) * np.exp(level * np.random.default_rng(seed).standard_normal(rates.size))


def flowCsv(path, rates, eta):
    path.write_text("rate,viscosity\n" + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(rates, eta)))
    return str(path)


def cli(tmp_path, csv, *extra):
    cf, js = tmp_path / "coeffs", tmp_path / "fit.json"
    rc = main(["fit", "--flow-curve", csv, "--etaS", str(ETAS), "--alpha", "100", "--chi0", "3", "--beta", "40",
               "--fit", ",".join(FREE), "--starts", "3", "--density", "1000", "--coeffs", str(cf),
               "--json", str(js), *extra])
    return rc, cf, json.loads(js.read_text())


def test_viscosity_in_mpas_is_named_and_refused(tmp_path, capsys):
    # the case: mPa s read as Pa s. Measured: lowest viscosity 2e4 etaS,
    # residual rms 0.44, PiStar 1.6e7 and xiJ2 at its bound
    rates = np.logspace(-1, 4.5, 30)
    csv = flowCsv(tmp_path / "fc.csv", rates, 1e3 * viscosity(rates))
    rc, cf, out = cli(tmp_path, csv)
    err = capsys.readouterr().err
    assert rc == 3 and not cf.exists(), err
    assert "mPa s" in err and "poor fit" in err and "no OpenFOAM block or case written" in err
    assert out["goodness"]["poor"] and out["warnings"]
    rc, cf, _ = cli(tmp_path, csv, "--accept-poor-fit", "--write-undetermined")
    assert rc == 0 and "shearThickeningCoeffs" in cf.read_text()
    # read with its unit the same file is a good fit
    rc, cf, out = cli(tmp_path, csv, "--units", "viscosity=1e-3")
    assert rc == 0 and cf.exists() and not out["warnings"], out["warnings"]


def test_newtonian_plateau_only_names_the_undetermined_and_writes_no_block(tmp_path, capsys):
    # below the onset of friction the data fix one jamming point only; the issue
    # saw xiJ2 = 7.8e-24 +- 97.6 with nothing said
    rates = np.logspace(-1, 1, 20)
    csv = flowCsv(tmp_path / "fc.csv", rates, viscosity(rates))
    rc, cf, out = cli(tmp_path, csv)
    err = capsys.readouterr().err
    assert rc == 3 and not cf.exists()
    assert "not determined by these data" in err and "--write-undetermined" in err
    assert "PiStar" in out["undetermined"] and len(out["undetermined"]) >= 2, out["undetermined"]
    assert not out["goodness"]["poor"]          # the fit itself is fine, the parameters are not
    rc, cf, _ = cli(tmp_path, csv, "--write-undetermined")
    assert rc == 0 and cf.exists()


def test_goodness_on_noise_alone_is_near_one():
    # rms over the point-to-point scatter of the residuals: 30 points of pure noise
    # give about 1 +- 0.13 (von Neumann); 8 draws all well under the limit 2
    rates = np.logspace(-1, 4.5, 30)
    ratios = []
    for seed in range(8):
        flow = rheodata.FlowCurve("s", rates, viscosity(rates, 0.05, seed), "rate")
        res = fit.fit(fit.Data(flow=flow), ETAS, FREE, START, nStarts=1)
        g = fitchecks.goodness(res)
        assert not g["poor"], g
        ratios.append(g["statistic"])
    assert 0.7 < np.mean(ratios) < 1.3, ratios


def test_goodness_catches_a_model_held_at_wrong_values():
    # the jamming points fixed 2 % off: only PiStar fitted, the misfit is smooth
    rates = np.logspace(-1, 4.5, 30)
    flow = rheodata.FlowCurve("s", rates, viscosity(rates), "rate")
    res = fit.fit(fit.Data(flow=flow), ETAS, ["PiStar"], dict(TRUE, xiJ1=0.88, xiJ2=0.785), nStarts=2)
    g = fitchecks.goodness(res)
    assert g["poor"] and g["statistic"] > 2, g


def test_stated_noise_chi2():
    # noise stated right: chi^2 passes; stated 5 times too small: it fails
    rates = np.logspace(-1, 4.5, 30)
    flow = rheodata.FlowCurve("s", rates, viscosity(rates, 0.02), "rate")
    for level, poor in ((0.02, False), (0.004, True)):
        res = fit.fit(fit.Data(flow=flow, noise={"flow": level}), ETAS, FREE, START, nStarts=1)
        g = fitchecks.goodness(res)
        assert g["test"].startswith("chi2") and g["poor"] == poor, g


@pytest.mark.parametrize("what", ["rpm", "mNm"])
def test_torque_in_other_units_is_refused(tmp_path, capsys, what):
    # Omega in rpm read as rad/s: the fit runs xiJ1 past 1 (measured 1.2e7); torque
    # in mN m: the Newtonian reading of the lowest point is 2e4 times the solvent
    p = st.Parameters(etaS=ETAS, **TRUE)
    Om = np.logspace(0, 4, 25)
    T = spatial.wideGapTorque(p, Om, R1, R2, H) * np.exp(0.01 * np.random.default_rng(2).standard_normal(25))
    om, t = (Om * 60 / (2 * math.pi), T) if what == "rpm" else (Om, 1e3 * T)
    csv = tmp_path / "T.csv"
    csv.write_text("Omega,torque\n" + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(om, t)))
    rc = main(["fit", "--torque", str(csv), "--R1", str(R1), "--R2", str(R2), "--height", str(H),
               "--etaS", str(ETAS), "--alpha", "100", "--chi0", "3", "--beta", "40", "--fit", ",".join(FREE),
               "--starts", "2", "--density", "1000", "--coeffs", str(tmp_path / "c")])
    err = capsys.readouterr().err
    assert rc == 3 and not (tmp_path / "c").exists()
    assert ("rpm" in err and "xiJ1" in err) if what == "rpm" else "mN m" in err, err


def test_radii_in_millimetres_are_an_error(tmp_path, capsys):
    csv = tmp_path / "T.csv"
    csv.write_text("Omega,torque\n1,1e-4\n2,2e-4\n3,3e-4\n")
    rc = main(["fit", "--torque", str(csv), "--R1", "10", "--R2", "20", "--height", "0.03",
               "--etaS", "1e-3", "--fit", "PiStar"])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and "--R1 10: larger than 1 m" in err and len(err.splitlines()) == 1, err


def test_total_strain_after_a_reversal_is_named():
    rev = rheodata.Reversal("r.csv", np.array([10.0]), [np.linspace(5, 6.5, 8)], [np.full(8, 0.05)])
    w = fitchecks.dataWarnings(fit.Data(reversal=rev), ETAS)
    assert any("strain since the reversal" in x for x in w), w
