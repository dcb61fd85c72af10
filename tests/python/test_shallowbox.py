"""The Python module against the command line: the same scene gives the same numbers.

Run by ctest (python.module): SHALLOWBOX_CLI is the shallowbox executable of the same build,
SHALLOWBOX_MODELS the bundled scenes, PYTHONPATH the build's python/ directory.
"""

import csv
import json
import math
import os
import subprocess
import threading
import time

import numpy as np
import pytest

import shallowbox as sb

CLI = os.environ["SHALLOWBOX_CLI"]
MODELS = os.environ["SHALLOWBOX_MODELS"]
S2 = os.path.join(MODELS, "S2_A0.062.toml")


def cli(*args, check=True):
    r = subprocess.run([CLI, *args], capture_output=True, text=True)
    if check:
        assert r.returncode == 0, r.stderr
    return r


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


# ---- scenes ----------------------------------------------------------------------------------
def test_a_scene_resolves_as_check_prints_it():
    for name in ("S1.toml", "S2_A0.062.toml", "validation/hard_sphere_gas.toml"):
        path = os.path.join(MODELS, name)
        assert sb.Scene.load(path).to_toml() == cli("check", path).stdout


def test_overrides_are_validated_with_the_loaders_message():
    with pytest.raises(sb.SceneError) as e:
        sb.Scene.load(S2, set={"species.heavy.dynamic_friction": 0.5})
    r = cli("check", S2, "--set", "species.heavy.dynamic_friction=0.5", check=False)
    assert r.returncode == 2
    assert str(e.value) == r.stderr.strip().removeprefix("shallowbox: ")
    assert e.value.messages == [str(e.value)]
    # The loader's error is the module's InputError, a ValueError.
    assert isinstance(e.value, sb.InputError) and isinstance(e.value, ValueError)


def test_with_sets_keys_on_a_copy_checked_like_set():
    s = sb.Scene.load(S2)
    t = s.with_({"drive.amplitude": 0.058}, box__height=1.76)
    assert t.numbers()["drive.amplitude"] == 0.058 and t.numbers()["box.height"] == 1.76
    assert s.numbers()["drive.amplitude"] == 0.062  # the original is unchanged
    assert t == sb.Scene.load(S2, set={"drive.amplitude": 0.058, "box.height": 1.76})
    assert s.with_({"box.bottom": "flat"}).settings()["box.bottom"] == "flat"
    with pytest.raises(sb.SceneError, match="expected 1 < box.height < 2"):
        s.with_(box__height=2.5)
    with pytest.raises(TypeError):
        s.with_({"box.height": [1.5]})


def test_species_are_reported_with_their_roles():
    roles = {sp["name"]: sp["role"] for sp in sb.Scene.load(S2).species}
    assert roles == {"light": "light", "heavy": "heavy"}


# ---- maps ------------------------------------------------------------------------------------
def test_fixed_points_are_the_commands():
    want = json.loads(cli("fixed-point", S2, "--species", "heavy", "--json").stdout)["fixed_points"]
    got = sb.fixed_points(sb.Scene.load(S2), species="heavy")
    assert len(got) == len(want) >= 1
    for o, w in zip(got, want):
        assert o.sequence == w["sequence"] and o.period == w["period"]
        for field in ("bottom_impact_phase", "bottom_impact_velocity", "vertical_energy"):
            assert getattr(o, field) == w[field], field
        assert np.array_equal(o.multipliers, [complex(*z) for z in w["multipliers"]])
        assert np.array_equal(o.transverse_multipliers, [complex(*z) for z in w["transverse_multipliers"]])
        assert o.multipliers.dtype == np.complex128
        assert o.stable == w["stable"] and o.classification == w["classification"]
        assert o.stick_radius == w["stick_radius"]
        assert [i["plate"] for i in o.impacts] == [i["plate"] for i in w["impacts"]]


def test_a_branch_is_the_commands(tmp_path):
    out = tmp_path / "branch.csv"
    cli("continue", S2, "--species", "heavy", "--param", "box.height", "--from", "1.78", "--to", "1.6", "--out", str(out))
    rows = read_csv(out)
    branches = sb.continue_branch(sb.Scene.load(S2), "box.height", 1.78, 1.6, species="heavy")
    assert sum(len(b["param"]) for b in branches) == len(rows)
    k = 0
    for i, b in enumerate(branches):
        for j in range(len(b["param"])):
            r = rows[k]
            k += 1
            assert int(r["branch"]) == i and r["sequence"] == b["sequence"]
            # The CSV has 12 significant digits.
            assert math.isclose(float(r["box.height"]), b["param"][j], rel_tol=1e-11)
            assert math.isclose(float(r["vertical_energy[m_L*(sigma*omega)^2]"]), b["vertical_energy"][j], rel_tol=1e-11)
            assert bool(int(r["stable"])) == b["stable"][j]
    assert branches[0]["stop_reason"]


def test_special_points_are_labelled_in_the_order_met():
    branches = sb.continue_branch(sb.Scene.load(S2), "drive.amplitude", 0.062, 0.004, sequences=["bt"])
    labels = [p["label"] for b in branches for p in b["special_points"]]
    assert labels, "the amplitude branch meets special points"
    for t in {p["type"] for b in branches for p in b["special_points"]}:
        mine = [x for x in labels if x.startswith(t) and x[len(t):].isdigit()]
        assert mine == [f"{t}{k}" for k in range(1, len(mine) + 1)]


def test_a_branch_is_steered_by_the_scenes_maps_section():
    s = sb.Scene.load(S2, set={"maps.max_points": 7})
    branches = sb.continue_branch(s, "box.height", 1.78, 1.2)
    assert all(len(b["param"]) == 7 and b["stop_reason"] == "max_points reached" for b in branches)


def test_a_branch_direction_is_the_commands(tmp_path):
    out = tmp_path / "both.csv"
    cli("continue", S2, "--species", "heavy", "--param", "box.height=1.78:1.6", "--direction", "both", "--out", str(out))
    rows = read_csv(out)
    branches = sb.continue_branch(sb.Scene.load(S2), "box.height", 1.78, 1.6, direction="both")
    # Up from 1.78 leaves the window at once: only the downward branches are kept, as in the CLI.
    assert branches and sum(len(b["param"]) for b in branches) == len(rows)
    assert all(1.6 - 1e-12 <= float(r["box.height"]) <= 1.78 + 1e-12 for r in rows)
    with pytest.raises(sb.InputError, match="direction = sideways: expected one of toward, up, down, both"):
        sb.continue_branch(sb.Scene.load(S2), "box.height", 1.6, 1.78, direction="sideways")


def test_a_scan_is_the_commands(tmp_path):
    out = tmp_path / "scan.csv"
    cli("scan", S2, "--species", "heavy", "--param", "drive.amplitude=0.03:0.09:7", "--param",
        "species.heavy.restitution=0.8:0.95:4", "--out", str(out))
    rows = read_csv(out)
    g = sb.scan(sb.Scene.load(S2), "drive.amplitude", 0.03, 0.09, 7, axis2=("species.heavy.restitution", 0.8, 0.95, 4))
    assert g["vertical_energy"].shape == (7, 4)
    for n, r in enumerate(rows):
        i, j = divmod(n, 4)
        assert r["status"] == g["status"][i, j] and int(r["period[T]"]) == g["period"][i, j]
        assert r["sequence"] == g["sequence"][i, j]
        assert math.isclose(float(r["vertical_energy[m_L*(sigma*omega)^2]"]), g["vertical_energy"][i, j], rel_tol=1e-11)
    with pytest.raises(sb.InputError, match="dynamic_friction"):  # what check refuses, a scan refuses
        sb.scan(sb.Scene.load(S2), "species.heavy.dynamic_friction", 0.2, 0.5, 2)


def test_a_scan_releases_the_gil():
    s = sb.Scene.load(S2)
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    start = time.perf_counter()
    sb.scan(s, "drive.amplitude", 0.01, 0.2, 400, transient=400)
    elapsed = time.perf_counter() - start
    done.set()
    t.join()
    during = [x for x in ticks if start <= x <= start + elapsed]
    assert elapsed > 0.05
    # A thread holding the GIL would have let the other run at most once or twice.
    assert len(during) > 10, (elapsed, len(during))


# ---- lattice and analysis --------------------------------------------------------------------
def test_the_lattice_and_its_regularity_are_the_commands(tmp_path):
    out = tmp_path / "lattice"
    cli("lattice", S2, "--periods", "20000", "--out", str(out))
    run = sb.open_run(out)
    s = sb.Scene.load(S2)
    mine = sb.run_lattice(s, periods=20000)
    assert set(mine.keys()) == set(run.keys())
    for k in mine.keys():
        assert np.array_equal(mine[k], run[k]), k
        assert mine.units[k] == run.units[k]
    assert mine.units["E_Hh"] == "m_L (sigma omega)^2"
    g = sb.regularity(mine["E_Hh"], s, 100)
    assert g["bursts"] == run.summary["bursts"] >= 3
    assert g["mean_period"] == run.summary["mean_period"] and g["cv"] == run.summary["cv"]
    assert run.scene == s.with_({"lattice.periods": 20000})
    # Without a scene, [analysis]'s defaults: bursts above 5x the series' median.
    x = np.full(3000, 1.0)
    for start in range(100, 3000, 300):
        x[start:start + 20] = 10.0
    plain = sb.regularity(x, surrogates=0)
    assert plain["bursts"] == 10 and plain["mean_period"] == 300.0 and plain["cv"] == 0.0
    assert sb.regularity(np.ones(3000), surrogates=0)["mean_period"] is None


def test_the_cluster_probe_is_the_commands():
    s = sb.Scene.load(S2)
    js = json.loads(cli("probe", S2, "--trapped", "20", "--trials", "6", "--periods", "200", "--follow", "50", "--json",
                        "--quiet").stdout)
    mine = sb.probe_cluster(s, trapped=20, trials=6, periods=200, follow=50)
    for k in ("bursts", "burst_share", "burst_share_error", "median_onset", "hazard", "hazard_error", "fixed_point_energy",
              "cluster_radius", "seed", "burst_level", "heavy", "trapped_light", "follow", "mean_expansion", "expansion_sd",
              "mean_area_fraction_after"):
        assert mine[k] == js[k], k
    onsets = [t["burst_period"] if t["burst_period"] is not None else -1 for t in js["per_trial"]]
    assert mine["burst_period"].tolist() == onsets
    assert [None if math.isnan(x) else x for x in mine["expansion"].tolist()] == [t["expansion"] for t in js["per_trial"]]
    assert [None if math.isnan(x) else x for x in mine["area_fraction_after"].tolist()] == \
        [t["area_fraction_after"] for t in js["per_trial"]]
    assert mine["units"]["hazard"] == js["units"]["hazard"]
    with pytest.raises(sb.InputError, match="trials = 0: expected 1"):
        sb.probe_cluster(s, trials=0)


def test_bursts_and_intervals_on_any_array():
    x = np.full(1000, 1.0)
    for start in (100, 400, 700):
        x[start:start + 20] = 10.0
    b = sb.bursts(x, threshold=5, hysteresis=2)
    assert b["baseline"] == 1.0
    assert list(b["start"]) == [100, 400, 700] and list(b["end"]) == [120, 420, 720]
    s = sb.interval_statistics(b["peak"].astype(float))
    assert s["events"] == 3 and s["mean"] == 300.0 and s["cv"] == 0.0
    with pytest.raises(sb.InputError, match="finite"):
        sb.bursts([1.0, float("nan"), 1.0])
    with pytest.raises(sb.InputError, match="1-D"):
        sb.bursts(np.ones((3, 3)))


def test_welch_finds_a_sine():
    n = np.arange(8192)
    f, p = sb.welch(np.sin(2 * np.pi * n / 64.0), segment=1024)
    assert f[np.argmax(p)] == pytest.approx(1 / 64.0, abs=f[1])


def test_a_run_directory_that_is_not_one_is_named(tmp_path):
    with pytest.raises(sb.InputError, match="no such run directory"):
        sb.open_run(tmp_path / "none")
    with pytest.raises(sb.InputError, match="no observables.h5"):
        sb.open_run(tmp_path)


def test_the_version_is_the_commands():
    assert sb.__version__ == cli("--version").stdout.split()[-1]


# ---- the simulator ---------------------------------------------------------------------------
def test_a_simulation_is_the_commands_and_ctrl_c_stops_it_cleanly(tmp_path):
    import signal

    cli("simulate", S2, "--periods", "300", "--set", "simulation.checkpoint_every=100", "--out", str(tmp_path / "cli"))
    want = sb.open_run(tmp_path / "cli")
    s = sb.Scene.load(S2, set={"simulation.checkpoint_every": 100})
    seen = []
    run = sb.simulate(s, tmp_path / "py", periods=300, progress=lambda *a: seen.append(a), progress_every=0.0)
    assert len(run) == 300 and seen[-1][:2] == (300, 300)
    for k in want.keys():
        assert np.array_equal(run[k], want[k]), k
    assert open(tmp_path / "py" / "checkpoint.bin", "rb").read() == open(tmp_path / "cli" / "checkpoint.bin", "rb").read()

    # An exception in the progress callback stops the run at the end of the next period, with a
    # checkpoint there; resume() continues it, bit for bit.
    def stop_at_150(done, total, rate):
        if done >= 150:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        sb.simulate(s, tmp_path / "stopped", periods=300, progress=stop_at_150, progress_every=0.0)
    stopped = sb.open_run(tmp_path / "stopped")
    assert stopped.summary["interrupted_at_period"] == stopped.summary["periods"] == len(stopped) == 151
    again = sb.resume(tmp_path / "stopped", periods=300)
    for k in want.keys():
        assert np.array_equal(again[k], want[k]), k

    # Ctrl-C (SIGINT) stops it the same way, then raises KeyboardInterrupt.
    timer = threading.Timer(0.2, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        sb.simulate(s, tmp_path / "ctrl_c", periods=10**6)
    timer.join()
    summary = sb.open_run(tmp_path / "ctrl_c").summary
    assert 0 < summary["interrupted_at_period"] == summary["periods"] < 10**6
    with pytest.raises(sb.InputError, match="cannot lift a grain"):
        sb.simulate(s.with_({"drive.amplitude": 0.001}), tmp_path / "slow", periods=10)


def test_a_simulation_from_a_snapshot_is_the_commands(tmp_path):
    cli("simulate", S2, "--periods", "20", "--set", "simulation.snapshot_every=10", "--out", str(tmp_path / "parent"))
    snap = tmp_path / "parent" / "snapshots" / "snapshot_00000010.h5"
    cli("simulate", S2, "--initial", str(snap), "--periods", "15", "--out", str(tmp_path / "cli"))
    run = sb.simulate(sb.Scene.load(S2), tmp_path / "py", periods=15, initial=snap)
    want = sb.open_run(tmp_path / "cli")
    for k in want.keys():
        assert np.array_equal(run[k], want[k]), k
    assert open(tmp_path / "py" / "initial_state.h5", "rb").read() == open(snap, "rb").read()
    with pytest.raises(sb.InputError, match="snapshot_00000010.h5: 291 grains of species \"light\""):
        sb.simulate(sb.Scene.load(S2, set={"species.light.count": 290}), tmp_path / "bad", periods=5, initial=snap)
    assert not (tmp_path / "bad").exists()


def test_a_csv_of_the_toolkit_reads_by_column_name(tmp_path):
    out = tmp_path / "scan.csv"
    cli("scan", S2, "--species", "heavy", "--param", "drive.amplitude=0.03:0.09:3", "--out", str(out))
    t = sb.read_csv(out)
    assert list(t.keys())[:2] == ["drive.amplitude", "status"]
    assert t.units["vertical_energy"] == "m_L*(sigma*omega)^2" and t.units["status"] == ""
    g = sb.scan(sb.Scene.load(S2), "drive.amplitude", 0.03, 0.09, 3)
    assert list(t["status"]) == list(g["status"][:, 0])
    assert np.allclose(t["vertical_energy"], g["vertical_energy"][:, 0], rtol=1e-11, atol=0)


def test_bursts_intervals_and_spectrum_are_analyzes(tmp_path):
    out = tmp_path / "lattice"
    cli("lattice", S2, "--periods", "20000", "--out", str(out))
    a = json.loads(cli("analyze", str(out), "--skip", "0", "--json").stdout)
    run = sb.open_run(out)
    # The bundled scene measures bursts against the heavy fixed point's vertical energy.
    assert a["burst_reference"] == "fixed_point"
    e_fp = [o.vertical_energy for o in sb.fixed_points(run.scene) if o.stable and o.sequence == "bt"][0]
    assert e_fp == a["fixed_point_energy"]
    b = sb.bursts(run["E_Hh"], threshold=a["burst_threshold"], hysteresis=a["burst_hysteresis"],
                  min_gap=a["burst_min_gap"], baseline=e_fp)
    assert [(x["start"], x["peak"], x["end"]) for x in a["burst_list"]] == list(zip(b["start"], b["peak"], b["end"]))
    s = sb.interval_statistics(b["peak"].astype(float))
    assert s["events"] == a["bursts"] and s["mean"] == a["mean_period"] and s["cv"] == a["cv"] and s["lv"] == a["lv"]
    f, p = sb.welch(run["E_Hh"], segment=a["psd_segment"])
    spectrum = sb.read_csv(out / "spectrum.csv")  # 6 significant digits
    assert np.allclose(spectrum["frequency"], f, rtol=1e-5, atol=0) and np.allclose(spectrum["power"], p, rtol=1e-5, atol=0)
