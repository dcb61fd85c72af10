#!/usr/bin/env python3
"""`shallowbox plot` end to end: every kind it draws, from what the commands write on small
inputs; the figures are real PNG/SVG files whose text (SVG keeps it as text) has the axis labels
with units, the legend and the special points' labels; bad input exits 2 and writes nothing.

    plot_test.py SHALLOWBOX MODELS WORKDIR
"""
import json
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

sb, models, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
s2 = os.path.join(models, "S2_A0.062.toml")
W = lambda name: os.path.join(work, name)  # noqa: E731
failures = []


def run(*args, rc=0):
    p = subprocess.run([sb, *args], capture_output=True, text=True)
    if p.returncode != rc:
        raise SystemExit(f"{' '.join(args)}: exit {p.returncode}, expected {rc}\n{p.stdout}\n{p.stderr}")
    return p


def svg_text(path):
    return " ".join(t.text or "" for t in ET.parse(path).iter() if t.tag.endswith("text"))


def check(cond, what):
    if not cond:
        failures.append(what)


def figure(args, expect_texts, files):
    """Runs plot ARGS --json; every file it lists exists, is what its name says and is listed
    exactly as expected; the SVG carries the texts."""
    out = json.loads(run("plot", *args, "--json").stdout)
    check(sorted(out["written"]) == sorted(files), f"{args}: wrote {out['written']}, expected {files}")
    text = ""
    for f in out["written"]:
        data = open(f, "rb").read()
        if f.endswith(".png"):
            check(data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10000, f"{f}: not a drawn PNG")
        else:
            text += svg_text(f)
    for t in expect_texts:
        check(t in text, f"{args}: no text '{t}' in the SVG (has: {' '.join(text.split())[:300]})")
    return out


# Inputs: a continuation with a fold (and its curve in two parameters), a stability diagram,
# basins, a regularity scan and an analysed lattice run.
run("continue", s2, "--species", "heavy", "--no-gravity", "--set", "drive.waveform=sine", "--param",
    "drive.amplitude=0.062:0.004", "--sequence", "bt", "--curve-param", "species.heavy.restitution", "--curve-from",
    "0.8", "--curve-to", "0.99", "--out", W("branch.csv"))
run("scan", s2, "--species", "heavy", "--param", "drive.amplitude=0.01:0.1:12", "--param", "box.height=1.5:1.9:8",
    "--out", W("scan.csv"))
run("scan", s2, "--species", "heavy", "--basins", "10:0.01:1:8", "--out", W("basins.csv"))
run("lattice-scan", s2, "--param", "lattice.impurity_fraction=0:0.4:3", "--param",
    "lattice.recompression_rate=0.002:0.02:3", "--periods", "5000", "--out", W("regularity.csv"))
run("lattice", s2, "--periods", "20000", "--out", W("run"))
run("analyze", W("run"), "--no-plots", "--surrogates", "20")
run("simulate", s2, "--set", "species.light.count=60", "--set", "species.heavy.count=30", "--periods", "5", "--out", W("sim"))

bif = figure([W("branch.csv")], ["drive.amplitude (A/σ)", "vertical energy [m_L·(σω)²]", "fold1", "stable",
                                 "unstable", "branch 0: bt, period 1"], [W("branch.png"), W("branch.svg")])
figure([W("branch.csv"), "--y", "bottom_impact_phase", "--out", W("phase.svg")], ["bottom impact phase [rad]"],
       [W("phase.svg")])
figure([W("branch.curves.csv"), "--format", "svg"], ["species.heavy.restitution (normal restitution α)", "fold curve 0"],
       [W("branch.curves.svg")])
figure([W("scan.csv"), "--format", "svg"], ["attractor (cells)", "box.height (L_z/σ)", "vertical energy [m_L·(σω)²]",
                                            "bt, period 1"], [W("scan.svg")])
figure([W("basins.csv"), "--format", "svg"], ["launch phase [rad]", "launch relative velocity [σω]"], [W("basins.svg")])
figure([W("regularity.csv"), "--out", W("reg")], ["CV of burst intervals", "mean period [T]",
                                                  "lattice.impurity_fraction (share of sites holding light grains)"],
       [W("reg.png"), W("reg.svg")])
figure([W("run"), "--format", "svg"], ["t [T]", "burst", "frequency [1/T]"],
       [W("run/timeseries.svg"), W("run/spectrum.svg")])
figure([W("run"), "--window", "1000:3000", "--out", W("window.png")], [], [W("window.png")])
snap = W("sim/snapshots/snapshot_00000000.h5")
figure([snap, "--out", W("top")], ["x [σ]", "y [σ]", "30 heavy", "60 light", "90 grains of diameter σ"],
       [W("top.png"), W("top.svg")])
# picture draws the same top view as a PNG when asked for one.
p = run("picture", snap, "--out", W("picture.png"))
check(open(W("picture.png"), "rb").read()[:8] == b"\x89PNG\r\n\x1a\n", f"picture --out .png: {p.stdout}")

# Bad input: exit 2, a message naming what is wrong, no file written.
before = sorted(os.listdir(work))
bad = [
    ([W("branch.csv"), "--y", "nonsense"], "--y nonsense: expected a column of"),
    ([W("scan.csv"), "--y", "vertical_energy"], "only for continue's CSV"),
    ([W("branch.csv"), "--format", "gif"], "--format gif: expected png, svg or pdf"),
    ([W("run"), "--window", "5:2"], "expected FROM:TO in periods"),
    ([W("run"), "--window", "0:99999"], "expected 0 <= FROM < TO <= 20000 (the run's periods)"),
    ([os.path.join(models, "S1.toml")], "not a table plot draws"),
    ([W("nothing.csv")], "no such file or directory"),
    ([models], "neither a run (observables.h5) nor a sweep"),
    ([W("branch.csv"), "--out", W("no/such/dir/x")], "no directory"),
]
open(W("empty.csv"), "w").write("branch,sequence,period,box.height,vertical_energy[m_L*(sigma*omega)^2]\n")
bad.append(([W("empty.csv")], "has a header but no rows"))
os.makedirs(W("unanalysed"))
shutil.copy(W("run/observables.h5"), W("unanalysed/observables.h5"))
bad.append(([W("unanalysed")], "run 'shallowbox analyze"))
before = sorted(os.listdir(work))
for args, message in bad:
    p = run("plot", *args, rc=2)
    check(message in p.stderr, f"plot {args}: stderr {p.stderr!r} lacks {message!r}")
check(sorted(os.listdir(work)) == before, "a refused plot wrote a file")
check(sorted(os.listdir(W("unanalysed"))) == ["observables.h5"], "a refused plot wrote into the run")

if failures:
    print("\n".join(failures))
    sys.exit(1)
print(f"plot: {len(bif['written'])} + 8 figures drawn and checked, {len(bad)} bad inputs refused")
