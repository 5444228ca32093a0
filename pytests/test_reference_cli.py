"""Command line and bad input: clear errors that name the entry."""
import csv
import subprocess
import sys
import numpy as np
import pytest
import shearthickening as st
from shearthickening.cli import main
from shearthickening.segments import parseSegments, SegmentError


@pytest.mark.parametrize("kw,msg", [
    ({"beta": 3.0}, "beta = 3.0: must be > 3"),
    ({"beta": -1.0}, "beta"),
    ({"phi": 0.0}, "phi = 0.0"),
    ({"phi": 1.2}, "phi = 1.2"),
    ({"xiJ1": 0.7, "xiJ2": 0.8}, "xiJ2 = 0.8 must be < xiJ1"),
    ({"phiJ1": 0.5, "phiJ2": 0.6}, "phiJ2 = 0.6 must be < phiJ1"),
    ({"phiJ1": 0.65, "phiJ2": 0.57, "xiJ1": 0.9}, "either as xiJ1/xiJ2 or as phiJ1/phiJ2"),
    ({"alpha": -1.0}, "alpha = -1.0"),
    ({"chi0": 0.0}, "chi0 = 0.0"),
    ({"PiStar": -2.0}, "PiStar = -2.0"),
    ({"etaS": float("nan")}, "etaS"),
    ({"chiMax": 1.0}, "chiMax = 1.0: must be >= chi0"),
])
def test_bad_parameters(kw, msg):
    with pytest.raises(st.ParameterError, match=msg.replace("(", r"\(").replace("/", "/")):
        st.Parameters(**kw)


@pytest.mark.parametrize("text,msg", [
    ("1 0 1 0 0 0 0 0 0", "expected 10 numbers"),
    ("1 0 1 0 0 0 0 0 0 x", "not a number"),
    ("0 0 1 0 0 0 0 0 0 0", "duration 0.0 must be > 0"),
    ("1 1 0 0 0 0 0 0 0 0", "incompressible"),
    ("1 0 inf 0 0 0 0 0 0 0", "finite"),
    ("# only a comment\n", "no segments"),
])
def test_bad_segment_files(text, msg):
    with pytest.raises(SegmentError, match=msg):
        parseSegments(text, "f.txt")


def test_segment_file_comments_and_line_numbers():
    segs = parseSegments("# header\n2.0 0 1 0 0 0 0 0 0 0  # shear\n\n1 0 -1 0 0 0 0 0 0 0\n")
    assert [d for d, _ in segs] == [2.0, 1.0] and segs[1][1][0, 1] == -1
    with pytest.raises(SegmentError, match="f.txt:3"):
        parseSegments("1 0 1 0 0 0 0 0 0 0\n\n1 0 1\n", "f.txt")


def read(path):
    with open(path) as fh:
        return list(csv.DictReader(fh))


def test_cli_flow_curve_columns_and_branches(tmp_path):
    out = tmp_path / "fc.csv"
    assert main(["flow-curve", "--phi", "0.57", "--rates", "1e-3", "1", "40", "-o", str(out),
                 "--png", str(tmp_path / "fc.png")]) == 0
    rows = read(out)
    for col in ("gammaDot_r", "eta_r", "N1_ratio", "N2_ratio", "A_xy_over_trA", "xi_over_xiJ1", "f",
                "Pi_over_PiStar", "branch", "n_roots"):
        assert col in rows[0]
    assert {r["branch"] for r in rows} == {"0", "1", "2"}
    assert (tmp_path / "fc.png").stat().st_size > 1000


def test_cli_reversal_startup_history(tmp_path):
    assert main(["reversal", "--rate", "0.1", "1", "--points", "50", "-o", str(tmp_path / "r.csv")]) == 0
    rows = read(tmp_path / "r.csv")
    assert len(rows) == 100
    for col in ("strain", "eta_r", "xi_over_xiJ1", "f", "Pi_over_PiStar", "N1_ratio", "N2_ratio"):
        assert col in rows[0]
    assert main(["startup", "--rate", "0.1", "--points", "20", "--flow", "planar", "-o", str(tmp_path / "s.csv")]) == 0
    cols = read(tmp_path / "s.csv")[0].keys()
    assert {"nn_xx", "nn_xy", "nn_xz", "nn_yy", "nn_yz", "nn_zz", "Sigma_xy", "eta_r"} <= set(cols)
    seg = tmp_path / "seg.txt"
    seg.write_text("10 0 -0.1 0 0 0 0 0 0 0\n10 0 0.1 0 0 0 0 0 0 0\n")
    assert main(["history", str(seg), "-o", str(tmp_path / "h.csv")]) == 0
    h = read(tmp_path / "h.csv")
    assert len(h) == 201 and float(h[-1]["time"]) == pytest.approx(20.0)
    assert float(h[-1]["strain"]) == pytest.approx(2.0)


def test_cli_errors_are_clear(tmp_path, capsys):
    assert main(["flow-curve", "--beta", "2.5"]) == 2
    assert "beta = 2.5" in capsys.readouterr().err
    seg = tmp_path / "bad.txt"
    seg.write_text("1 2 3\n")
    assert main(["history", str(seg)]) == 2
    assert "bad.txt:1: expected 10 numbers" in capsys.readouterr().err
    assert main(["startup", "--phi", "0.6", "--rate", "1"]) == 2
    assert "shear jammed at strain" in capsys.readouterr().err


def test_console_script_runs():
    r = subprocess.run([sys.executable, "-m", "shearthickening.cli", "flow-curve", "--rates", "0.1", "1", "2"],
                       capture_output=True, text=True, check=True)
    assert r.stdout.splitlines()[0].startswith("gammaDot_r,branch")
