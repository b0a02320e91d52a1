"""Hostile input to the tether tools (issues 14, 15): an out-of-reach geometry, non-physical
cable numbers and absurd CLI numbers are refused with exit 2 and a message naming the option or
field, the value and the bound; nothing that is not an equilibrium is printed.
(needs the workspace built; HROV_TETHER_BIN may point at devel/lib/hrov_tether)."""
import json
import os
import subprocess

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
BIN = os.environ.get("HROV_TETHER_BIN", os.path.normpath(os.path.join(HERE, "..", "..", "..", "devel", "lib",
                                                                       "hrov_tether")))


def run(tool, *args):
    exe = os.path.join(BIN, tool)
    if not os.access(exe, os.X_OK):
        pytest.fail("%s not built (expected at %s)" % (tool, exe))
    return subprocess.run([exe, *args], capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("vehicle", ["500,0,10", "150,0,10", "0,-110.5,0"])
def test_out_of_reach_geometry_is_an_error(vehicle):
    # Before: `--vehicle 500,0,10` exited 0 with |F| = 8040 N (issue 14: 122716 N), 150 m 1007 N.
    r = run("tether_static", "--anchor", "0,0,0", "--vehicle", vehicle)
    assert r.returncode == 2, r.stdout + r.stderr
    assert "beyond the reach of the cable" in r.stderr and "110 m" in r.stderr, r.stderr
    assert "force on vehicle" not in r.stdout, r.stdout


@pytest.mark.parametrize("args,needle", [
    (["--vehicle", "nan,0,10"], "--vehicle[0]"),
    (["--vehicle", "1e308,0,10"], "--vehicle[0] = 1e308 is outside [-25000, 25000] m"),
    (["--vehicle", "50,0,10", "--length", "0"], "--length = 0 is outside [0.1, 20000] m"),
    (["--vehicle", "50,0,10", "--length", "-5"], "--length = -5 is outside"),
    (["--vehicle", "50,0,10", "--elements", "1e20"], "--elements = 1e20 is outside [1, 1000]"),
    (["--vehicle", "50,0,10", "--current", "0,1e9,0"], "--current[1] = 1e9 is outside [-10, 10] m/s"),
    (["--vehicle", "50,0,10", "--settle", "1e9"], "--settle = 1e9 is outside [0, 3600] s"),
    (["--vehicle", "50,0,10", "--yaw", "inf"], "--yaw"),
    (["--vehicle", "50,0,10", "--ends", "welded"], "--ends must be pinned or clamped"),
])
def test_tether_static_refuses_bad_numbers(args, needle):
    r = run("tether_static", "--anchor", "0,0,0", *args)
    assert r.returncode == 2, r.stdout + r.stderr
    assert needle in r.stderr, r.stderr


@pytest.mark.parametrize("args,needle", [
    (["--elements", "1e20"], "--elements = 1e20 is outside [1, 1000]"),
    (["--seconds", "1e9"], "--seconds = 1e9 is outside [0.02, 3600] s"),
    (["--repetitions", "2.5"], "--repetitions must be an integer"),
    (["--dt", "nan"], "--dt"),
    (["--pull", "150,0,0", "--to", "160,0,0"], "beyond the reach of the cable"),
    (["--pull", "50,0,0"], "--pull and --to go together"),
])
def test_tether_bench_refuses_bad_numbers(args, needle):
    r = run("tether_bench", *args)
    assert r.returncode == 2, r.stdout + r.stderr
    assert needle in r.stderr, r.stderr


def test_a_good_geometry_still_solves():
    r = run("tether_static", "--anchor", "0,0,0", "--vehicle", "102.028,0,6", "--current", "0,0,0", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout.strip().splitlines()[-1])
    assert abs(out["vehicle_tension_N"] - 40.17) < 0.4  # MoorDyn 2.7.2: 40.17 N (issue 15)


def test_json_has_the_shape_from_anchor_to_attachment():
    """shape_ned_m (10 points per element) runs from the ship end to the attachment point and is
    as long as the cable (slack, still water: the stretch is below 1e-3)."""
    r = run("tether_static", "--anchor", "0,0,0", "--vehicle", "40,0,20", "--current", "0,0,0", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout.strip().splitlines()[-1])
    shape = out["shape_ned_m"]
    assert len(shape) == 10 * out["elements"] + 1
    dist = lambda a, b: sum((x - y) ** 2 for x, y in zip(a, b)) ** 0.5
    assert dist(shape[0], [0, 0, 0]) < 1e-9
    assert dist(shape[-1], out["attachment_ned_m"]) < 1e-5
    arc = sum(dist(a, b) for a, b in zip(shape[:-1], shape[1:]))
    assert 99.5 < arc < 100.1, arc  # chords of a curve: slightly under the stretched length
    assert max(p[2] for p in shape) == pytest.approx(out["lowest_z_m"], abs=0.05)


def test_slack_cable_downstream_converges_with_the_mesh():
    """Issue 15, the slack cable downstream of the ship in the 0.2 m/s current (chord / length
    0.8): refined equal meshes agree (24 vs 36 elements: 0.7926 / 0.7919 N when measured, i.e. the
    equilibrium is mesh-converged there), unlike chord / length 0.5 where the cable folds back on
    itself and |F| still falls like 1 / N (README "Downstream of the ship")."""
    tensions = []
    for n in ("24", "36"):
        r = run("tether_static", "--anchor", "0,0,0", "--vehicle", "0,74.388,30", "--current", "0,0.2,0",
                "--elements", n, "--grading", "1", "--sag", "1", "--json")
        assert r.returncode == 0, r.stderr
        tensions.append(json.loads(r.stdout.strip().splitlines()[-1])["vehicle_tension_N"])
    assert tensions[1] == pytest.approx(tensions[0], rel=5e-3), tensions
    assert 0.7 < tensions[1] < 0.9, tensions
