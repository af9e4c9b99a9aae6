"""The Python module granjam (docs/python.md) against the CLI: packings round-trip through Python,
Packing.info() and granjam.theory give the numbers of `granjam info --json` and `granjam theory
--json`, and bad arguments raise ValueError naming the parameter.

Run by tests/python/run_module_tests.sh (CTest python_module), which sets PYTHONPATH to the
module's directory and GRANJAM_BINARY to the granjam executable.
"""
import json
import math
import os
import subprocess

import numpy as np
import pytest

import granjam

BINARY = os.environ.get("GRANJAM_BINARY", "granjam")
ARRAYS = ["position", "radius", "velocity", "angular_velocity", "mass", "id", "box", "pairs",
          "normal_force", "tangential_force", "sliding"]


def cli_json(*args):
    out = subprocess.run([BINARY, *args, "--json"], check=True, capture_output=True, text=True,
                         env={**os.environ, "OMP_NUM_THREADS": "1"})
    return json.loads(out.stdout)


def make_packing(path, dim, pressure):
    subprocess.run([BINARY, "pack", "--dim", str(dim), "--n", "120", "--mu", "0.3", "--pressure",
                    str(pressure), "--quiet", "--threads", "1", "-o", str(path)],
                   check=True, capture_output=True, env={**os.environ, "OMP_NUM_THREADS": "1"})
    return path


@pytest.fixture(scope="module")
def packing3d(tmp_path_factory):
    return make_packing(tmp_path_factory.mktemp("p3") / "p3.h5", 3, 1e6)


@pytest.fixture(scope="module")
def packing2d(tmp_path_factory):
    return make_packing(tmp_path_factory.mktemp("p2") / "p2.h5", 2, 1e3)


def close(a, b, rel=1e-12):
    if a is None or b is None:  # an undefined value (no backbone) is None in Python, null in JSON
        return a is None and b is None
    return math.isclose(a, b, rel_tol=rel, abs_tol=0.0)


def test_arrays_have_the_file_layout(packing3d):
    p = granjam.Packing.load(str(packing3d))
    assert p.dim == 3 and p.n == 120
    assert p.position.shape == (120, 3) and p.position.dtype == np.float64
    assert p.radius.shape == (120,)
    assert p.velocity.shape == (120, 3)
    assert p.angular_velocity.shape == (120, 3)
    assert p.box.shape == (3,)
    m = p.pairs.shape[0]
    assert m > 0 and p.pairs.shape == (m, 2) and p.pairs.dtype == np.uint32
    assert np.all(p.pairs[:, 0] < p.pairs[:, 1])
    assert p.normal_force.shape == (m,) and p.tangential_force.shape == (m, 3)
    assert p.sliding.shape == (m,) and p.sliding.dtype == np.uint8
    assert p.metadata["mu"] == 0.3 and p.metadata["n"] == 120 and p.metadata["source"] == "granjam pack"
    assert p.stored_checksum.startswith("sha256:")
    assert np.all((p.position >= 0) & (p.position < p.box))


def test_arrays_are_read_only_views_that_outlive_the_name(packing3d):
    p = granjam.Packing.load(str(packing3d))
    x = p.position
    assert not x.flags.writeable
    with pytest.raises(ValueError):
        x[0, 0] = 1.0
    first = x.copy()
    del p
    np.testing.assert_array_equal(x, first)  # the array keeps the packing alive


@pytest.mark.parametrize("which", ["packing3d", "packing2d"])
def test_round_trip_through_python(which, request, tmp_path):
    path = request.getfixturevalue(which)
    a = granjam.Packing.load(str(path))
    out = tmp_path / "copy.h5"
    a.save(str(out))
    b = granjam.Packing.load(str(out))
    assert b.dim == a.dim
    for name in ARRAYS:
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype and x.shape == y.shape, name
        np.testing.assert_array_equal(x, y, err_msg=name)
    assert b.metadata == a.metadata
    assert b.stored_checksum == a.stored_checksum  # the same content, the same checksum
    if a.dim == 2:
        assert a.angular_velocity.shape == (a.n,) and a.position.shape == (a.n, 2)
    # The copy is a valid packing file for the CLI too.
    assert cli_json("info", str(out), "--verify")["checksum"]["ok"]


@pytest.mark.parametrize("which", ["packing3d", "packing2d"])
def test_info_matches_the_cli(which, request):
    path = request.getfixturevalue(which)
    py = granjam.Packing.load(str(path)).info()
    cli = cli_json("info", str(path))
    for key in ["z", "z_all", "rattler_fraction", "phi", "pressure", "kappa", "n_m", "isostatic_margin",
                "force_residual", "torque_residual", "isostatic_bound"]:
        assert close(py[key], cli[key]), (key, py[key], cli[key])
    for key in ["dim", "n", "contacts", "rattlers", "rattler_min_contacts", "mu"]:
        assert py[key] == cli[key], key
    assert close(py["sliding_fraction"], cli["sliding_fraction"]["0.001"])


def test_info_options_match_the_cli(packing3d):
    py = granjam.Packing.load(str(packing3d)).info(rattler_min_contacts=3, sliding_tolerance=1e-2, mu=0.5)
    cli = cli_json("info", str(packing3d), "--rattler-min-contacts", "3", "--sliding-tolerance", "1e-2",
                   "--mu", "0.5")
    assert py["z"] > 0 and py["n_m"] is not None
    for key in ["z", "rattler_fraction", "n_m", "isostatic_margin", "kappa"]:
        assert close(py[key], cli[key]), key


@pytest.mark.parametrize("dim", [3, 2])
def test_theory_matches_the_cli(dim):
    cli = cli_json("theory", "--dim", str(dim), "--mu", "0.1")
    t = granjam.theory
    assert close(float(t.z(0.1, dim=dim)), cli["z"])
    assert close(float(t.sliding_fraction(0.1, dim=dim)), cli["sliding_fraction"])
    if dim == 3:
        assert close(float(t.phi(t.z(0.1))), cli["phi"])
    pred = t.predict(0.1, dim=dim)
    for key in ["z", "sliding_fraction", "eta", "n_m", "isostatic_margin", "kappa"]:
        assert close(pred[key], cli[key]), key
    assert t.paper_kappa(dim) == cli["kappa"]


def test_theory_is_vectorised_and_matches_the_cli_tables():
    mu = np.array([0.0, 0.01, 0.1, 1.0, 10.0, np.inf])
    z = granjam.theory.z(mu)
    assert z.shape == mu.shape and z[0] == 6.0 and z[-1] == 4.0
    assert np.all(np.diff(z) < 0)
    np.testing.assert_array_equal(granjam.theory.z(mu.reshape(2, 3)), z.reshape(2, 3))
    assert isinstance(granjam.theory.z(0.1), float)

    table = cli_json("theory", "--dim", "3", "--table", "u", "--mu", "0.1", "--u-min", "0.01", "--u-max", "10",
                     "--points", "7")
    u = np.array(table["data"]["u"], dtype=float)
    np.testing.assert_allclose(granjam.theory.ratio_density(u), table["data"]["p_inf"], rtol=1e-12, atol=0)

    table = cli_json("theory", "--dim", "2", "--kappa", "2.5", "--table", "mu", "--mu-min", "0.01", "--mu-max",
                     "100", "--points", "9")
    mu = np.array(table["data"]["mu"], dtype=float)
    np.testing.assert_allclose(granjam.theory.z(mu, dim=2, kappa=2.5), table["data"]["z"], rtol=1e-12, atol=0)
    np.testing.assert_allclose(granjam.theory.sliding_fraction(mu, dim=2, kappa=2.5),
                               table["data"]["sliding_fraction"], rtol=1e-12, atol=0)


def test_missing_file_is_a_value_error(tmp_path):
    missing = str(tmp_path / "missing.h5")
    with pytest.raises(ValueError, match="missing.h5") as e:
        granjam.Packing.load(missing)
    assert isinstance(e.value, granjam.InputError) and e.value.parameter == missing


def test_not_a_packing_file_is_a_value_error(tmp_path):
    bad = tmp_path / "bad.h5"
    bad.write_text("not HDF5\n")
    with pytest.raises(ValueError, match="bad.h5"):
        granjam.Packing.load(str(bad))


@pytest.mark.parametrize("call, parameter", [
    (lambda: granjam.theory.z(0.1, dim=4), "dim"),
    (lambda: granjam.theory.sliding_fraction(0.1, dim=4), "dim"),
    (lambda: granjam.theory.ratio_density(0.1, dim=1), "dim"),
    (lambda: granjam.theory.phi(4.5, dim=2), "dim"),
    (lambda: granjam.theory.predict(0.1, dim=4), "dim"),
    (lambda: granjam.theory.z(-0.1), "mu"),
    (lambda: granjam.theory.z(np.array([0.1, np.nan])), "mu"),
    (lambda: granjam.theory.z(0.1, kappa=0.0), "kappa"),
    (lambda: granjam.theory.ratio_density(0.1, kappa=np.inf), "kappa"),
])
def test_bad_theory_arguments_name_the_parameter(call, parameter):
    with pytest.raises(ValueError, match=f"^{parameter}: ") as e:
        call()
    assert e.value.parameter == parameter


def test_bad_info_arguments_name_the_parameter(packing3d):
    p = granjam.Packing.load(str(packing3d))
    for kwargs, parameter in [({"mu": -1.0}, "mu"), ({"force_threshold": -1.0}, "force_threshold"),
                              ({"rattler_min_contacts": 0}, "rattler_min_contacts"),
                              ({"sliding_tolerance": 1.0}, "sliding_tolerance")]:
        with pytest.raises(ValueError, match=f"^{parameter}: "):
            p.info(**kwargs)


def test_write_failure_is_a_runtime_error(packing3d, tmp_path):
    p = granjam.Packing.load(str(packing3d))
    with pytest.raises(RuntimeError):
        p.save(str(tmp_path / "no" / "such" / "dir" / "x.h5"))
