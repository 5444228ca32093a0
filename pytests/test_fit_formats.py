"""Files as rheometer software exports them: encodings, separators, decimal commas,
preambles, units rows and units in headers, converted to SI; ambiguous or
unknown columns and units are errors naming the file and the column.

The layouts follow Anton Paar RheoCompass (free-text preamble, ';' and decimal
comma in a German locale, units row in brackets, a text status column), TA
TRIOS (tab-separated, units row without brackets) and Malvern rSpace (units in
parentheses); the numbers are the reference model's (test_fit_dst's DST set).
"""
import math
import re

import numpy as np
import pytest

from shearthickening import rheodata
from shearthickening import fitsynthetic as fs
from shearthickening.cli import main


def write(path, text, encoding="utf-8"):
    path.write_bytes(text.encode(encoding))
    return str(path)


def dec(x, comma):
    s = f"{x:.6g}"
    return s.replace(".", ",") if comma else s


def antonPaar(flow, comma=True):
    """A stress-controlled flow curve as RheoCompass exports it (viscosity in mPa·s)."""
    sep = ";" if comma else ","
    rows = [sep.join([str(i + 1), dec(g, comma), dec(g * e, comma), dec(1e3 * e, comma), "Dy_auto"])
            for i, (g, e) in enumerate(zip(flow.rate, flow.viscosity))]
    return ("Project:\tDST suspension, 57.5 %\nTest: Flow curve; CSS ramp\nResult: Flow curve\n\n"
            "Interval and data points:\t1\t30\n"
            + sep.join(["Point No.", "Shear Rate", "Shear Stress", "Viscosity", "Status"]) + "\n"
            + sep.join(["", "[1/s]", "[Pa]", "[mPa·s]", "[]"]) + "\n" + "\n".join(rows) + "\n")


def test_anton_paar_export_cp1252_semicolons_decimal_commas_preamble_units_row(tmp_path):
    flow = fs.dstFlowCurve(0.01, np.random.default_rng(5))
    path = write(tmp_path / "ap.csv", antonPaar(flow), "cp1252")
    got = rheodata.readFlowCurve(path, control="stress")
    assert np.allclose(got.rate, flow.rate, rtol=1e-5) and np.allclose(got.viscosity, flow.viscosity, rtol=2e-5)
    # the same in UTF-8 with a byte-order mark, and in UTF-16 (Windows exports)
    for enc in ("utf-8-sig", "utf-16"):
        again = rheodata.readFlowCurve(write(tmp_path / f"ap-{enc}.csv", antonPaar(flow), enc), control="stress")
        assert np.array_equal(again.rate, got.rate) and np.array_equal(again.viscosity, got.viscosity)


def test_cli_fits_the_export_as_it_is(tmp_path, capsys):
    # no --columns, no --units: names and units from the file; the stress-controlled
    # DST fit recovers the truth within 3 sigma and passes the goodness check
    flow = fs.dstFlowCurve(0.01, np.random.default_rng(6))
    path = write(tmp_path / "ap.csv", antonPaar(flow), "cp1252")
    js = tmp_path / "fit.json"
    t = fs.DST_START
    rc = main(["fit", "--flow-curve", path, "--control", "stress", "--etaS", str(fs.DST_ETAS),
               "--phi", str(t["phi"]), "--alpha", str(t["alpha"]), "--chi0", str(t["chi0"]), "--beta", str(t["beta"]),
               "--xiJ1", str(t["xiJ1"]), "--xiJ2", str(t["xiJ2"]), "--fit", ",".join(fs.DST_FREE), "--starts", "3",
               "--json", str(js)])
    assert rc == 0, capsys.readouterr().err
    import json
    out = json.loads(js.read_text())
    for k in fs.DST_FREE:
        assert abs(out["parameters"][k] - fs.DST_TRUE[k]) < 3 * out["std"][k], k


def test_ta_tab_separated_units_row_and_malvern_parentheses(tmp_path):
    rate, eta = np.array([1.0, 10.0, 100.0]), np.array([0.05, 0.06, 0.5])
    ta = "Flow sweep\nShear rate\tStress\tViscosity\n1/s\tPa\tPa.s\n" + "".join(
        f"{g:g}\t{g * e:g}\t{e:g}\n" for g, e in zip(rate, eta))
    got = rheodata.readFlowCurve(write(tmp_path / "ta.txt", ta))
    assert np.allclose(got.rate, rate) and np.allclose(got.viscosity, eta)
    mv = "Shear rate(s-1),Shear stress(Pa),Shear viscosity(cP)\n" + "".join(
        f"{g:g},{g * e:g},{1e3 * e:g}\n" for g, e in zip(rate, eta))
    got = rheodata.readFlowCurve(write(tmp_path / "mv.csv", mv))
    assert np.allclose(got.viscosity, eta)


def test_units_from_headers_rpm_mNm_percent(tmp_path):
    tq = write(tmp_path / "T.csv", "Speed [rpm],Torque [mN·m]\n60,2.5\n120,5.5\n")
    got = rheodata.readTorque(tq)
    assert np.allclose(got.Omega, [2 * math.pi, 4 * math.pi]) and np.allclose(got.torque, [2.5e-3, 5.5e-3])
    # --units replaces the file's unit
    assert np.allclose(rheodata.readTorque(tq, scale={"torque": 1.0}).torque, [2.5, 5.5])
    rv = write(tmp_path / "r.csv", "Shear Rate [1/s];Strain [%];Viscosity [Pa·s]\n10;0;0,05\n10;50;0,06\n")
    got = rheodata.readReversal(rv)
    assert np.allclose(got.strain[0], [0.0, 0.5]) and np.allclose(got.viscosity[0], [0.05, 0.06])


def test_bom_is_not_part_of_the_first_name(tmp_path):
    got = rheodata.readTable(write(tmp_path / "b.csv", "rate,viscosity\n1,2\n", "utf-8-sig"))
    assert got.header == ["rate", "viscosity"] and got.find("rate") == "rate"


@pytest.mark.parametrize("text,msg", [
    ("Viscosity,Eta,Shear Rate\n1,1,1\n", "columns 'Viscosity' and 'Eta' both read as viscosity"),
    ("rate,viscosity [Pa*min]\n1,1\n2,1\n", r"column 'viscosity \[Pa\*min\]': unit 'Pa\*min' is not known"),
    ("rate,stress,viscosity\n1,0.1,0.1\n2,0.2,0.1\n3,0.3,1e-4\n",
     r"row 4: stress 0.3 Pa is not rate x viscosity .*mPa s"),
    ("rate,viscosity\n1,0.1\n0.5,0.4\n", r"row 3: 0.5 is not increasing .*--control stress"),
])
def test_errors_name_the_file_and_column(tmp_path, text, msg):
    path = write(tmp_path / "bad.csv", text)
    with pytest.raises(rheodata.DataError, match=msg) as e:
        rheodata.readFlowCurve(path)
    assert str(e.value).startswith(path)


def test_one_column_mapped_two_ways_is_an_error(tmp_path):
    path = write(tmp_path / "m.csv", "A,B\n1,1\n2,2\n")
    with pytest.raises(rheodata.DataError, match="column 'A' is mapped to both rate and stress"):
        rheodata.readFlowCurve(path, {"rate": "A", "stress": "A"})


def test_binary_file_and_cp1252_error_name_the_file(tmp_path, capsys):
    path = tmp_path / "x.xlsx"
    path.write_bytes(b"PK\x03\x04\x00\x00binary")
    with pytest.raises(rheodata.DataError, match=re.escape(str(path)) + ": a binary file"):
        rheodata.readTable(path)
    # a Windows-1252 file with a bad number: one line naming the file, the column, the row
    bad = write(tmp_path / "w.csv", "Scherrate [1/s];Viskosität [mPa·s]\n1;2\n2;x\n", "cp1252")
    rc = main(["fit", "--flow-curve", bad, "--columns", "rate=Scherrate", "viscosity=Viskosität",
               "--etaS", "1e-3", "--fit", "PiStar"])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and err == f"shearthickening fit: error: {bad}: column 'Viskosität [mPa·s]', row 3: 'x' is not a number"


def test_aliases_are_in_the_help(capsys):
    with pytest.raises(SystemExit):
        main(["fit", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    for name, aliases in rheodata.ALIASES.items():
        for a in aliases:
            assert a in text, a


def test_aliases_are_in_the_guide():
    # docs/fitting.md's table of names, so that it cannot drift from the code
    from pathlib import Path
    text = (Path(__file__).resolve().parents[1] / "docs" / "fitting.md").read_text()
    for name, aliases in rheodata.ALIASES.items():
        assert f"| {name} | {', '.join(aliases)} |" in text, name
