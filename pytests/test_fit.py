"""shearthickening fit: the fast model paths it uses, recovery of known parameters
from noisy synthetic data within the reported uncertainties, the wide-gap fit
against the narrow-gap reading, and the CSV input errors.

Synthetic data: a suspension with etaS = 1e-3 Pa s, PiStar = 50 Pa and
parameters away from the paper's (TRUE), multiplicative log-normal noise
(the fit's residual for viscosities and torques) of 1 % and 5 %, seeded.
"""
import json
import math

import numpy as np
import pytest
from scipy.stats import chi2

import shearthickening as st
from shearthickening import fit, fitchecks, protocols, rheodata, spatial, fitreport
from shearthickening.cli import main

ETAS = 1e-3
TRUE = dict(phi=0.56, alpha=100.0, chi0=3.0, beta=40.0, xiJ1=0.9, xiJ2=0.77, PiStar=50.0)
PAPER = dict(alpha=120.0, chi0=2.4, beta=50.0, xiJ1=0.88, xiJ2=0.78)   # starting values of fitted ones
RATES = np.logspace(-1, 4.5, 30)          # 1/s: gammaDot_r 2e-6 .. 0.63
R1, R2, H = 0.01, 0.02, 0.03              # wide gap R2/R1 = 2, like cases/wideGapCouette


def truth():
    return st.Parameters(etaS=ETAS, **TRUE)


def start(free):
    """Fixed parameters at the truth; fitted ones start from the paper's values, PiStar off by 5x."""
    return dict(TRUE, PiStar=10.0, **{k: v for k, v in PAPER.items() if k in free})


def noisy(x, level, rng):
    return x * np.exp(level * rng.standard_normal(np.shape(x)))


def flowData(level, rng):
    obs, _ = fit.steadyShear(truth(), RATES * ETAS / TRUE["PiStar"], ("eta_r", "N1_ratio"))
    eta_r, ratio = obs["eta_r"][:, 0], obs["N1_ratio"][:, 0]
    eta = ETAS * (1 + eta_r)
    N1 = ratio * ETAS * RATES * eta_r + level * eta * RATES * rng.standard_normal(RATES.size)
    return (rheodata.FlowCurve("synthetic", RATES, noisy(eta, level, rng), "rate"),
            rheodata.NormalStress("synthetic", RATES, N1, None))


def reversalData(level, rng, rates=(20.0, 200.0, 2000.0), strain=np.linspace(0.0, 1.5, 16)):
    p = truth()
    cols = protocols.reversals(p, np.array(rates) * ETAS / p.PiStar, [strain] * len(rates))
    return rheodata.Reversal("synthetic", np.array(rates), [strain] * len(rates),
                             [noisy(ETAS * (1 + c["eta_r"]), level, rng) for c in cols])


def assertRecovered(res, level, joint=True):
    """Each fitted parameter within 3 of its standard deviations of the truth, the
    residual rms near the noise (rms/noise within 0.6..1.4: about 3 standard
    deviations of a sample rms over ~30 degrees of freedom) and (joint) the whole
    vector inside the 99.9 % ellipsoid of the reported covariance.

    The joint test holds where the fit is close to linear over its uncertainty:
    the three-parameter fits (over 12 seeds at 1 % the mean squared Mahalanobis
    distance was 2.2, expected 3). With six parameters correlated up to 0.98 the
    marginal deviations stay right (rms of the z-scores over 8 seeds about 1.1)
    but the thin direction of the ellipsoid is not (mean 9.7 for an expected 6
    at 1 %, and worse at 5 %), so those fits are checked per parameter only."""
    free = res.free
    d = np.array([res.values[k] - TRUE[k] for k in free])
    sd = np.array([res.std[k] for k in free])
    assert np.all(np.abs(d) < 3 * sd), dict(zip(free, d / sd))
    if joint:
        C = res.corr * np.outer(sd, sd)
        m2 = float(d @ np.linalg.solve(C, d))
        assert m2 < chi2.ppf(0.999, len(free)), m2
    assert 0.6 < math.sqrt(res.s2) / level < 1.4, math.sqrt(res.s2)
    assert not res.undetermined and not res.atBound
    assert fitchecks.resultWarnings(res) == ([], []), fitchecks.goodness(res)


# --------------------------------------------------------------- fast paths
def test_steady_shear_table_matches_root_solve():
    # the fit's tabulated flow curve (1000 points in Pi, cubic spline) against the
    # root solve at 200 rates: measured 2e-10 in 1 + eta_r, N1 ratio 1e-9
    p = truth()
    g = np.logspace(-7, 2, 200)
    tab, n = fit.steadyShear(p, g, ("eta_r", "N1_ratio", "N2_ratio"))
    ref, m = protocols.steadyShearRoots(p, g, ("eta_r", "N1_ratio", "N2_ratio"))
    assert np.all(n == 1) and np.all(m == 1)
    assert np.max(np.abs((1 + tab["eta_r"]) / (1 + ref["eta_r"]) - 1)) < 1e-8
    for k in ("N1_ratio", "N2_ratio"):
        assert np.max(np.abs(tab[k] - ref[k])) < 1e-8 * np.max(np.abs(ref[k]))
    # at the table's own nodes it is the same model to round-off
    c = protocols.steadyShearCurve(p, np.logspace(-2, 3, 40))
    r, _ = protocols.steadyShearRoots(p, c["gammaDot_r"])
    assert np.max(np.abs(c["eta_r"] / r["eta_r"][:, 0] - 1)) < 1e-12


def test_steady_shear_s_curve_uses_every_root():
    p = st.Parameters(phi=0.57)
    g = np.logspace(-2.5, -1, 40)
    obs, n = fit.steadyShear(p, g)
    assert n.max() == 3
    rows = protocols.flowCurve(p, g)
    assert sorted(r["eta_r"] for r in rows) == sorted(obs["eta_r"][~np.isnan(obs["eta_r"])])


def test_reversals_in_one_solve_equal_reversal():
    p = truth()
    s = [np.linspace(0, 2, 31), np.linspace(0, 0.5, 7)]
    for g, ss, c in zip((0.01, 1.0), s, protocols.reversals(p, [0.01, 1.0], s)):
        r = protocols.reversal(p, g, strain=ss)
        assert np.max(np.abs(c["eta_r"] / r["eta_r"] - 1)) < 1e-12


@pytest.mark.parametrize("Om", [0.002, 0.02, 0.1, 0.4, 3.0])
def test_wide_gap_torque_against_inversion(Om):
    # vectorised torque (one integral of the flow curve over ln tau) against the
    # profile inversion wideGapSteady (bisection on tau1, Simpson in r over 4001
    # points): measured 2e-9 .. 2e-8 apart
    p = spatial.params()
    tau1 = spatial.wideGapSteady(p, Om, 1.0, 2.0)["tau1"]
    T = spatial.wideGapTorque(p, [Om], 1.0, 2.0, 1.0)[0]
    assert abs(T / (2 * math.pi * tau1) - 1) < 1e-6


def test_wide_gap_torque_newtonian_limit_and_units():
    # far below thickening: T = 4 pi eta Omega R1^2 R2^2 H / (R2^2 - R1^2), eta = etaS (1 + eta_r(0))
    p = truth()
    eta0 = ETAS * (1 + protocols.flowCurve(p, [1e-9])[0]["eta_r"])
    Om = np.array([1e-4, 1e-3])
    T = spatial.wideGapTorque(p, Om, R1, R2, H)
    exact = 4 * math.pi * eta0 * Om * R1 ** 2 * R2 ** 2 * H / (R2 ** 2 - R1 ** 2)
    assert np.max(np.abs(T / exact - 1)) < 1e-10


def test_wide_gap_torque_refuses_s_curve():
    with pytest.raises(ValueError, match="no steady wide-gap solution"):
        spatial.wideGapTorque(st.Parameters(phi=0.57), [0.1], 1.0, 2.0)


# --------------------------------------------------------------- recovery
@pytest.mark.parametrize("level", [0.01, 0.05])
def test_fit_flow_curve_recovers_jamming_points_and_onset(level):
    rng = np.random.default_rng(11)
    flow, _ = flowData(level, rng)
    free = ["PiStar", "xiJ1", "xiJ2"]
    res = fit.fit(fit.Data(flow=flow), ETAS, free, start(free), nStarts=3, seed=1)
    assertRecovered(res, level)


def test_fit_uncertainties_are_calibrated_over_seeds():
    # 10 noise draws at 1 %: the squared z-scores (error over reported deviation)
    # average 1 if the uncertainties are right; 30 of them have a standard
    # deviation of sqrt(2/30) = 0.26 about it, so 0.4..1.8 is about 3 of those
    # (uncertainties half or double the truth give 4 or 0.25). Measured 0.84.
    free, z2 = ["PiStar", "xiJ1", "xiJ2"], []
    for seed in range(10):
        flow, _ = flowData(0.01, np.random.default_rng(100 + seed))
        res = fit.fit(fit.Data(flow=flow), ETAS, free, start(free), nStarts=1)
        z2 += [((res.values[k] - TRUE[k]) / res.std[k]) ** 2 for k in free]
    assert 0.4 < np.mean(z2) < 1.8, np.mean(z2)


@pytest.mark.slow  # about a minute each on the shared 2-core machine
@pytest.mark.parametrize("level", [0.01, 0.05])
def test_fit_six_parameters_from_flow_reversal_and_normal_stress(level):
    # the flow curve alone does not separate alpha, chi0 and the jamming points
    # (see test_fit_reports_what_the_data_do_not_determine); the lubrication
    # drop after a reversal and its recovery over a strain ~ 1/beta do
    rng = np.random.default_rng(12)
    flow, normal = flowData(level, rng)
    data = fit.Data(flow=flow, normal=normal, reversal=reversalData(level, rng))
    free = ["alpha", "chi0", "beta", "PiStar", "xiJ1", "xiJ2"]
    res = fit.fit(data, ETAS, free, start(free), nStarts=2, seed=1)
    assertRecovered(res, level, joint=False)


def test_fit_several_starts_escape_a_bad_start():
    # from PiStar 1000x too large the model is Newtonian over all the data and the
    # first start stops far off; the random starts find the minimum
    rng = np.random.default_rng(13)
    flow, _ = flowData(0.01, rng)
    free = ["PiStar", "xiJ1", "xiJ2"]
    s = dict(start(free), PiStar=5e4)
    one = fit.fit(fit.Data(flow=flow), ETAS, free, s, nStarts=1)
    many = fit.fit(fit.Data(flow=flow), ETAS, free, s, nStarts=4, seed=2)
    assert one.cost > 10 * many.cost
    assertRecovered(many, 0.01)


def test_fit_reports_what_the_data_do_not_determine():
    # phi scales A, and with it both terms of the stress and xi: on a flow curve
    # phi trades against alpha, chi0 and the jamming points
    rng = np.random.default_rng(14)
    flow, _ = flowData(0.01, rng)
    free = ["phi", "alpha", "chi0", "PiStar", "xiJ1", "xiJ2"]
    res = fit.fit(fit.Data(flow=flow), ETAS, free, start(free), nStarts=1)
    text = fitreport.summary(res)
    assert res.undetermined or "strongly correlated" in text, text


@pytest.mark.parametrize("level", [0.01, 0.05])
def test_wide_gap_fit_recovers_what_the_narrow_gap_formula_gets_wrong(level):
    # torque against Omega for R2/R1 = 2 over the thickening range; fitted through
    # the model's own wide-gap solution it recovers the truth; read through the
    # narrow-gap formula (rate Omega Rm/(R2 - R1), stress at Rm) as a flow curve it
    # does not (measured: PiStar -40 %, xiJ1 +8 %, some 60 of its own deviations off)
    rng = np.random.default_rng(15)
    Om = np.logspace(0, 4, 25)
    T = noisy(spatial.wideGapTorque(truth(), Om, R1, R2, H), level, rng)
    free = ["PiStar", "xiJ1", "xiJ2"]
    wide = fit.fit(fit.Data(torque=rheodata.Torque("t", Om, T), R1=R1, R2=R2, height=H),
                   ETAS, free, start(free), nStarts=3)
    assertRecovered(wide, level)
    Rm = 0.5 * (R1 + R2)
    gApp = Om * Rm / (R2 - R1)
    tauApp = T / (2 * math.pi * R1 ** 2 * H) * (R1 / Rm) ** 2
    narrow = fit.fit(fit.Data(flow=rheodata.FlowCurve("apparent", gApp, tauApp / gApp, "rate")),
                     ETAS, free, start(free), nStarts=3)
    off = max(abs(narrow.values[k] - TRUE[k]) / narrow.std[k] for k in free)
    assert off > 10, off
    assert narrow.values["PiStar"] < 0.8 * TRUE["PiStar"]


# --------------------------------------------------------------- CLI and output
def writeCsv(path, header, rows):
    path.write_text(",".join(header) + "\n" + "".join(",".join(str(x) for x in r) + "\n" for r in rows))
    return str(path)


def test_cli_fit_writes_json_and_openfoam_block(tmp_path):
    rng = np.random.default_rng(16)
    flow, _ = flowData(0.01, rng)
    csvPath = writeCsv(tmp_path / "fc.csv", ["Shear Rate [1/s]", "Shear Stress [Pa]"],
                       zip(flow.rate, flow.rate * flow.viscosity))
    js, cf, png = tmp_path / "fit.json", tmp_path / "coeffs", tmp_path / "res.png"
    rc = main(["fit", "--flow-curve", csvPath, "--columns", "rate=Shear Rate [1/s]",
               "stress=Shear Stress [Pa]", "--etaS", str(ETAS), "--alpha", "100", "--chi0", "3",
               "--beta", "40", "--fit", "PiStar,xiJ1,xiJ2", "--starts", "3", "--density", "1200",
               "--json", str(js), "--coeffs", str(cf), "--png", str(png)])
    assert rc == 0 and png.stat().st_size > 1000
    out = json.loads(js.read_text())
    assert out["fitted"] == ["PiStar", "xiJ1", "xiJ2"]
    # the same fit as through the function (data through CSV text: stress/rate at 1e-15)
    cols = {"rate": "Shear Rate [1/s]", "stress": "Shear Stress [Pa]"}
    api = fit.fit(fit.Data(flow=rheodata.readFlowCurve(csvPath, cols)), ETAS, out["fitted"],
                  dict(TRUE, PiStar=fit.stressScale(fit.Data(flow=flow)), xiJ1=0.88, xiJ2=0.78), nStarts=3)
    for k in out["fitted"]:
        assert out["parameters"][k] == pytest.approx(api.values[k], rel=1e-6)
        assert out["std"][k] == pytest.approx(api.std[k], rel=1e-3)
    block = dict(ln.split(None, 1) for ln in cf.read_text().splitlines()
                 if ln.startswith("    ") and not ln.strip().startswith("//"))
    assert block["jamming"].startswith("stop;") and block["regularisation"].startswith("none;")
    val = {k: float(v.split(";")[0]) for k, v in block.items() if k not in ("jamming", "regularisation")}
    assert val["PiStar"] == pytest.approx(out["parameters"]["PiStar"] / 1200, rel=1e-9)
    assert val["xiJ1"] == pytest.approx(out["parameters"]["xiJ1"], rel=1e-9)
    assert val["alpha"] == 100 and val["phi"] == 0.56
    assert f"nu {ETAS / 1200:.10g};" in cf.read_text()


@pytest.mark.parametrize("header,rows,extra,msg", [
    (["rate", "viscosity"], [[1, 0.1], [2, 0.1]], ["--fit", "PiStar,xiJ1"], None),
    (["rate", "visc"], [[1, 0.1], [2, 0.1]], [], "no column for viscosity|needs two of the columns"),
    (["rate", "viscosity"], [[1, 0.1], [2, -0.1]], [], r"column 'viscosity', row 3: -0.1 must be > 0"),
    (["rate", "viscosity"], [[1, 0.1], [0, 0.1]], [], r"column 'rate', row 3: 0 must be > 0"),
    (["rate", "viscosity"], [[2, 0.1], [1, 0.1]], [], r"column 'rate', row 3: 1 is not increasing"),
    (["rate", "viscosity"], [[1, 0.1], [1, 0.2]], [], r"column 'rate', row 3: 1 is duplicated"),
    (["rate", "viscosity"], [[1, 0.1], [2, "x"]], [], r"column 'viscosity', row 3: 'x' is not a number"),
    (["rate", "viscosity"], [[1, 0.1], [2, "nan"]], [], r"column 'viscosity', row 3: 'nan' is not a finite"),
    (["Rate", "Eta"], [[1, 0.1], [2, 0.1]], ["--columns", "rate=Rate", "viscosity=Mu"], "no column 'Mu'"),
    (["Rate", "Eta"], [[1, 0.1], [2, 0.1]], ["--columns", "speed=Rate"], "unknown name 'speed'"),
])
def test_cli_fit_bad_csv_one_line_exit_2(tmp_path, capsys, header, rows, extra, msg):
    path = writeCsv(tmp_path / "fc.csv", header, rows)
    argv = ["fit", "--flow-curve", path, "--etaS", "1e-3", "--fit", "PiStar", "--starts", "1"] + extra
    if msg is None:   # the well-formed file reads (then too few points for a fit: also exit 2)
        assert rheodata.readFlowCurve(path).rate.tolist() == [1.0, 2.0]
        msg = "2 data points for 2 parameters"
    rc = main(argv)
    err = capsys.readouterr().err.strip()
    assert rc == 2 and len(err.splitlines()) == 1, err
    assert err.startswith("shearthickening fit: error: "), err
    import re
    assert re.search(msg, err), err
    if "row" in msg:
        assert path in err


@pytest.mark.parametrize("argv,msg", [
    (["--fit", "PiStar"], "--etaS"),
    (["--etaS", "1e-3", "--fit", "gamma"], "cannot fit 'gamma'"),
    (["--etaS", "1e-3", "--fit", "xiJ1,phiJ2", "--phiJ1", "0.65", "--phiJ2", "0.57"], "either as xiJ1/xiJ2"),
    (["--etaS", "1e-3", "--fit", "PiStar", "--coeffs", "c"], "--coeffs needs --density"),
    (["--etaS", "1e-3", "--fit", "PiStar", "--torque", "T.csv"], "needs the geometry"),
    (["--etaS", "1e-3", "--fit", "PiStar", "--units", "viscosity=-1"], "--units viscosity=-1: the factor must be"),
    (["--etaS", "1e-3", "--fit", "PiStar", "--units", "viscosity"], "expected NAME=FACTOR"),
])
def test_cli_fit_bad_requests(tmp_path, capsys, argv, msg):
    path = writeCsv(tmp_path / "fc.csv", ["rate", "viscosity"], [[1, 0.1], [2, 0.1], [3, 0.1]])
    tq = writeCsv(tmp_path / "T.csv", ["Omega", "torque"], [[1, 0.1], [2, 0.2], [3, 0.3]])
    argv = [tq if a == "T.csv" else a for a in argv]
    rc = main(["fit", "--flow-curve", path] + argv)
    err = capsys.readouterr().err.strip()
    assert rc == 2 and len(err.splitlines()) == 1 and msg in err, err


def test_reversal_csv_sorted_per_rate(tmp_path):
    path = writeCsv(tmp_path / "rev.csv", ["rate", "strain", "viscosity"],
                    [[10, 0, 0.1], [10, 0.5, 0.1], [20, 0, 0.1], [20, 0.4, 0.1], [20, 0.3, 0.1]])
    with pytest.raises(rheodata.DataError, match=r"column 'strain', row 6: 0.3 is not increasing"):
        rheodata.readReversal(path)


def test_units_scale_columns_to_si(tmp_path):
    # a viscosity in mPa s and a torque in mN m, read with their factors
    fc = writeCsv(tmp_path / "fc.csv", ["rate", "viscosity"], [[1, 20.0], [2, 21.0]])
    assert rheodata.readFlowCurve(fc, scale={"viscosity": 1e-3}).viscosity.tolist() == [0.02, 0.021]
    tq = writeCsv(tmp_path / "T.csv", ["Omega", "torque"], [[1, 5.0], [2, 11.0]])
    assert rheodata.readTorque(tq, scale={"torque": 1e-3}).torque.tolist() == [0.005, 0.011]


def test_cli_fit_every_kind_of_file(tmp_path):
    # flow curve, reversals (two rates in one file), N1 and a wide-gap torque
    # curve through the command, in a rheometer's units (mPa s, mN m)
    rng = np.random.default_rng(17)
    flow, normal = flowData(0.01, rng)
    rev = reversalData(0.01, rng, rates=(20.0, 2000.0), strain=np.linspace(0, 1, 6))
    Om = np.logspace(0, 4, 12)
    T = noisy(spatial.wideGapTorque(truth(), Om, R1, R2, H), 0.01, rng)
    fc = writeCsv(tmp_path / "fc.csv", ["rate", "viscosity"], zip(flow.rate, 1e3 * flow.viscosity))
    rv = writeCsv(tmp_path / "rev.csv", ["rate", "strain", "viscosity"],
                  [(r, s, 1e3 * e) for r, ss, ee in zip(rev.rate, rev.strain, rev.viscosity) for s, e in zip(ss, ee)])
    ns = writeCsv(tmp_path / "n.csv", ["rate", "N1"], zip(normal.rate, normal.N1))
    tq = writeCsv(tmp_path / "T.csv", ["Omega", "torque"], zip(Om, 1e3 * T))
    js = tmp_path / "fit.json"
    rc = main(["fit", "--flow-curve", fc, "--reversal", rv, "--normal-stress", ns, "--torque", tq,
               "--R1", str(R1), "--R2", str(R2), "--height", str(H), "--units", "viscosity=1e-3", "torque=1e-3",
               "--etaS", str(ETAS), "--alpha", "100", "--chi0", "3", "--beta", "40",
               "--fit", "PiStar,xiJ1,xiJ2", "--starts", "2", "--json", str(js), "--png", str(tmp_path / "r.png")])
    assert rc == 0
    out = json.loads(js.read_text())
    for k in out["fitted"]:
        assert abs(out["parameters"][k] - TRUE[k]) < 3 * out["std"][k], (k, out["parameters"][k], out["std"][k])
    assert 0.6 < out["residual_rms"] / 0.01 < 1.4


def test_fit_jamming_points_as_volume_fractions_and_one_at_a_time():
    # phiJ1/phiJ2 (the paper's way of giving them; xiJ follows through beta) and a
    # single free jamming point with the other fixed (its own fit variable)
    rng = np.random.default_rng(18)
    truePhi = dict(phi=0.56, alpha=100.0, chi0=3.0, beta=40.0, phiJ1=0.66, phiJ2=0.575, PiStar=50.0)
    p = st.Parameters(etaS=ETAS, **truePhi)
    obs, _ = fit.steadyShear(p, RATES * ETAS / p.PiStar)
    flow = rheodata.FlowCurve("s", RATES, noisy(ETAS * (1 + obs["eta_r"][:, 0]), 0.01, rng), "rate")
    res = fit.fit(fit.Data(flow=flow), ETAS, ["PiStar", "phiJ1", "phiJ2"],
                  dict(truePhi, PiStar=10.0, phiJ1=0.65, phiJ2=0.57), nStarts=3)
    for k in ("PiStar", "phiJ1", "phiJ2"):
        assert abs(res.values[k] - truePhi[k]) < 3 * res.std[k], (k, res.values[k], res.std[k])
    block = fitreport.coeffsBlock(res, ETAS, 1000.0)
    assert "phiJ1" in block and "xiJ1" not in block
    one = fit.fit(fit.Data(flow=flow), ETAS, ["xiJ1"], dict(truePhi, phiJ1=None, phiJ2=None,
                                                            xiJ1=0.88, xiJ2=p.xiJ2), nStarts=2)
    assert abs(one.values["xiJ1"] - p.xiJ1) < 3 * one.std["xiJ1"]
    assert one.values["xiJ2"] == p.xiJ2
