"""Tests of the umbra Python package.

Independent checks are computed here with numpy or pure Python (a MURA built by hand, the
closed-form Singer determinant, a fraction-free elimination with Python ints, the numpy MI
formula); parity checks compare each function with the command line's ``--json`` output for the
same input. The command line is found at $UMBRA_BIN or ../target/release/umbra (built by
``cargo build --release``); without it the parity tests fail rather than skip.
"""

import json
import os
import signal
import subprocess
import sys
import textwrap
import threading
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

import umbra

REPO = Path(__file__).resolve().parents[2]


def umbra_bin():
    path = Path(os.environ.get("UMBRA_BIN", REPO / "target" / "release" / "umbra"))
    if not path.exists():
        pytest.fail(f"the umbra command line is needed at {path} (cargo build --release, or set UMBRA_BIN)")
    return str(path)


def cli_json(*args):
    r = subprocess.run([umbra_bin(), *args], capture_output=True, text=True, cwd=REPO)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def squares(p):
    return {(x * x) % p for x in range(1, p)}


def mura_2d(p):
    """Gottesman-Fenimore MURA: A[0, j] = 0, A[i, 0] = 1 (i > 0), else 1 iff chi(i) chi(j) = 1."""
    q = squares(p)
    chi = lambda x: 1 if x % p in q else -1  # noqa: E731
    a = np.zeros((p, p), dtype=np.uint8)
    for i in range(1, p):
        a[i, 0] = 1
        for j in range(1, p):
            a[i, j] = 1 if chi(i) * chi(j) == 1 else 0
    return a


def off_by_one_mura(p):
    """The residue test of a widely used package: residues including 0, tested at i - 1, j - 1."""
    q = squares(p) | {0}
    a = np.zeros((p, p), dtype=np.uint8)
    for i in range(1, p):
        a[i, 0] = 1
        for j in range(1, p):
            a[i, j] = 1 if ((i - 1) in q) == ((j - 1) in q) else 0
    return a


def bareiss_circulant_det(row):
    """Exact determinant of the circulant with first row ``row`` by fraction-free elimination."""
    n = len(row)
    m = [[int(row[(j - i) % n]) for j in range(n)] for i in range(n)]
    sign, prev = 1, 1
    for k in range(n - 1):
        if m[k][k] == 0:
            for r in range(k + 1, n):
                if m[r][k] != 0:
                    m[k], m[r] = m[r], m[k]
                    sign = -sign
                    break
            else:
                return 0
        for i in range(k + 1, n):
            for j in range(k + 1, n):
                m[i][j] = (m[i][j] * m[k][k] - m[i][k] * m[k][j]) // prev
        prev = m[k][k]
    return sign * m[n - 1][n - 1]


# ---------------------------------------------------------------- check_mask


def layouts(a):
    """The same mask in every dtype and layout a user might hand over."""
    big = a.astype(">i4")
    padded = np.zeros((a.shape[0], 2 * a.shape[1]), dtype=np.int16)
    padded[:, ::2] = a
    return {
        "uint8": a.astype(np.uint8),
        "bool": a.astype(bool),
        "int64": a.astype(np.int64),
        "float64": a.astype(np.float64),
        "float32": a.astype(np.float32),
        "fortran": np.asfortranarray(a.astype(np.float64)),
        "big-endian": big,
        "strided": padded[:, ::2],
        "pm1": 2 * a.astype(np.int8) - 1,
    }


def test_mura_in_every_dtype_and_layout_gives_the_same_report():
    a = mura_2d(13)
    reports = {k: umbra.check_mask(v) for k, v in layouts(a).items()}
    ref = reports["uint8"]
    assert ref["shape"] == [13, 13]
    mura = [d for d in ref["decoding"] if d["decoder"] == "mura"][0]
    assert mura["perfect"]
    for name, r in reports.items():
        assert r["det"] == ref["det"], name
        assert r["decoding"] == ref["decoding"], name
        assert r["weight"] == ref["weight"], name
    assert reports["pm1"]["reading"], "the -1/+1 mapping is stated"
    assert not ref["reading"]


def test_a_column_is_a_sequence_with_its_difference_set():
    s = umbra.construct("singer", 15)
    col = s.reshape(-1, 1).astype(np.float64)
    r = umbra.check_mask(col)
    assert r["shape"] == [1, 15]
    assert r["flatness"]["difference_set"] == [15, 8, 4]
    assert any("column" in note or "15 x 1" in note for note in r["reading"]), r["reading"]


def test_off_by_one_mura_defect_is_found():
    bad = off_by_one_mura(13)
    r = umbra.check_mask(bad)
    mura = [d for d in r["decoding"] if d["decoder"] == "mura"][0]
    assert not mura["perfect"]
    lobes = sorted(int(k) for k in mura["sidelobes"])
    assert (lobes[0], lobes[-1]) == (-24, 12)
    # Independent: the brute-force periodic correlation with G = 2A - 1, G[0, 0] = +1.
    g = 2 * bad.astype(np.int64) - 1
    g[0, 0] = 1
    c = np.zeros((13, 13), dtype=np.int64)
    for u in range(13):
        for v in range(13):
            c[u, v] = np.sum(bad * np.roll(np.roll(g, -u, 0), -v, 1))
    side = np.delete(c.ravel(), 0)
    assert (side.min(), side.max()) == (-24, 12)
    assert r["nearest_mura"]["p"] == 13 and r["nearest_mura"]["differing_cells"] > 0


def test_a_users_decoder_is_checked():
    a = mura_2d(13)
    g = 2 * a.astype(np.int64) - 1
    g[0, 0] = 1
    good = umbra.check_mask(a, decoder=g)["decoder"]
    assert good["perfect"]
    g[0, 0] = -1  # the balanced decoder's wrong centre
    bad = umbra.check_mask(a, decoder=g)["decoder"]
    assert not bad["perfect"]
    assert [list(x[0]) for x in bad["repairs"]] == [[0, 0]]


def test_hexagonal_nan_padding_needs_the_flag():
    a = np.full((3, 3), np.nan)
    a[1, 1] = 1.0
    with pytest.raises(ValueError, match="row 0, column 0"):
        umbra.check_mask(a)


@pytest.mark.parametrize(
    "bad, exc, words",
    [
        (np.array([0, 1, 2]), ValueError, "2"),
        (np.array([[0.0, 0.5], [1.0, 1.0]]), ValueError, "0.5"),
        (np.zeros((2, 2, 2)), ValueError, "dimensions"),
        (np.array([], dtype=np.uint8), ValueError, "empty"),
        (np.array(["0", "1"]), TypeError, "dtype"),
        (np.array([1 + 0j, 0j]), TypeError, "dtype"),
        (np.array([None, 1], dtype=object), TypeError, "dtype"),
    ],
)
def test_bad_masks_raise_with_a_reason(bad, exc, words):
    with pytest.raises(exc, match=words):
        umbra.check_mask(bad)


# ---------------------------------------------------------------- det and construct


def test_determinant_beyond_2_64_is_exact():
    row = umbra.construct("singer", 63)
    v, k, lam = 63, int(row.sum()), int(row.sum()) // 2
    assert (v, k) == (63, 32)
    closed = k * (k - lam) ** ((v - 1) // 2)
    d = umbra.det(row)
    assert isinstance(d, int) and d > 2**64
    assert abs(d) == closed
    assert d == bareiss_circulant_det(row)
    assert umbra.det(row, method="multimodular") == d
    # A row with negative entries, against the same elimination.
    rng = np.random.default_rng(5)
    r = rng.integers(-3, 4, size=30)
    assert umbra.det(r, method="bareiss") == bareiss_circulant_det(r)
    assert umbra.det(list(r)) == bareiss_circulant_det(r)


def test_det_refuses_bad_rows():
    with pytest.raises(ValueError, match="integers"):
        umbra.det(np.array([1.5, 0.0, 1.0]))
    with pytest.raises(ValueError, match="method"):
        umbra.det([1, 0, 1], method="fast")
    with pytest.raises(ValueError, match="1D"):
        umbra.det(np.ones((2, 2)))
    with pytest.raises(ValueError, match="2\\^40"):
        umbra.det([2**41, 1])


def test_construct_shapes_and_the_handmade_mura():
    assert umbra.construct("paley", 7).shape == (7,)
    assert umbra.construct("mura", 13).shape == (13,)
    assert np.array_equal(umbra.construct("mura-2d", 13), mura_2d(13))
    assert umbra.construct("ura-2d", 5).shape == (5, 7)
    assert umbra.construct("xor", "paley:7,singer:15").shape == (7, 15)
    with pytest.raises(ValueError, match="1 mod 4"):
        umbra.construct("mura", 7)
    with pytest.raises(ValueError):
        umbra.construct("nosuch", 7)


# ---------------------------------------------------------------- information


def test_mi_equals_the_numpy_formula_and_mse_its_own():
    rng = np.random.default_rng(1)
    a = (rng.random(4096) < 0.5).astype(np.float64)
    theta, w, j = 30.0, 1.0, 2.0
    n, p = a.size, a.mean()
    ref = np.sum(np.log1p(theta * np.abs(np.fft.fft(a)) ** 2 / (n * (w + p * j)))) / np.log(2)
    got = umbra.mi(a, theta=theta, w=w, j=j)
    assert got["mi_bits"] == pytest.approx(ref, rel=1e-12)
    assert umbra.mi(a, theta=theta, w=w, j=j, convention="shannon")["mi_bits"] == pytest.approx(ref / 2, rel=1e-12)
    s = np.abs(np.fft.fft(a)) ** 2
    mse_ref = np.sum(1.0 / (1.0 / theta + 2.0 * s / (n * (w + p * j))))
    assert umbra.mse(a, theta=theta, w=w, j=j, t=2.0)["mse_total"] == pytest.approx(mse_ref, rel=1e-12)


def test_mi_of_a_2d_mask_equals_the_2d_numpy_formula():
    a = mura_2d(13).astype(np.float64)
    n = a.size
    ref = np.sum(np.log1p(50.0 * np.abs(np.fft.fft2(a)) ** 2 / n)) / np.log(2)
    for layout in (a, np.asfortranarray(a), a.astype(">f8"), a.astype(bool)):
        assert umbra.mi(layout, theta=50.0)["mi_bits"] == pytest.approx(ref, rel=1e-12)


def _layouts(a):
    """The same non-square, non-symmetric array in every layout numpy users hand over."""
    yield "C order", np.ascontiguousarray(a)
    yield "Fortran order", np.asfortranarray(a)
    yield "transposed view", np.ascontiguousarray(a.T).T
    yield "negative strides", np.ascontiguousarray(a[::-1, ::-1])[::-1, ::-1]
    yield "strided view", np.repeat(np.repeat(a, 2, axis=0), 3, axis=1)[::2, ::3]
    yield "big-endian", a.astype(">f8")


def test_every_entry_point_reads_every_layout_of_a_non_square_mask():
    # Issue 20: a 5 x 8 random mask in Fortran order gave 164.51 bits where the 2D FFT formula
    # gives 156.93 (the buffer was read as row-major).
    rng = np.random.default_rng(7)
    a = (rng.random((5, 8)) < 0.5).astype(np.float64)
    a[0, 0], a[4, 7], a[1, 6] = 1.0, 0.0, 1.0  # not symmetric under any transpose or flip
    theta, w, j = 100.0, 1.0, 0.5
    n, p = a.size, a.mean()
    s = np.abs(np.fft.fft2(a)) ** 2
    mi_ref = np.sum(np.log1p(theta * s / (n * (w + p * j)))) / np.log(2)
    mse_ref = np.sum(1.0 / (1.0 / theta + s / (n * (w + p * j))))
    report = umbra.check_mask(np.ascontiguousarray(a))
    assert report != umbra.check_mask(np.ascontiguousarray(a.T)), "the report must see the orientation"
    for name, arr in _layouts(a):
        assert arr.shape == (5, 8), name
        assert np.array_equal(arr, a), name
        got = umbra.mi(arr, theta=theta, w=w, j=j)
        assert got["mi_bits"] == pytest.approx(mi_ref, rel=1e-12), name
        assert list(got["shape"]) == [5, 8], name
        assert umbra.mse(arr, theta=theta, w=w, j=j)["mse_total"] == pytest.approx(mse_ref, rel=1e-12), name
        assert umbra.check_mask(arr) == report, name


def test_bad_conditions_raise():
    a = np.array([1.0, 0.0, 1.0])
    with pytest.raises(ValueError, match="theta"):
        umbra.mi(a, theta=-1)
    with pytest.raises(ValueError, match="per-pixel"):
        umbra.mi(a, theta=1, normalisation="per pixel")
    with pytest.raises(ValueError, match="beta"):
        umbra.mi(a, theta=1, beta=1.5)
    with pytest.raises(ValueError, match="IID"):
        umbra.mi(np.ones((3, 3)), theta=1, beta=0.5)
    with pytest.raises(ValueError, match="aperture"):
        umbra.limit("square", theta=1)
    with pytest.raises(ValueError):
        umbra.pstar(-1, 1)


def test_pstar_balances_its_approximations():
    r = umbra.pstar(1.0, 0.01)
    assert r["approximations"][0]["applies"]
    assert r["p"] == pytest.approx(0.5 - 0.01 / 8, abs=1e-4)
    assert umbra.pstar(1.0, 1.0)["p"] == pytest.approx(np.sqrt(2) - 1, rel=1e-9)


# ---------------------------------------------------------------- design, simulate, verify


def test_design_recommends_the_best_and_ranks_a_users_mask():
    d = umbra.design(n=31, theta=10, w=1, j=1)
    best = d["candidates"][d["recommended"]]
    occluders = [c for c in d["candidates"] if c["kind"] != "lens"]
    assert best["mi_bits"] == max(c["mi_bits"] for c in occluders)
    assert d["recommended_mask"].shape == (31,)
    mine = umbra.mi(d["recommended_mask"], theta=10, w=1, j=1)["mi_bits"]
    assert mine == pytest.approx(best["mi_bits"], rel=1e-12)
    two = umbra.design(mask=off_by_one_mura(13), theta=100)
    assert two["shape"] == [13, 13] and two["recommended_mask"].shape == (13, 13)
    kinds = {c["kind"] for c in two["candidates"]}
    assert {"user", "family"} <= kinds
    with pytest.raises(ValueError, match="not both"):
        umbra.design(n=13, mask=mura_2d(13), theta=1)
    with pytest.raises(ValueError, match="give n"):
        umbra.design(theta=1)


def scene_dict(name):
    try:
        import tomllib
    except ImportError:  # Python < 3.11
        pytest.skip("tomllib needs Python 3.11")
    with open(REPO / "examples" / name, "rb") as f:
        return tomllib.load(f)


def test_explain_prints_the_plan_the_command_line_prints_for_every_example():
    # The plan, nothing run: the same value as `umbra simulate --explain --json`, field for
    # field, and the same lines as `umbra simulate --explain`, on every example scene.
    examples = sorted((REPO / "examples").glob("*.toml"))
    assert len(examples) >= 10
    for path in examples:
        got = umbra.explain(path)
        assert got == cli_json("simulate", "--explain", "--json", str(path)), path.name
        r = subprocess.run([umbra_bin(), "simulate", "--explain", str(path)], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        assert r.stdout.splitlines() == got["text"], path.name
        assert "report" not in got
        assert sum(1 for x in got["rules"] if x["chosen"]) == 1
        assert got["operator"]["recipe"]["recipe"], path.name
        assert got["solver"]["route"] and got["discretisation"]["sigma2"] > 0
    # The run reports the plan it ran: the same plan as explain.
    run = umbra.simulate(REPO / "examples" / "off-halfway.toml")
    assert run["plan"] == umbra.explain(REPO / "examples" / "off-halfway.toml")


def test_simulate_a_file_and_the_same_scene_as_a_dict():
    f = umbra.simulate(REPO / "examples" / "off-halfway.toml")
    d = umbra.simulate(scene_dict("off-halfway.toml"))
    assert f["report"] == d["report"]
    assert np.array_equal(f["reconstruction"], d["reconstruction"])
    assert f["scene"].dtype == np.float64 and f["observation"].ndim == 1
    e = umbra.explain(REPO / "examples" / "off-halfway.toml")
    assert any(x["name"] == "off halfway" and x["present"] for x in e["effects"])
    assert [r["rule"] for r in e["rules"] if r["chosen"]] == ["stretched Toeplitz"]
    two = umbra.simulate(REPO / "examples" / "xor-2d.toml")
    assert two["scene"].ndim == 2
    with pytest.raises(ValueError, match="unknown field|theta"):
        umbra.simulate({"occluder": {"kind": "random"}, "nonsense": 1})
    with pytest.raises(TypeError):
        umbra.simulate(42)
    # A scene file that cannot be read is an OSError (the structured error's kind is io).
    with pytest.raises(OSError, match="cannot read"):
        umbra.simulate("/no/such/scene.toml")


def test_verify_one_claim_and_refuse_an_unknown_one():
    ids = umbra.claim_ids()
    assert "pinhole-mi" in ids and len(ids) >= 30
    (r,) = umbra.verify("pinhole-mi")
    assert r["id"] == "pinhole-mi" and r["verdict"] and not r["regression"]
    with pytest.raises(ValueError, match="no claim"):
        umbra.verify("no-such-claim")
    with pytest.raises(ValueError, match="tier"):
        umbra.verify("pinhole-mi", tier="medium")


# ---------------------------------------------------------------- the same answers as the CLI


def strip_times(v):
    if isinstance(v, dict):
        return {k: strip_times(x) for k, x in v.items() if k not in ("mi_seconds", "seconds")}
    if isinstance(v, list):
        return [strip_times(x) for x in v]
    return v


def test_results_equal_the_cli_json(tmp_path):
    seq = "111101011001000"
    a = np.array([int(c) for c in seq], dtype=np.uint8)
    cli = cli_json("mi", "--seq", seq, "--theta", "10", "--w", "1", "--j", "2", "--beta", "0.3", "--json")
    py = umbra.mi(a, theta=10, w=1, j=2, beta=0.3)
    for k in py:
        assert py[k] == cli[k], k
    py = umbra.mse(a, theta=10, w=1, j=2, beta=0.3)
    for k in ("mse_total", "mse_per_pixel", "t", "model"):
        assert py[k] == cli[k], k
    assert umbra.limit("onoff", theta=10, w=1, j=1, beta=0.5) == cli_json(
        "limit", "onoff", "--theta", "10", "--w", "1", "--j", "1", "--beta", "0.5", "--json"
    )
    assert umbra.pstar(2, 3) == cli_json("pstar", "--w", "2", "--j", "3", "--json")
    assert umbra.construction("ura-2d", 5) == cli_json("construct", "ura-2d", "5", "--json")
    assert umbra.construction("singer", 31) == cli_json("construct", "singer", "31", "--json")
    row = umbra.construct("singer", 127)
    cli = cli_json("det", "--row", ",".join(map(str, row)), "--full", "--json")
    assert umbra.det(row) == int(cli["det"]["value"])
    bad = off_by_one_mura(13)
    path = tmp_path / "bad.npy"
    np.save(path, bad)
    cli = cli_json("mask", "check", str(path), "--json", "--full-det")
    py = umbra.check_mask(bad)
    cli["det"]["value"] = int(cli["det"]["value"])
    assert py == cli
    assert strip_times(umbra.design(n=63, theta=100, beta=0.1)) | {"recommended_mask": None} == strip_times(
        cli_json("design", "--n", "63", "--theta", "100", "--beta", "0.1", "--json")
    ) | {"recommended_mask": None}
    sim = umbra.simulate(REPO / "examples" / "flat-halfway.toml")
    cli = cli_json("simulate", "examples/flat-halfway.toml", "--json")
    assert sim["report"] == cli["report"] and sim["plan"] == cli["plan"]
    (v,) = umbra.verify("pinhole-mi")
    cli = cli_json("verify", "--only", "pinhole-mi", "--json")
    assert strip_times(v) == strip_times(cli[0])


# ---------------------------------------------------------------- GIL and Ctrl-C


def test_the_gil_is_released_during_a_long_call():
    rng = np.random.default_rng(2)
    row = rng.integers(-1, 2, size=3000)
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(1)
            done.wait(0.005)

    t = threading.Thread(target=count)
    t.start()
    umbra.det(row, method="multimodular")
    done.set()
    t.join()
    # A call holding the GIL for its whole length would leave the counter at about one tick.
    assert len(ticks) > 3


def test_ctrl_c_interrupts_a_long_run():
    script = textwrap.dedent(
        """
        import signal, umbra
        # A job started in the background may inherit SIGINT ignored; restore Python's handler
        # so that the interrupt below reaches the call as a KeyboardInterrupt.
        signal.signal(signal.SIGINT, signal.default_int_handler)
        signal.setitimer(signal.ITIMER_REAL, 0.5)
        signal.signal(signal.SIGALRM, lambda *a: signal.raise_signal(signal.SIGINT))
        try:
            umbra.verify(tier="full")
            print("finished")
        except KeyboardInterrupt:
            print("interrupted")
        """
    )
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert r.stdout.strip() == "interrupted", r.stdout + r.stderr


def test_every_function_is_documented():
    for name in umbra.__all__:
        doc = getattr(umbra, name).__doc__
        assert doc and len(doc) > 80, name


def test_docs_python_md_shows_real_output():
    """Every ```python block of docs/python.md, run in order: its printed lines are the block's
    '# ' comment lines at column 0."""
    import contextlib
    import io
    import re

    text = (REPO / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) >= 3
    env = {}
    for block in blocks:
        expected = [line[2:] for line in block.splitlines() if line.startswith("# ")]
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            exec(block, env)
        assert out.getvalue().splitlines() == expected


# ---------------------------------------------------------------- regressions from review


def test_noise_that_underflows_is_refused_not_a_crash():
    # W = 0 and p J below the smallest double: every SNR would be infinite.
    with pytest.raises(ValueError, match="W \\+ pJ"):
        umbra.mi(np.array([1.0, 0.0, 0.0]), theta=10, w=0, j=5e-324)
    with pytest.raises(ValueError, match="W \\+ pJ"):
        umbra.design(n=31, theta=10, w=0, j=5e-324)


def test_determinants_beyond_pythons_string_limit_are_exact():
    row = umbra.construct("singer", 8191)
    v, k = 8191, 4096
    lam = k * (k - 1) // (v - 1)
    d = umbra.det(row)
    assert abs(d) == k * (k - lam) ** ((v - 1) // 2)
    assert d.bit_length() > 4300 * 3.3


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf")])
def test_non_finite_conditions_are_refused_by_name(bad):
    m = np.array([1.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="beta"):
        umbra.mi(m, theta=10, beta=bad)
    with pytest.raises(ValueError, match="theta"):
        umbra.mi(m, theta=bad)
    with pytest.raises(ValueError, match="W"):
        umbra.mse(m, theta=1, w=bad)


def test_extreme_ratios_and_edge_arguments():
    assert umbra.pstar(1e308, 1e-308)["p"] == pytest.approx(0.5, abs=1e-15)
    with pytest.raises(ValueError, match="odd prime"):
        umbra.construct("mura-2d", 2)
    for call in (
        lambda: umbra.limit("pinhole", theta=1, normalisation="total", n=-1),
        lambda: umbra.design(n=2**64, theta=1),
        lambda: umbra.design(n=31, theta=1, seed=-1),
        lambda: umbra.mi(np.ones(3), theta=10**400),
        lambda: umbra.det([2**64, 1]),
        lambda: umbra.design(n=31),
        lambda: umbra.check_mask(np.ones(3), hexagonal="no"),
    ):
        with pytest.raises(ValueError):
            call()
    with pytest.raises(TypeError, match="masked"):
        umbra.check_mask(np.ma.masked_array([1, 0, 1], mask=[0, 1, 0]))
    assert umbra.check_mask(np.array([1, 1, 0, 1, 0, 0, 0], dtype=np.float16))["weight"] == 3


def test_scene_dicts_take_numpy_scalars_and_refuse_nan():
    scene = scene_dict("flat-halfway.toml")
    scene["run"]["n"] = np.int64(scene["run"]["n"])
    assert umbra.simulate(scene)["report"] == umbra.simulate(REPO / "examples" / "flat-halfway.toml")["report"]
    scene = scene_dict("flat-halfway.toml")
    scene["noise"] = {"theta": float("nan")}
    with pytest.raises(ValueError, match="theta"):
        umbra.simulate(scene)


# ------------------------------------------------- issue 20: messages and readings


def test_messages_name_their_argument():
    a = np.array([1.0, 0.0, 1.0, 1.0])
    for call, name in [
        (lambda: umbra.mse(a, theta=1.0, t=None), "t"),
        (lambda: umbra.mse(a, theta=1.0, t="x"), "t"),
        (lambda: umbra.pstar(None, 1), "w"),
        (lambda: umbra.mi(a, theta=1.0, normalisation=None), "normalisation"),
        (lambda: umbra.verify(only=5), "only"),
    ]:
        with pytest.raises(ValueError) as e:
            call()
        assert str(e.value).startswith(name + " ="), str(e.value)


def test_design_takes_a_single_p_and_a_plus_minus_one_mask_is_read_as_check_mask_reads_it():
    r = umbra.design(n=31, theta=10.0, p=0.3)
    assert any(c["name"].startswith("flat p~0.300") for c in r["candidates"]), [c["name"] for c in r["candidates"]]
    a01 = umbra.construct("paley", 7).astype(np.float64)
    pm = 2.0 * a01 - 1.0
    got = umbra.mi(pm, theta=10.0)
    assert got["mi_bits"] == pytest.approx(umbra.mi(a01, theta=10.0)["mi_bits"], rel=1e-15)
    assert "-1 -> 0" in got["reading"]
    assert "reading" not in umbra.mi(a01, theta=10.0)


def test_huge_masks_are_refused_before_conversion():
    big = np.zeros(2**26 + 1, dtype=np.uint8)
    with pytest.raises(ValueError, match="2\\^26"):
        umbra.mi(big, theta=1.0)


def test_a_scene_dict_with_a_bad_run_size_names_the_key():
    for bad in (-8, 8.0, "8"):
        scene = {"occluder": {"kind": "pinhole"}, "noise": {"snr_db": 10}, "run": {"n": bad}}
        with pytest.raises(ValueError, match="run.n"):
            umbra.simulate(scene)


def test_the_native_stubs_are_the_extension_s_own_signatures():
    # python/stubgen.py writes _umbra.pyi from the Rust source; here the stub's parameter names
    # and order are held to the built extension's signatures, and every exported function has
    # a stub (CI also runs `stubgen.py --check` against the source).
    import ast
    import inspect

    from umbra import _umbra

    stub = Path(umbra.__file__).with_name("_umbra.pyi")
    tree = ast.parse(stub.read_text())
    stubs = {f.name: [a.arg for a in f.args.args] for f in tree.body if isinstance(f, ast.FunctionDef)}
    native = {
        name: list(inspect.signature(fn).parameters)
        for name, fn in vars(_umbra).items()
        if callable(fn) and not name.startswith("_")
    }
    assert stubs == native



def test_the_condition_defaults_and_words_are_the_library_s():
    # The modelling words (normalisation, exponent, z, convention) are parsed by the library's
    # enums; the defaults in each wrapper's signature must be the enum's default word, and every
    # accepted spelling must be taken while a near miss is refused naming the key.
    import inspect

    words = umbra._umbra.condition_words()
    assert set(words) == {"normalisation", "exponent", "z", "convention"}
    seen = 0
    for fn in (umbra.mi, umbra.mse, umbra.limit, umbra.design):
        for key, p in inspect.signature(fn).parameters.items():
            if key in words:
                assert p.default == words[key]["default"], (fn.__name__, key, p.default)
                seen += 1
    assert seen >= 8
    mask = np.array([1, 1, 1, 0, 1, 0, 0], dtype=float)
    base = umbra.mi(mask, theta=10.0, beta=0.5)["mi_bits"]
    for word in words["exponent"]["accepted"]:
        r = umbra.mi(mask, theta=10.0, beta=0.5, exponent=word)
        assert r["model"]["prior"]["exponent"] in words["exponent"]["accepted"]
        if word in ("2k/n", "two-k-over-n"):
            assert r["mi_bits"] == base
    with pytest.raises(ValueError, match="normalisation"):
        umbra.mi(mask, theta=10.0, normalisation="per pixel")


# --- Chapter 4: the corner camera, corner errors, the doorway camera --------------------------


def _floor_video(scene, rows=48, cols=48, corner=(2.0, 45.0), radius=44.0):
    """A floor video built here from the geometry alone: pixel (row, col) at angle
    phi = atan2(corner_row - row, col - corner_col) from the +column axis sees the hidden bins
    below phi, bin j weighted by clamp((phi - j delta) / delta, 0, 1)."""
    t, m = scene.shape
    delta = (np.pi / 2) / m
    rr, cc = np.mgrid[0:rows, 0:cols]
    u, v = cc - corner[0], corner[1] - rr
    d = np.hypot(u, v)
    phi = np.arctan2(v, u)
    inside = (d > 0) & (d <= radius) & (phi >= 0) & (phi <= np.pi / 2)
    w = np.clip((phi[..., None] - np.arange(m) * delta) / delta, 0.0, 1.0) * inside[..., None]
    return np.einsum("hwm,tm->thw", w, scene) + 5.0


def _subject(t=10, m=24):
    centres = np.linspace(0.2, 0.8, t) * m
    j = np.arange(m) + 0.5
    return 0.3 + np.exp(-0.5 * ((j[None, :] - centres[:, None]) / 1.2) ** 2)


def test_corner_reconstruct_tracks_a_subject_in_every_layout():
    scene = _subject()
    video = _floor_video(scene)
    x, info = umbra.corner_reconstruct(
        video, corner=(2, 45), radius=44, bins=24, noise_variance=1e-4, prior_variance=1.0
    )
    assert x.shape == (10, 24) and info["shape"] == [10, 24]
    truth = scene - scene.mean(axis=0)
    assert np.all(np.abs(x.argmax(axis=1) - truth.argmax(axis=1)) <= 1)
    # Fortran order, a transposed-back view and a negatively strided copy give the same numbers.
    for v in (np.asfortranarray(video), video.transpose(0, 2, 1).copy().transpose(0, 2, 1), video[::-1][::-1]):
        y, _ = umbra.corner_reconstruct(v, corner=(2, 45), radius=44, bins=24, noise_variance=1e-4, prior_variance=1.0)
        np.testing.assert_array_equal(y, x)
    # Colour: each channel reconstructed on its own.
    rgb = np.stack([video, 2 * video, video + 1], axis=-1)
    y, info = umbra.corner_reconstruct(rgb, corner=(2, 45), radius=44, bins=24, noise_variance=1e-4, prior_variance=1.0)
    assert y.shape == (10, 24, 3)
    np.testing.assert_allclose(y[..., 0], x, atol=1e-9)
    np.testing.assert_allclose(y[..., 1], 2 * x, atol=1e-9)
    np.testing.assert_allclose(y[..., 2], x, atol=1e-9)


def test_corner_reconstruct_refuses_bad_videos_by_name():
    video = _floor_video(_subject())
    bad = video.copy()
    bad[3, 7, 9] = np.nan
    with pytest.raises(ValueError, match=r"frame 3, pixel \(row 7, column 9\)"):
        umbra.corner_reconstruct(bad, corner=(2, 45), radius=44, bins=24)
    with pytest.raises(ValueError, match=r"\(T, H, W\)"):
        umbra.corner_reconstruct(video[0], corner=(2, 45), radius=44, bins=24)
    with pytest.raises(ValueError, match="corner column"):
        umbra.corner_reconstruct(video, corner=(99, 45), radius=44, bins=24)
    with pytest.raises(ValueError, match="corner"):
        umbra.corner_reconstruct(video, corner=5, radius=44, bins=24)


def test_corner_error_matches_the_dark_side_closed_form_elementwise():
    theta = np.array([0.3, 0.7, 1.2])
    dx, dy = -0.01, 0.02
    out = umbra.corner_error(theta[:, None], dx, np.array([dy, 2 * dy]))
    assert out["phi_hat"].shape == (3, 2) and out["defined"].all()
    # Dark side of the shadow line: phi = theta + asin(2 s c / (s - c)), s = dx cos - dy sin.
    for k, yy in enumerate([dy, 2 * dy]):
        s = dx * np.cos(theta) - yy * np.sin(theta)
        c = np.cos(theta)
        want = theta + np.arcsin(2 * s * c / (s - c))
        np.testing.assert_allclose(out["phi_hat"][:, k], want, rtol=0, atol=1e-12)
        np.testing.assert_allclose(out["i_max"][:, k], 1 + dx - yy * np.tan(theta), atol=1e-12)
    assert set(out["side"]) == {"dark"}
    # Lit side: I_max is 1, not the printed form.
    lit = umbra.corner_error(0.7, 0.02, 0.0)
    assert lit["side"] == ["lit"] and float(lit["i_max"]) == 1.0 and float(lit["i_max_printed"]) > 1.0
    with pytest.raises(ValueError, match="theta"):
        umbra.corner_error(2.0, 0.0, 0.0)


def test_stereo_depth_is_exact_on_noiseless_angles():
    b = 1.5
    x = np.array([-1.0, 0.3, 0.75, 2.4])
    z = np.array([[1.0], [4.0]])
    t1, t2 = np.arctan2(x, z), np.arctan2(b - x, z)
    xh, zh = umbra.stereo_depth(b, t1, t2)
    assert xh.shape == (2, 4)
    np.testing.assert_allclose(xh, np.broadcast_to(x, (2, 4)), atol=1e-12)
    np.testing.assert_allclose(zh, np.broadcast_to(z, (2, 4)), rtol=1e-12)
    with pytest.raises(ValueError, match="element 1"):
        umbra.stereo_depth(1.0, [0.2, -0.5], [0.1, 0.2])
    # A thick wall: an object behind the left wall (x < 0) is seen past the jamb's far corner at
    # depth T, so theta_1 = atan2(x, z - T); triangulation inverts it exactly.
    t, xs, zs = 0.4, np.array([-1.5, 0.5, 2.0]), np.array([2.0, 3.0, 2.5])
    t1 = np.arctan2(xs, zs - np.where(xs < 0, t, 0.0))
    t2 = np.arctan2(b - xs, zs - np.where(xs > b, t, 0.0))
    xh, zh = umbra.stereo_depth(b, t1, t2, thickness=t)
    np.testing.assert_allclose(xh, xs, atol=1e-12)
    np.testing.assert_allclose(zh, zs, atol=1e-12)


def test_check_mask_does_not_call_a_tiny_nonzero_frequency_singular():
    # A row of ones with two adjacent zeros: |A_hat(k)| = |1 + w^k| off DC, smallest
    # 2 sin(pi / (2n)) = 1.6e-4 at n = 20001 (invertible), exactly 0 at k = n/2 for even n.
    for n, singular in ((20001, False), (20002, True)):
        row = np.ones(n, dtype=np.uint8)
        row[5:7] = 0
        p = umbra.check_mask(row)["power"]
        assert p["method"] == "fft"
        assert p["singular"] is singular
        if singular:
            assert p["condition_number"] is None and p["min_power"] == 0.0
        else:
            want = (n - 2) / (2 * np.sin(np.pi / (2 * n)))
            assert abs(p["condition_number"] - want) / want <= p["condition_relative_error"] < 1e-3
