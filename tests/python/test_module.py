"""The Python module granjam (docs/python.md) against the CLI: packings round-trip through Python,
Packing.info() and granjam.theory give the numbers of `granjam info --json` and `granjam theory
--json`, granjam.pack() gives the bits of `granjam pack` (and the same bits twice, on 1 or 2
threads) with the CLI's validation, its progress callback is called and its exceptions stop the
run, Packing.from_arrays() rebuilds a packing and checks its arrays, granjam.analysis gives the
numbers of `granjam analyze --json` and `granjam info --json`, and bad arguments raise ValueError
naming the parameter.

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


def assert_same_packing(a, b):
    assert a.dim == b.dim
    for name in ARRAYS:
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype and x.shape == y.shape, name
        np.testing.assert_array_equal(x, y, err_msg=name)
    assert a.metadata == b.metadata
    assert a.protocol.keys() == b.protocol.keys()
    assert a.checksum() == b.checksum()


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
    assert_same_packing(a, b)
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
        # A mu = 0.3 packing defines every one of them: close(None, None) must not hide a shared
        # regression to null.
        assert py[key] is not None and cli[key] is not None, key
        assert close(py[key], cli[key]), (key, py[key], cli[key])
    for key in ["dim", "n", "contacts", "rattlers", "rattler_min_contacts", "mu"]:
        assert py[key] == cli[key], key
    assert py["sliding_fraction"] is not None
    assert close(py["sliding_fraction"], cli["sliding_fraction"]["0.001"])


def test_info_options_match_the_cli(packing3d):
    py = granjam.Packing.load(str(packing3d)).info(rattler_min_contacts=3, sliding_tolerance=1e-2, mu=0.5)
    cli = cli_json("info", str(packing3d), "--rattler-min-contacts", "3", "--sliding-tolerance", "1e-2",
                   "--mu", "0.5")
    assert py["z"] > 0 and py["n_m"] is not None
    for key in ["z", "rattler_fraction", "n_m", "isostatic_margin", "kappa"]:
        assert py[key] is not None, key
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


# ---- granjam.pack ---------------------------------------------------------------------------

# The options of the CLI packings above (make_packing), as pack() keywords.
PACK3D = dict(dim=3, n=120, mu=0.3, pressure=1e6, threads=1)


@pytest.fixture(scope="module")
def packed3d():
    calls = []
    p = granjam.pack(**PACK3D, progress=calls.append, progress_every=0)
    return p, calls


def test_pack_gives_the_bits_of_the_cli(packed3d, packing3d):
    p, _ = packed3d
    cli = granjam.Packing.load(str(packing3d))
    assert_same_packing(p, cli)
    assert p.checksum() == cli.stored_checksum
    assert p.stored_checksum is None  # not read from a file
    assert p.metadata["source"] == "granjam pack" and p.metadata["static_reached"] == 1


def test_pack_is_deterministic_on_any_thread_count(packed3d):
    # A second call with the same seed, on 2 threads, gives the same bits.
    assert_same_packing(granjam.pack(**{**PACK3D, "threads": 2}), packed3d[0])


def test_pack_then_save_is_the_cli_file(packed3d, packing3d, tmp_path):
    out = tmp_path / "py.h5"
    packed3d[0].save(str(out))
    assert granjam.Packing.load(str(out)).stored_checksum == granjam.Packing.load(str(packing3d)).stored_checksum


def test_progress_callback_sees_the_progress_line(packed3d):
    _, calls = packed3d
    assert len(calls) > 10
    keys = {"stage", "rung", "rungs", "target_pressure", "pressure", "phi", "z_all", "kinetic_ratio", "step",
            "time_step", "strain_rate", "steps_per_second", "elapsed", "eta"}
    assert all(set(c) == keys for c in calls)
    assert {c["stage"] for c in calls} <= {"compression", "relaxation", "done"}
    assert "compression" in {c["stage"] for c in calls} and "relaxation" in {c["stage"] for c in calls}
    steps = [c["step"] for c in calls]
    assert steps == sorted(steps) and all(c["rungs"] == 1 and c["target_pressure"] == 1e6 for c in calls)
    assert any(c["eta"] is not None for c in calls)


def test_an_exception_in_the_callback_stops_the_run():
    seen = []

    def stop(line):
        seen.append(line)
        raise KeyError("stop here")

    with pytest.raises(KeyError, match="stop here"):
        granjam.pack(**PACK3D, progress=stop, progress_every=0)
    assert len(seen) == 1  # stopped at the first call


def test_not_converged_carries_the_last_state():
    with pytest.raises(granjam.NotConvergedError, match="max_steps 1000") as e:
        granjam.pack(**PACK3D, max_steps=1000)
    assert isinstance(e.value, RuntimeError)
    last = e.value.packing
    assert last.metadata["static_reached"] == 0 and last.metadata["steps"] == 1000 and last.n == 120


def test_a_fixed_time_step_is_the_step_of_every_interval(packed3d):
    # time_step= (--time-step) replaces the advisor's dt: the file records it and the rule.
    advised = packed3d[0].metadata["time_step"]
    p = granjam.pack(**PACK3D, time_step=0.7 * advised)
    assert p.metadata["time_step"] == 0.7 * advised
    assert p.metadata["time_step_rule"].startswith("fixed") and packed3d[0].metadata["time_step_rule"].startswith("advisor")
    assert p.metadata["static_reached"] == 1


BAD_PACK = [
    ({"dim": 4}, "dim", ["--dim", "4"]),
    ({"n": 1}, "n", ["--n", "1"]),
    ({"n": 10}, "n", ["--n", "10"]),
    ({"phi_init": 0.9}, "phi_init", ["--phi-init", "0.9"]),
    ({"mu": -1.0}, "mu", ["--mu", "-1"]),
    ({"pressure": -1.0}, "pressure", ["--pressure", "-1"]),
    ({"pressure": 1e6, "jamming": True}, "jamming", ["--pressure", "1e6", "--jamming"]),
    ({"pressure": None, "jamming": False}, "pressure", []),
    ({"ladder": [1e3, 2e3]}, "ladder", ["--ladder", "1e3,2e3"]),
    ({"pressure": None, "ladder": [1e3]}, "ladder", ["--jamming", "--ladder", "1e3"]),
    ({"pressure": None, "ladder": [2e3, 1e3]}, "ladder", ["--jamming", "--ladder", "2e3,1e3"]),  # was "pressure"
    ({"pressure": 1e300}, "pressure", ["--pressure", "1e300"]),  # the pressure bound (docs/protocol.md)
    ({"pressure": None, "ladder": [1e3, 1e300]}, "ladder", ["--jamming", "--ladder", "1e3,1e300"]),
    ({"radius": -1.0}, "radius", ["--radius", "-1"]),
    ({"skin": 1.0}, "skin", ["--skin", "1"]),  # a box too narrow for the neighbour list
    ({"restitution": 0.0}, "restitution", ["--restitution", "0"]),
    ({"poisson": 0.7}, "poisson", ["--poisson", "0.7"]),
    ({"density": -1.0}, "density", ["--density", "-1"]),
    ({"youngs_modulus": -1.0}, "youngs_modulus", ["--youngs-modulus", "-1"]),
    ({"shear_modulus": 0.0}, "shear_modulus", ["--shear-modulus", "0"]),
    ({"inertial_number": 0.0}, "inertial_number", ["--inertial-number", "0"]),
    ({"inertial_number": 1e300}, "inertial_number", ["--inertial-number", "1e300"]),  # was "time_step"
    ({"controller_gain": 0.0}, "controller_gain", ["--controller-gain", "0"]),
    ({"controller_floor": 2.0}, "controller_floor", ["--controller-floor", "2"]),
    ({"background_damping": -1.0}, "background_damping", ["--background-damping", "-1"]),
    ({"relaxation": "steepest"}, "relaxation", ["--relaxation", "steepest"]),
    ({"force_tolerance": 0.0}, "force_tolerance", ["--force-tolerance", "0"]),
    ({"kinetic_tolerance": 0.0}, "kinetic_tolerance", ["--kinetic-tolerance", "0"]),
    ({"pressure_tolerance": 0.0}, "pressure_tolerance", ["--pressure-tolerance", "0"]),
    ({"force_threshold": -1.0}, "force_threshold", ["--force-threshold", "-1"]),
    ({"rattler_min_contacts": 0}, "rattler_min_contacts", ["--rattler-min-contacts", "0"]),
    ({"check_interval": 75}, "check_interval", ["--check-interval", "75"]),
    ({"max_steps": 0}, "max_steps", ["--max-steps", "0"]),
    ({"time_step": -1e-9}, "time_step", ["--time-step", "-1e-9"]),
    ({"time_step": 1e-6}, "time_step", ["--time-step", "1e-6"]),
    ({"threads": 0}, "threads", ["--threads", "0"]),
]


def test_a_gas_that_cannot_be_made_names_phi_init():
    # 3D phi_init 0.7399 is in range but far above jamming: the gas blows up while it is made,
    # which is bad input (it was a RuntimeError, the CLI's exit 3).
    with pytest.raises(granjam.InputError, match="^phi_init: the frictionless gas at phi 0.7399") as e:
        granjam.pack(**{**PACK3D, "n": 100, "phi_init": 0.7399})
    assert e.value.parameter == "phi_init" and "--" not in str(e.value)


@pytest.mark.parametrize("kwargs, parameter, cli", BAD_PACK, ids=[b[1] + str(i) for i, b in enumerate(BAD_PACK)])
def test_bad_pack_arguments_name_the_parameter_as_the_cli_does(kwargs, parameter, cli, tmp_path):
    args = {**PACK3D, **kwargs}
    with pytest.raises(granjam.InputError, match=f"^{parameter}: ") as e:
        granjam.pack(**args)
    assert e.value.parameter == parameter and isinstance(e.value, ValueError)
    assert "--" not in str(e.value)  # messages name keywords, not CLI options
    # granjam pack --check refuses the same options naming the same option.
    base = ["--n", "120"] + ([] if "pressure" in kwargs or "jamming" in kwargs else ["--pressure", "1e6"])
    r = subprocess.run([BINARY, "pack", *base, *cli, "--check", "-o", str(tmp_path / "x.h5")],
                       capture_output=True, text=True)
    option = "--" + parameter.replace("_", "-")
    assert r.returncode == 2 and option in r.stderr, (r.returncode, r.stderr)


@pytest.mark.parametrize("kwargs, parameter", [
    ({"n": "many"}, "n"), ({"n": 100.5}, "n"), ({"seed": -1}, "seed"), ({"dim": True}, "dim"),
    ({"mu": "lots"}, "mu"), ({"jamming": 1}, "jamming"), ({"ladder": "1e3"}, "ladder"),
    ({"progress": 5}, "progress"), ({"progress_every": -1.0}, "progress_every"), ({"relaxation": 1}, "relaxation"),
    ({"youngs_modulus": 1e9, "shear_modulus": 1e9}, "shear_modulus"),
])
def test_bad_pack_types_name_the_parameter(kwargs, parameter):
    with pytest.raises(granjam.InputError, match=f"^{parameter}: "):
        granjam.pack(**{**PACK3D, **kwargs})


def test_unknown_pack_keyword_is_a_type_error():
    with pytest.raises(TypeError, match="phi_final"):
        granjam.pack(phi_final=0.6)


def test_pack_accepts_infinite_friction_spelled_either_way():
    with pytest.raises(granjam.InputError, match="^n: "):  # validated past mu, stopped at n
        granjam.pack(mu="inf", n=1)
    with pytest.raises(granjam.InputError, match="^n: "):
        granjam.pack(mu=float("inf"), n=1)


# ---- Packing.from_arrays --------------------------------------------------------------------

def arrays_of(p):
    return dict(pairs=p.pairs, normal_force=p.normal_force, tangential_force=p.tangential_force, sliding=p.sliding,
                velocity=p.velocity, angular_velocity=p.angular_velocity, mass=p.mass, id=p.id,
                metadata=p.metadata)


@pytest.mark.parametrize("which", ["packing3d", "packing2d"])
def test_from_arrays_rebuilds_the_packing(which, request, tmp_path):
    p = granjam.Packing.load(str(request.getfixturevalue(which)))
    q = granjam.Packing.from_arrays(p.box, p.position, p.radius, **arrays_of(p))
    assert q.checksum() == p.stored_checksum
    assert q.info() == p.info()
    q.save(str(tmp_path / "q.h5"))
    assert granjam.Packing.load(str(tmp_path / "q.h5")).stored_checksum == p.stored_checksum
    # Plain lists and defaults: no velocities, masses from the density, ids 0..N-1.
    r = granjam.Packing.from_arrays(p.box.tolist(), p.position.tolist(), p.radius, pairs=p.pairs.astype(np.int64),
                                    normal_force=p.normal_force, tangential_force=p.tangential_force,
                                    metadata={"mu": 0.3}, density=p.metadata["density"])
    np.testing.assert_allclose(r.mass, p.mass, rtol=1e-15)
    assert not r.velocity.any() and np.array_equal(r.id, np.arange(p.n))
    assert math.isclose(r.info()["z"], p.info()["z"], rel_tol=1e-15)


def test_from_arrays_without_contacts():
    q = granjam.Packing.from_arrays([1.0, 1.0], [[0.2, 0.2], [0.7, 0.7]], [0.1, 0.1])
    assert q.dim == 2 and q.pairs.shape == (0, 2) and q.tangential_force.shape == (0, 2)


def test_bad_arrays_name_the_argument(packing3d):
    p = granjam.Packing.load(str(packing3d))
    good = dict(box=p.box, position=p.position, radius=p.radius, **arrays_of(p))
    bad_pairs = p.pairs.copy()
    bad_pairs[0] = bad_pairs[0][::-1]
    negative = p.normal_force.copy()
    negative[3] = -1.0
    cases = [
        ({"box": [1.0, 1.0, 1.0, 1.0]}, "box"), ({"box": [1.0, -1.0, 1.0]}, "box"),
        ({"position": p.position[:, :2]}, "position"), ({"position": np.full((p.n, 3), np.nan)}, "position"),
        ({"radius": -p.radius}, "radius"), ({"radius": p.radius[:-1]}, "radius"), ({"radius": "big"}, "radius"),
        ({"mass": np.zeros(p.n)}, "mass"), ({"velocity": p.velocity[:, :1]}, "velocity"),
        ({"angular_velocity": np.zeros(p.n)}, "angular_velocity"), ({"id": p.id[::-1].copy()}, "id"),
        ({"pairs": bad_pairs}, "pairs"), ({"pairs": p.pairs[::-1].copy()}, "pairs"),
        ({"pairs": p.pairs.astype(float)}, "pairs"), ({"pairs": p.pairs + p.n}, "pairs"),
        ({"normal_force": negative}, "normal_force"), ({"normal_force": None}, "normal_force"),
        ({"tangential_force": p.tangential_force[:-1]}, "tangential_force"),
        ({"sliding": np.full(len(p.pairs), 2)}, "sliding"),
        ({"metadata": {"mu": [0.3]}}, "metadata"), ({"metadata": {"dim": 3}}, "metadata"),
        ({"metadata": "mu=0.3"}, "metadata"),
    ]
    for change, parameter in cases:
        with pytest.raises(granjam.InputError, match=f"^{parameter}: ") as e:
            granjam.Packing.from_arrays(**{**good, **change})
        assert e.value.parameter == parameter, change
    with pytest.raises(granjam.InputError, match="^normal_force: "):
        granjam.Packing.from_arrays(p.box, p.position, p.radius, normal_force=p.normal_force)
    with pytest.raises(TypeError):
        granjam.Packing.from_arrays(p.box, p.position, p.radius, forces=p.normal_force)


# ---- granjam.analysis -----------------------------------------------------------------------

@pytest.mark.parametrize("which", ["packing3d", "packing2d"])
def test_network_analysis_matches_info(which, request):
    path = request.getfixturevalue(which)
    p = granjam.Packing.load(str(path))
    cli = cli_json("info", str(path))
    r = granjam.analysis.rattlers(p)
    assert r["rattler"].dtype == bool and r["rattler"].shape == (p.n,)
    assert r["in_backbone"].shape == (len(p.pairs),) and r["contacts"].shape == (p.n,)
    assert r["rattlers"] == cli["rattlers"] == int(r["rattler"].sum())
    assert close(r["z"], cli["z"]) and close(r["z_all"], cli["z_all"])
    assert close(granjam.analysis.z(p), cli["z"]) and close(granjam.analysis.kappa(p), cli["kappa"])
    # z from the masks by hand: twice the backbone contacts over the non-rattlers.
    assert close(2 * r["in_backbone"].sum() / (p.n - r["rattler"].sum()), cli["z"])
    assert np.all(r["contacts"][r["rattler"]] == 0)
    fn, ft = granjam.analysis.backbone_forces(p)
    assert len(fn) == r["backbone_contacts"] and close(fn.mean() / ft.mean(), cli["kappa"], rel=1e-12)
    r3 = granjam.analysis.rattlers(p, rattler_min_contacts=3)
    cli3 = cli_json("info", str(path), "--rattler-min-contacts", "3")
    assert close(r3["z"], cli3["z"]) and r3["rattlers"] == cli3["rattlers"]


def read_csv(path):
    return np.genfromtxt(path, delimiter=",", names=True)


@pytest.mark.parametrize("which", ["packing3d", "packing2d"])
def test_force_statistics_match_analyze(which, request, tmp_path):
    path = request.getfixturevalue(which)
    out = tmp_path / "analysis"
    cli = cli_json("analyze", str(path), "--out", str(out), "--bootstrap", "20", "--seed", "3")["groups"][0]
    st = granjam.analysis.force_statistics(granjam.Packing.load(str(path)), bootstrap=20, seed=3)
    assert st["error_method"] == cli["error_method"] and st["contacts"] == cli["contacts"]

    def same(py, js):
        if isinstance(js, dict):
            assert py.keys() == js.keys()
            for k in js:
                same(py[k], js[k])
        elif isinstance(js, list):
            for a, b in zip(py, js):
                same(a, b)
        elif js is None:
            assert math.isnan(py)
        else:
            assert close(py, float(js)), (py, js)

    same(st["fits"], cli["fits"])
    table = read_csv(out / cli["directory"] / "force_ratio.csv")
    h = st["ratio"]
    np.testing.assert_array_equal(h["count"], table["count"])
    np.testing.assert_allclose(h["lo"], table["u_lo"], rtol=1e-15)
    np.testing.assert_allclose(h["density"], table["density"], rtol=1e-12)
    joint = read_csv(out / cli["directory"] / "joint_force.csv")
    np.testing.assert_array_equal(st["joint"]["count"].ravel(), joint["count"])
    np.testing.assert_allclose(st["joint"]["density"].ravel(), joint["density"], rtol=1e-12)
    np.testing.assert_array_equal(granjam.analysis.force_ratio_histogram(granjam.Packing.load(str(path)))["count"],
                                  table["count"])
    for name in ["normal_force", "tangential_force"]:
        t = read_csv(out / cli["directory"] / f"{name}.csv")
        np.testing.assert_array_equal(st[name.split("_")[0]]["count"], t["count"])


def test_force_statistics_of_several_packings_is_a_jackknife(packing3d, tmp_path):
    p = granjam.Packing.load(str(packing3d))
    st = granjam.analysis.force_statistics([p, p])
    assert st["packings"] == 2 and st["error_method"].startswith("jackknife")


def test_histogram_on_arrays():
    edges = granjam.analysis.logarithmic_bins(1e-2, 1e2, 5)
    assert len(edges) == 21 and math.isclose(edges[0], 1e-2) and math.isclose(edges[-1], 1e2)
    x = np.array([0.5, 1.5, 1.6, 7.0, 200.0])
    h = granjam.analysis.histogram(x, edges, logarithmic=True)
    assert h["count"].sum() == 4 and h["total"] == 5
    np.testing.assert_allclose(h["density"], h["count"] / (5 * (h["hi"] - h["lo"])))


def test_bad_analysis_arguments_name_the_parameter(packing3d, packing2d):
    p = granjam.Packing.load(str(packing3d))
    q = granjam.Packing.load(str(packing2d))
    a = granjam.analysis
    for call, parameter in [
        (lambda: a.rattlers(p, force_threshold=-1.0), "force_threshold"),
        (lambda: a.rattlers(p, rattler_min_contacts=0), "rattler_min_contacts"),
        (lambda: a.kappa(p, mu=-1.0), "mu"),
        (lambda: a.z("p.h5"), "packing"),
        (lambda: a.force_statistics([]), "packings"),
        (lambda: a.force_statistics([p, q]), "packings"),
        (lambda: a.force_statistics([p, granjam.Packing.from_arrays(p.box, p.position, p.radius, pairs=p.pairs,
                                                                     normal_force=p.normal_force,
                                                                     metadata={"mu": 0.5})]), "packings"),
        (lambda: a.force_statistics(p, sliding_tolerance=[1.0]), "sliding_tolerance"),
        (lambda: a.force_statistics(p, bootstrap=-1), "bootstrap"),
        (lambda: a.force_statistics(p, angle_bins=0), "angle_bins"),
        (lambda: a.force_statistics(p, ratio_bins=1000), "ratio_bins"),
        (lambda: a.histogram([1.0], [1.0]), "edges"),
        (lambda: a.histogram([1.0], [0.0, 1.0], logarithmic=True), "edges"),
        (lambda: a.z(granjam.Packing.from_arrays(p.box, p.position, p.radius)), "mu"),
    ]:
        with pytest.raises(granjam.InputError, match=f"^{parameter}: "):
            call()
