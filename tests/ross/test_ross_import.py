"""`rotordyn import-ross` / `export-ross` against ROSS itself.

Each ROSS rotor is built in ROSS, saved with `Rotor.save`, converted with the
`rotordyn` binary, and the two programs' linear analyses are compared:

- natural frequencies (oscillatory modes, damping ratio < 0.9): `rotordyn modal MODEL --speed RPM --json` against
  `Rotor.load(file).run_modal(speed, sparse=False)` (ROSS's dense
  eigensolver, all modes). ROSS 2.x has six DOFs per node; its axial (z) and
  torsional (theta) modes do not couple to the lateral ones and are left
  out by their eigenvector (lateral share < 0.99). Modes are matched by the
  nearest eigenvalue (not by index: the damped paper rotor reorders them)
  and, where a mode is not degenerate, by shape (MAC).
- unbalance response: `rotordyn unbalance MODEL --speeds ... --out DIR`
  (`unbalance.csv`) against `run_unbalance_response`, complex amplitudes of
  x and y at every node.

Tolerance 1e-6 relative where the physics is the same (the element
matrices are the same formulas, so the results agree to the eigensolvers'
rounding, ~1e-12). Where they differ by design it is said at the test:
ROSS's smoothing spline through a bearing table, compared at a table speed
with ROSS's own smoothing residual added to the tolerance.

The reference is `Rotor.load(saved file)`: what the file means to ROSS.
"""

import csv
import json
import math
import os
import subprocess
import warnings
from pathlib import Path

import numpy as np
import pytest

warnings.filterwarnings("ignore")
import ross as rs  # noqa: E402

BIN = os.environ.get("ROTORDYN_BIN", "target/release/rotordyn")
REL = 1e-6  # the tolerance: same physics, rounding-level agreement expected
LATERAL = [0, 1, 3, 4]
OVERDAMPED_ZETA = 0.9  # rotordyn_linear::modal::OVERDAMPED_ZETA  # ROSS per-node DOFs [x, y, z, alpha, beta, theta]


def rotordyn(*args, check=True):
    p = subprocess.run([BIN, *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"rotordyn {' '.join(map(str, args))} failed ({p.returncode}):\n{p.stderr}")
    return p


def rpm(w):
    return repr(float(w) * 60.0 / (2.0 * math.pi))


# ---------------------------------------------------------------- rotors


def steel_paper():
    return rs.Material(name="steel", rho=7810.0, E=2.11e11, G_s=2.11e11 / 2.6)


def paper_rotor(c=2e3, **flags):
    """The seed paper's rotor in ROSS (shared/reference/README.md): 4
    Timoshenko elements of 160 mm, d = 10 mm; disks from geometry at nodes
    1, 3; isotropic bearings k = 2e5, c at nodes 0, 2, 4 to ground."""
    steel = steel_paper()
    shaft = [rs.ShaftElement(n=i, L=0.16, idl=0.0, odl=0.010, material=steel, **flags) for i in range(4)]
    disks = [rs.DiskElement.from_geometry(n=n, material=steel, width=0.015, i_d=0.010, o_d=0.080) for n in (1, 3)]
    bearings = [rs.BearingElement(n=n, kxx=2e5, cxx=c) for n in (0, 2, 4)]
    return rs.Rotor(shaft, disks, bearings)


def tabulated_rotor():
    """rotor_example with speed-dependent, cross-coupled bearings (a 2-point
    table: ROSS interpolates linearly; a 3-point table: a parabola)."""
    base = rs.rotor_example()
    f2 = [100.0, 600.0]
    f3 = [100.0, 300.0, 600.0]
    b0 = rs.BearingElement(n=0, kxx=[1e6, 2e6], kyy=[8e5, 1.2e6], kxy=[1e4, 5e4], kyx=[-2e4, -6e4],
                           cxx=[300.0, 500.0], cyy=[200.0, 300.0], cxy=[10.0, 30.0], cyx=[-15.0, -40.0], frequency=f2)
    b1 = rs.BearingElement(n=6, kxx=[1e6, 1.5e6, 1.8e6], kyy=[9e5, 1.1e6, 1.4e6], cxx=[250.0, 260.0, 300.0],
                           cyy=[250.0, 270.0, 310.0], frequency=f3)
    return rs.Rotor(base.shaft_elements, base.disk_elements, [b0, b1])


def spline_rotor():
    """rotor_example with a 6-point seal-like table: ROSS fits a cubic
    smoothing spline (UnivariateSpline, s = 6) that need not pass through the
    points; compared at a table speed only."""
    base = rs.rotor_example()
    f = [100.0, 200.0, 300.0, 400.0, 500.0, 600.0]
    kxx = [1.0e6, 1.1e6, 1.25e6, 1.3e6, 1.5e6, 1.55e6]
    cxx = [300.0, 310.0, 330.0, 335.0, 360.0, 370.0]
    kxy = [1e4, 2.2e4, 2.9e4, 4.1e4, 5.2e4, 5.9e4]
    b0 = rs.BearingElement(n=0, kxx=kxx, kyy=kxx, kxy=kxy, kyx=[-k for k in kxy], cxx=cxx, cyy=cxx, frequency=f)
    return rs.Rotor(base.shaft_elements, base.disk_elements, [b0, base.bearing_elements[1]])


ROTORS = {
    "rotor_example": (rs.rotor_example, [0.0, 400.0]),
    "rotor_example_6dof": (rs.rotor_example_6dof, [0.0, 400.0]),
    "paper_damped": (lambda: paper_rotor(2e3), [0.0, 4500 * 2 * math.pi / 60]),
    "paper_undamped": (lambda: paper_rotor(0.0), [0.0, 4500 * 2 * math.pi / 60]),
    "paper_rayleigh": (lambda: paper_rotor(2e3, shear_effects=False), [0.0, 4500 * 2 * math.pi / 60]),
    # (no rotary inertia without shear: ROSS's M is singular and run_modal cannot invert it)
    "paper_hutchinson": (lambda: paper_rotor(2e3, shear_method_calc="hutchinson"), [4500 * 2 * math.pi / 60]),
    # table speeds of both bearings, and an interior speed of the 2-point (linear) table
    # where the 3-point one is at a table point
    "tabulated": (tabulated_rotor, [100.0, 300.0, 600.0]),
}


@pytest.fixture(scope="module")
def converted(tmp_path_factory):
    """name -> (ROSS rotor loaded from its file, rotordyn model path, stderr)."""
    out = {}
    d = tmp_path_factory.mktemp("ross")
    for name, (build, _) in ROTORS.items():
        src = d / f"{name}.toml"
        build().save(src)
        model = d / f"{name}.rotordyn.toml"
        p = rotordyn("import-ross", src, "--out", model)
        out[name] = (rs.Rotor.load(src), model, p.stderr)
    return out


# ---------------------------------------------------------------- modal


def ross_lateral_modes(rotor, w):
    m = rotor.run_modal(speed=w, sparse=False)
    nd = rotor.number_dof
    lat = np.array([i for i in range(rotor.ndof) if i % nd in LATERAL])
    modes = []
    for k, lam in enumerate(m.evalues):
        # oscillatory modes: rotordyn lists roots with zeta >= 0.9 apart as overdamped
        # (as the shared ROSS reference data do); nearly real double roots split by
        # rounding into +-tiny imaginary parts fall there too
        if np.imag(lam) <= 0 or -np.real(lam) / abs(lam) >= OVERDAMPED_ZETA:
            continue
        v = m.evectors[: rotor.ndof, k]
        share = np.sum(np.abs(v[lat]) ** 2) / np.sum(np.abs(v) ** 2)
        if share > 0.99:
            modes.append((lam, v[lat]))
        else:
            assert share < 0.01, f"a mode mixing lateral and axial/torsional DOFs (share {share})"
    return modes


def rotordyn_modes(model, w):
    d = json.loads(rotordyn("modal", model, "--speed", rpm(w), "--json").stdout)
    out = []
    for m in d["modes"]:
        lam = complex(m["eigenvalue"]["re"], m["eigenvalue"]["im"])
        shape = np.array([complex(z["re"], z["im"]) for z in m["dof_shape"]])
        out.append((lam, shape))
    return out


def mac(a, b):
    return abs(np.vdot(a, b)) ** 2 / (np.vdot(a, a).real * np.vdot(b, b).real)


def compare_modes(ross_modes, rd_modes, rel):
    assert len(ross_modes) == len(rd_modes), f"{len(ross_modes)} ROSS lateral modes, {len(rd_modes)} rotordyn modes"
    free = list(range(len(rd_modes)))
    lams = np.array([l for l, _ in ross_modes])
    worst = 0.0
    for lam, shape in sorted(ross_modes, key=lambda m: abs(m[0])):
        j = min(free, key=lambda j: abs(rd_modes[j][0] - lam))
        free.remove(j)
        err = abs(rd_modes[j][0] - lam) / abs(lam)
        worst = max(worst, err)
        assert err <= rel, f"eigenvalue {lam}: rotordyn {rd_modes[j][0]} (relative {err:.2e} > {rel:.1e})"
        others = np.abs(lams - lam)
        gap = np.min(others[others > 0]) / abs(lam) if np.any(others > 0) else 1.0
        if gap > 1e-3:  # not degenerate: the shape is defined, compare it
            assert mac(shape, rd_modes[j][1]) >= 1 - rel, f"mode at {lam}: MAC {mac(shape, rd_modes[j][1])}"
    return worst


@pytest.mark.parametrize("name", [n for n in ROTORS])
def test_natural_frequencies_match_ross(converted, name):
    rotor, model, _ = converted[name]
    for w in ROTORS[name][1]:
        compare_modes(ross_lateral_modes(rotor, w), rotordyn_modes(model, w), REL)


def test_spline_table_matches_ross_at_a_table_speed(tmp_path):
    """Differs by design: ROSS's smoothing spline through 6 points misses
    them by its residual; rotordyn uses the table values. At a table speed
    the eigenvalues then differ by at most that relative residual (a
    relative change e of one coefficient moves an eigenvalue by at most e
    relative: its energy share is at most 1), so the tolerance is
    1e-6 + max residual, measured from ROSS here."""
    src = tmp_path / "spline.toml"
    spline_rotor().save(src)
    model = tmp_path / "spline.rotordyn.toml"
    p = rotordyn("import-ross", src, "--out", model)
    assert "smoothing spline" in p.stderr, p.stderr
    rotor = rs.Rotor.load(src)
    b = rotor.bearing_elements[0]
    w = 300.0
    j = list(b.frequency).index(w)
    resid = max(
        abs(float(getattr(b, f"{c}_interpolated")(w)) - getattr(b, c)[j]) / abs(getattr(b, c)[j])
        for c in ("kxx", "kyy", "kxy", "kyx", "cxx", "cyy")
    )
    compare_modes(ross_lateral_modes(rotor, w), rotordyn_modes(model, w), REL + resid)


# ---------------------------------------------------------------- unbalance


def compare_unbalance(rotor, model_path, tmp_path, node, mag, phase, speeds):
    text = model_path.read_text() + (
        f"\n[[unbalance]]\nnode = {node + 1}\nmagnitude = {mag!r}\nphase_deg = {math.degrees(phase)!r}\n"
    )
    m2 = tmp_path / "with_unbalance.toml"
    m2.write_text(text)
    out = tmp_path / "ub"
    rotordyn("unbalance", m2, "--speeds", ",".join(rpm(w) for w in speeds), "--out", out)
    with open(out / "unbalance.csv") as f:
        rows = list(csv.DictReader(f))
    ref = rotor.run_unbalance_response(node, mag, phase, frequency=np.array(speeds)).forced_resp
    nd = rotor.number_dof
    worst = 0.0
    for n in range(len(rotor.nodes)):
        for d, name in ((0, "x"), (1, "y")):
            z_ross = ref[n * nd + d, :]
            amp = np.array([float(r[f"node{n + 1}.{name} amp [m]"]) for r in rows])
            lag = np.radians([float(r[f"node{n + 1}.{name} lag [deg]"]) for r in rows])
            # rotordyn: x = A cos(wt - lag_x), y = A sin(wt - lag_y); complex X = A e^{-i lag},
            # Y = -i A e^{-i lag}; ROSS: x = Re(X e^{iwt})
            z_rd = amp * np.exp(-1j * lag) * (1 if d == 0 else -1j)
            scale = np.max(np.abs(z_ross))
            err = np.max(np.abs(z_rd - z_ross)) / scale
            worst = max(worst, err)
            assert err <= REL, f"node {n + 1}.{name}: relative error {err:.2e} (scale {scale:.3e} m)"
    return worst


@pytest.mark.parametrize(
    "name,node,mag,phase,speeds",
    [
        ("rotor_example", 3, 1e-3, 0.7, [50.0, 150.0, 300.0, 600.0]),
        ("paper_damped", 1, 156e-6, 0.0, [100.0, 300.0, 471.238898038469, 700.0]),
        ("paper_undamped", 3, 156e-6, 1.0, [100.0, 300.0, 471.238898038469]),
        ("tabulated", 2, 1e-3, 0.3, [100.0, 300.0, 600.0]),
    ],
)
def test_unbalance_response_matches_ross(converted, tmp_path, name, node, mag, phase, speeds):
    rotor, model, _ = converted[name]
    compare_unbalance(rotor, model, tmp_path, node, mag, phase, speeds)


# ---------------------------------------------------------------- warnings and refusals


def test_conversions_warn_only_where_approximate(converted):
    for name, (_, _, stderr) in converted.items():
        if name == "tabulated":
            assert "straight line" in stderr and "parabola" in stderr, stderr
        elif name == "paper_hutchinson":
            assert "Hutchinson" in stderr, stderr
        else:
            assert "warning" not in stderr, f"{name}: {stderr}"


@pytest.mark.parametrize(
    "build,field,why",
    [
        (rs.compressor_example, ".n = 8: cannot convert", "layers"),
        (rs.rotor_example_with_damping, ".alpha = 8.0501: cannot convert", "proportional shaft damping"),
        (rs.rotor_amb_example, ".alpha = 2.5: cannot convert", "proportional shaft damping"),
        (rs.coaxrotor_example, ".n = 11: cannot convert", "second shaft"),
    ],
)
def test_ross_examples_rotordyn_cannot_express_are_refused(tmp_path, build, field, why):
    src = tmp_path / "r.toml"
    build().save(src)
    p = rotordyn("import-ross", src, "--out", tmp_path / "m.toml", check=False)
    assert p.returncode == 2, p.stderr
    assert field in p.stderr and why in p.stderr, p.stderr
    assert not (tmp_path / "m.toml").exists()


# ---------------------------------------------------------------- export


@pytest.mark.parametrize("model", ["paper-ross", "ROTOR_WITH_POINT_MASS"])
def test_exported_rotor_loads_in_ross_with_the_same_modes(tmp_path, model):
    if model == "ROTOR_WITH_POINT_MASS":
        text = rotordyn("preset", "paper-ross").stdout
        text += "\n[[point_masses]]\nz = 0.32\nm = 0.4\n"
        text = text.replace('name = "middle bearing"\nz = 0.32\nk = 2e5\nc = 2e3',
                            'name = "middle bearing"\nz = 0.32\nkxx = 2e5\nkyy = 3e5\nkxy = 1e4\nkyx = -2e4\ncxx = 2e3\ncyy = 1e3')
        assert "kyx = -2e4" in text
        model = tmp_path / "model.toml"
        model.write_text(text)
    out = tmp_path / "exported.toml"
    rotordyn("export-ross", model, "--out", out)
    rotor = rs.Rotor.load(out)
    for w in [0.0, 4500 * 2 * math.pi / 60]:
        compare_modes(ross_lateral_modes(rotor, w), rotordyn_modes(model, w), REL)


def test_export_refuses_pedestals_and_faults(tmp_path):
    p = rotordyn("export-ross", "paper", "--out", tmp_path / "x.toml", check=False)
    assert p.returncode == 2 and "pedestals[0]" in p.stderr and "cannot export to ROSS" in p.stderr, p.stderr
