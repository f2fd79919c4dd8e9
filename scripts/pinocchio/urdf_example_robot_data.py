#!/usr/bin/env python3
"""Pinocchio's du/dt for every URDF of example-robot-data, and the
dynamics-only copies of those files that tests/urdf_example_robot_data.rs loads.

For each of the 69 URDFs of example-robot-data (the `example-robot-data`
PyPI package, BSD-licensed, see tests/data/urdf/LICENSE.example-robot-data):

1. A dynamics-only copy is written to tests/data/urdf/example-robot-data/
   <package>__<file>.urdf: the <robot> element with its name, each <link>
   with its <inertial> only, each <joint> whole; visuals, collisions,
   materials, <gazebo>, <transmission> and comments are left out (the meshes
   are not in the repository, and they do not enter the dynamics). The
   script checks that Pinocchio computes the same ABA on the copy as on the
   original (to 1e-13 relative), so the copy is the same robot. Each copy
   names its source and licence in a first-line comment, and README.md there
   lists them; a package whose licence forbids modified copies (alex,
   CC-BY-NC-ND-4.0) is not vendored (its reference cases are still written:
   the test loads the original when KANE_EXAMPLE_ROBOT_DATA is set).
2. For the fixed base and the floating base (JointModelFreeFlyer named
   "root_joint"), with g = (0, 0, -9.81) m/s^2 and STATES random states,
   Pinocchio (which parses the original with urdfdom) computes ABA with zero
   joint torque, cross-checked against CRBA + a dense solve to 1e-9. Mimic
   joints are independent joints (Pinocchio's default), joint damping is not
   applied (kane: MimicJoints::Independent, JointDynamics::Ignore).
   A robot Pinocchio cannot load, or whose ABA is not finite (a massless
   link without inertia on a moving joint: a singular mass matrix), is
   written as a `refused` line with Pinocchio's reason.

Output: tests/data/urdf_example_robot_data_reference.txt, in the format of
urdf_udot_reference.txt (see urdf_reference.py for the coordinate
conversion) with one more field on the case line, the spread
max |ABA - CRBA solve| / max(|ABA|, 1) of Pinocchio's two formulations at
that state (how well the reference itself is known: it reaches 1e-10 where
the mass matrix's condition number is 1e10, on iCub), and the 2-norm
condition number of the mass matrix M at that state, plus lines
    refused;<robot>;<base>;<reason>

Run:  pip install pin example-robot-data numpy
      python3 scripts/pinocchio/urdf_example_robot_data.py [ROBOTS_DIR]
ROBOTS_DIR defaults to the package's share/example-robot-data/robots.
"""

import glob
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from urdf_reference import fmt, kane_udot, random_state  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
DATA = os.path.join(ROOT, "tests", "data")
COPIES = os.path.join(DATA, "urdf", "example-robot-data")
OUT = os.path.join(DATA, "urdf_example_robot_data_reference.txt")
STATES = 1
G = -9.81


def robots_dir():
    if len(sys.argv) > 1:
        return sys.argv[1]
    prefix = os.path.join(os.path.dirname(os.path.dirname(pin.__file__)), "cmeel.prefix")
    for cand in [prefix, os.path.join(sys.prefix, "lib", "python%d.%d" % sys.version_info[:2], "site-packages", "cmeel.prefix")]:
        d = os.path.join(cand, "share", "example-robot-data", "robots")
        if os.path.isdir(d):
            return d
    raise SystemExit("example-robot-data not found; pass its robots directory")


def licence(package_dir):
    """The licence a robot package states (its README's `license:` line)."""
    readme = os.path.join(package_dir, "README.md")
    if os.path.exists(readme):
        for line in open(readme, encoding="utf-8"):
            if line.lower().startswith("license:"):
                return line.split(":", 1)[1].strip()
    return "see the package"


def dynamics_copy(path, rel, lic):
    """The dynamics-only text of a URDF (see the module docstring)."""
    root = ET.parse(path).getroot()
    out = ET.Element("robot")
    if root.get("name") is not None:
        out.set("name", root.get("name"))
    for el in root:
        if el.tag == "link":
            link = ET.SubElement(out, "link", dict(el.attrib))
            for c in el:
                if c.tag == "inertial":
                    link.append(c)
        elif el.tag == "joint":
            out.append(el)
    for el in out.iter():
        el.text = None
        el.tail = None
    lines = [ET.tostring(c, encoding="unicode") for c in out]
    head = ET.tostring(out, encoding="unicode").split(">")[0]
    if head.endswith("/"):
        head = head[:-1]
    note = (
        "<!-- Dynamics-only copy of example-robot-data %s (licence: %s), written by "
        "kane's scripts/pinocchio/urdf_example_robot_data.py: visuals, collisions, "
        "materials, gazebo and transmission elements and comments removed. -->\n"
        % (rel, lic)
    )
    return note + head + ">\n" + "\n".join(lines) + "\n</robot>\n"


def load(path, base):
    if base == "fixed":
        return pin.buildModelFromUrdf(path)
    return pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer())


def main():
    src = robots_dir()
    files = sorted(glob.glob(os.path.join(src, "**", "*.urdf"), recursive=True))
    os.makedirs(COPIES, exist_ok=True)
    rng = np.random.default_rng(20261223)
    lines = [
        "# Pinocchio %s ABA reference for tests/urdf_example_robot_data.rs (%d URDFs of "
        "example-robot-data); written by scripts/pinocchio/urdf_example_robot_data.py."
        % (pin.__version__, len(files))
    ]
    worst, worst_copy = 0.0, 0.0
    table = [
        "# Dynamics-only copies of example-robot-data's URDFs",
        "",
        "Written by `scripts/pinocchio/urdf_example_robot_data.py` from example-robot-data "
        "(PyPI `example-robot-data`): each file keeps its links' `<inertial>` and its joints "
        "only, and states its source and licence in its first line. A package whose licence "
        "forbids modified copies (ND) is not vendored; the test loads it from the package "
        "when `KANE_EXAMPLE_ROBOT_DATA` names the package's `robots` directory.",
        "",
        "| file | source (robots/...) | licence |",
        "| --- | --- | --- |",
    ]
    import tempfile
    scratch = tempfile.mkdtemp()
    for path in files:
        rel = os.path.relpath(path, src)
        label = rel.split(os.sep)[0] + "__" + os.path.basename(path)[: -len(".urdf")]
        lic = licence(os.path.join(src, rel.split(os.sep)[0]))
        vendored = "-ND-" not in lic
        copy = os.path.join(COPIES if vendored else scratch, label + ".urdf")
        with open(copy, "w") as f:
            f.write(dynamics_copy(path, rel, lic))
        table.append(
            "| %s | %s | %s |"
            % (f"`{label}.urdf`" if vendored else f"(not vendored: {label})", rel, lic)
        )
        for base in ["fixed", "floating"]:
            try:
                model = load(path, base)
                model_copy = load(copy, base)
            except Exception as e:  # Pinocchio's own refusal
                reason = " ".join(str(e).split())[:120]
                lines.append(f"refused;{label};{base};pinocchio: {reason}")
                continue
            assert (model.nq, model.nv) == (model_copy.nq, model_copy.nv), label
            model.gravity.linear = np.array([0.0, 0.0, G])
            model_copy.gravity.linear = np.array([0.0, 0.0, G])
            data, data_copy = model.createData(), model_copy.createData()
            cases = []
            for s in range(STATES):
                q, v, kane = random_state(model, rng)
                tau = np.zeros(model.nv)
                with np.errstate(all="ignore"):
                    a = pin.aba(model, data, q, v, tau).copy()
                if not np.all(np.isfinite(a)):
                    cases = None
                    break
                if model.nv == 0:  # every link welded to the ground
                    cases.append((s, kane, {}, 0.0, 1.0))
                    continue
                M = pin.crba(model, data, q).copy()
                M = np.triu(M) + np.triu(M, 1).T
                nle = pin.nonLinearEffects(model, data, q, v).copy()
                a2 = np.linalg.solve(M, tau - nle)
                scale = max(np.max(np.abs(a)), 1.0)  # absolute below 1 (a rotor at rest: a = 0)
                rel_err = np.max(np.abs(a - a2)) / scale
                worst = max(worst, rel_err)
                assert rel_err < 1e-9, (label, base, s, rel_err)
                a3 = pin.aba(model_copy, data_copy, q, v, tau)
                worst_copy = max(worst_copy, np.max(np.abs(a - a3)) / scale)
                assert np.max(np.abs(a - a3)) <= 1e-13 * scale, (label, "copy differs")
                cases.append((s, kane, kane_udot(model, q, v, a), rel_err, np.linalg.cond(M)))
            if cases is None:
                lines.append(f"refused;{label};{base};pinocchio: ABA is not finite (singular mass matrix)")
                continue
            for s, kane, udot, spread, cond in cases:
                lines.append(f"case;{label};{base};{G!r};{s};{spread:.2e};{cond:.2e}")
                for i in range(1, model.njoints):
                    name = model.names[i]
                    kq, ku = kane[name]
                    lines.append(f"{name};{fmt(kq)};{fmt(ku)};{fmt(udot[name])}")
                lines.append("end")
    with open(OUT, "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(COPIES, "README.md"), "w") as f:
        f.write("\n".join(table) + "\n")
    print(f"wrote {OUT} and {len(files)} copies in {COPIES}")
    print(f"largest |ABA - CRBA solve| / |ABA| = {worst:.2e}; copy vs original {worst_copy:.2e}")


if __name__ == "__main__":
    main()
