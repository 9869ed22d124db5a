#!/usr/bin/env python3
"""Regenerates every table of docs/control.md from `duet compare` output.

Each table sits in docs/control.md between `<!-- table NAME -->` and
`<!-- end NAME -->`; this runs the table's `duet compare ... --format json`
and writes the command and the table in its place, so the numbers always
come with the command that made them.

    cargo build --release && tools/control_tables.py [--duet PATH] [--only NAME]

The scripts the commands name are written to a temporary folder from
tasks/pick_and_place.task: `pick_and_place_30n.task` is it with the grip
raised from 12 N to 30 N, `pick_and_place_30n_100hz.task` that with a
100 Hz force sensor (`sensor force { rate 100 Hz }`), and
`pick_and_place_uncertain.task` that with the `uncertainty` block below.
"""

import argparse
import json
import pathlib
import re
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "control.md"

UNCERTAINTY = """
uncertainty {
  links.mass 0.4 to 1.6
  crate.mass 0.25 kg to 3 kg
  crate.friction 0.6 to 0.9
  sensor.force.noise 0 N to 0.5 N
}
"""

CONTROLLERS = "vss,pd,computed_torque"
BANDWIDTHS = "4Hz,8Hz,12Hz,16Hz,18.4Hz,20Hz,25Hz,30Hz,40Hz"
# 2.97: vss's own damping inside its layer at the defaults.
DAMPINGS = "0.7,1,2,2.97"

# name -> (script, arguments of `duet compare` after the script)
TABLES = {
    "sensor": (
        "pick_and_place_30n.task",
        [
            "--controller", "vss,computed_torque",
            "--set", "sensor.force.rate=1kHz,100Hz,50Hz",
            "--set", "sensor.force.noise=0N,0.5N",
            "--set", "sensor.force.filter=30Hz,off",
        ],
    ),
    # A 100 Hz sensor, declared, with the filter's cut-off swept.
    "sensor_100hz": (
        "pick_and_place_30n_100hz.task",
        [
            "--controller", "vss,computed_torque",
            "--set", "sensor.force.filter=5Hz,10Hz,15Hz,20Hz,30Hz",
        ],
    ),
    "conditions": (
        "pick_and_place_30n.task",
        [
            "--controller", CONTROLLERS,
            "--set", "crate.mass=0.5kg,1.5kg",
            "--set", "links.mass_scale=1,1.3",
        ],
    ),
    "pd_gains": (
        "pick_and_place_30n.task",
        ["--controller", "pd", "--set", f"pd.bandwidth={BANDWIDTHS}"],
    ),
    "computed_torque_gains": (
        "pick_and_place_30n.task",
        [
            "--controller", "computed_torque",
            "--set", f"computed_torque.bandwidth={BANDWIDTHS}",
        ],
    ),
    "pd_damping": (
        "pick_and_place_30n.task",
        ["--controller", "pd", "--set", f"pd.damping={DAMPINGS}"],
    ),
    "computed_torque_damping": (
        "pick_and_place_30n.task",
        ["--controller", "computed_torque", "--set", f"computed_torque.damping={DAMPINGS}"],
    ),
    "monte_carlo": (
        "pick_and_place_uncertain.task",
        ["--controller", CONTROLLERS, "--samples", "200", "--seed", "1"],
    ),
    # Each controller stiffer than the matched tuning, on the same plants.
    "monte_carlo_stiff": (
        "pick_and_place_uncertain.task",
        [
            "--controller", CONTROLLERS,
            "--set", "vss.surface=80/s",
            "--set", "pd.bandwidth=30Hz",
            "--set", "computed_torque.bandwidth=40Hz",
            "--samples", "200", "--seed", "1",
        ],
    ),
}


def scripts(folder):
    """Writes the variants of pick_and_place the tables run."""
    text = (ROOT / "tasks" / "pick_and_place.task").read_text()
    grip = "grasp crate with 12 N"
    if grip not in text:
        sys.exit(f"tasks/pick_and_place.task no longer has `{grip}`")
    strong = text.replace(grip, "grasp crate with 30 N")
    (folder / "pick_and_place_30n.task").write_text(strong)
    (folder / "pick_and_place_uncertain.task").write_text(strong + UNCERTAINTY)
    slow = "sensor force {\n  rate 100 Hz\n}\n\n" + strong
    (folder / "pick_and_place_30n_100hz.task").write_text(slow)


def compare(duet, folder, script, args):
    command = [duet, "compare", str(folder / script), *args, "--format", "json", "--quiet"]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"{' '.join(command)}: exit {done.returncode}\n{done.stderr}")
    return json.loads(done.stdout)


def cell(value, scale=1.0, digits=3):
    """A figure in a table: `–` when the run did not measure it."""
    if value is None:
        return "–"
    return f"{value * scale:,.{digits}f}"


def markdown(head, rows):
    lines = ["| " + " | ".join(head) + " |", "| " + " | ".join("---" for _ in head) + " |"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def status(row):
    if row["status"] == "ok":
        return "ok"
    reason = row["reason"]
    code = reason.split(" ")[0] if reason else ""
    when = re.search(r"at ([0-9.]+) s", reason)
    return f"{row['status']} ({code}{', ' + when.group(1) + ' s' if when else ''})"


def setting(row, name):
    return next(v["text"] for v in row["set"] if v["name"] == name)


FIGURES = [
    ("carry tip error (mm)", "max_carry_tip_error_m", 1e3, 3),
    ("max joint error (mrad)", "max_tracking_error_rad", 1e3, 2),
    ("squeeze RMS (N)", "rms_force_error_n", 1.0, 2),
    ("peak τ (N·m)", "peak_torque_nm", 1.0, 1),
    ("chattering (N·m/s)", "chattering_nm_per_s", 1.0, 1),
    ("net of plan (N·m/s)", "chattering_net_nm_per_s", 1.0, 1),
]


def figures(row):
    return [cell(row[key], scale, digits) for _, key, scale, digits in FIGURES]


def sensor(c):
    head = ["rate", "noise", "filter", "controller", "status", "final error (mm)"]
    head += [h for h, *_ in FIGURES]
    def si(r, name):
        v = next(v["value"] for v in r["set"] if v["name"] == name)
        return float("inf") if v is None else v

    rows = []
    for r in sorted(
        c["rows"],
        key=lambda r: (
            -si(r, "sensor.force.rate"),
            si(r, "sensor.force.noise"),
            si(r, "sensor.force.filter"),
            r["controller"] != "vss",
        ),
    ):
        rows.append(
            [
                setting(r, "sensor.force.rate"),
                setting(r, "sensor.force.noise"),
                setting(r, "sensor.force.filter"),
                r["controller"],
                status(r),
                cell(r["final_object_error_m"], 1e3),
            ]
            + figures(r)
        )
    return markdown(head, rows)


def conditions(c):
    head = ["condition", "controller", "status", "final error (mm)"]
    head += [h for h, *_ in FIGURES]
    names = {
        ("0.5kg", "1"): "nominal",
        ("1.5kg", "1"): "crate 1.5 kg",
        ("0.5kg", "1.3"): "links ×1.3",
        ("1.5kg", "1.3"): "both",
    }
    rows = []
    for r in c["rows"]:
        key = (setting(r, "crate.mass"), setting(r, "links.mass_scale"))
        rows.append(
            [names[key], r["controller"], status(r), cell(r["final_object_error_m"], 1e3)]
            + figures(r)
        )
    order = list(names.values())
    return markdown(head, sorted(rows, key=lambda r: order.index(r[0])))


def grid(c):
    """One row per case: its `--set` values, controller, status, figures."""
    controllers = {r["controller"] for r in c["rows"]}
    head = [n.split(".")[-1] for n in c["names"]]
    head += ["controller"] if len(controllers) > 1 else []
    head += ["status", "final error (mm)"] + [h for h, *_ in FIGURES]
    rows = []
    for r in c["rows"]:
        cells = [v["text"] for v in r["set"]]
        cells += [r["controller"]] if len(controllers) > 1 else []
        rows.append(cells + [status(r), cell(r["final_object_error_m"], 1e3)] + figures(r))
    return markdown(head, rows)


def monte_carlo(c):
    head = [
        "controller",
        "ok",
        "success",
        "carry tip error median (mm)",
        "worst (mm)",
        "max joint error worst (mrad)",
        "squeeze RMS worst (N)",
        "net of plan median (N·m/s)",
        "worst (N·m/s)",
        "first failure",
    ]
    rows = []
    for s in c["summary"]:
        f = {x["figure"]: x for x in s["figures"]}
        w = s["worst"]
        failure = "–"
        if w and w["status"] != "ok":
            failure = f"sample {w['sample']}: {status(w)}"
        rows.append(
            [
                s["controller"],
                f"{s['ok']} of {s['cases']}",
                f"{100 * s['success_rate']:.1f} %",
                cell(f["max_carry_tip_error_m"]["median"], 1e3),
                cell(f["max_carry_tip_error_m"]["worst"], 1e3),
                cell(f["max_tracking_error_rad"]["worst"], 1e3, 2),
                cell(f["rms_force_error_n"]["worst"], 1.0, 2),
                cell(f["chattering_net_nm_per_s"]["median"], 1.0, 1),
                cell(f["chattering_net_nm_per_s"]["worst"], 1.0, 1),
                failure,
            ]
        )
    return markdown(head, rows)


RENDER = {
    "sensor": sensor,
    "conditions": conditions,
    "pd_gains": grid,
    "computed_torque_gains": grid,
    "pd_damping": grid,
    "computed_torque_damping": grid,
    "sensor_100hz": grid,
    "monte_carlo": monte_carlo,
    "monte_carlo_stiff": monte_carlo,
}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duet", default=str(ROOT / "target" / "release" / "duet"))
    parser.add_argument("--only", action="append", choices=sorted(TABLES))
    parser.add_argument("--json", help="also write each compare.json to this folder")
    a = parser.parse_args()
    doc = DOC.read_text()
    with tempfile.TemporaryDirectory() as tmp:
        folder = pathlib.Path(tmp)
        scripts(folder)
        for name in a.only or TABLES:
            script, args = TABLES[name]
            c = compare(a.duet, folder, script, args)
            if a.json:
                out = pathlib.Path(a.json)
                out.mkdir(parents=True, exist_ok=True)
                (out / f"{name}.json").write_text(json.dumps(c, indent=1))
            shown = " ".join(args)
            block = f"```sh\nduet compare {script} {shown}\n```\n\n{RENDER[name](c)}"
            start, end = f"<!-- table {name} -->", f"<!-- end {name} -->"
            pattern = re.compile(re.escape(start) + ".*?" + re.escape(end), re.S)
            if not pattern.search(doc):
                sys.exit(f"docs/control.md has no {start} ... {end}")
            doc = pattern.sub(lambda _: f"{start}\n{block}\n{end}", doc)
            print(f"{name}: {len(c['rows'])} cases", file=sys.stderr)
    DOC.write_text(doc)


if __name__ == "__main__":
    main()
