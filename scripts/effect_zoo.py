#!/usr/bin/env python3
"""The effect zoo (docs/diagnose_confusion.md, "The effect zoo"): hidden effects drawn at
random strengths from a dozen classes, none of them written as one of the diagnosis's own
family elements, each diagnosed from scratch with the command-line tools a user has.

Each case is made the way a lab's data would differ from the model, in one of three ways:
  - the truth model is another model file: an effect plugin's element (the example
    libthorlx_bushing_damper: a tabulated hardening spring, a damper, a compliant fixture)
    or the URDF itself edited (a link's mass without its inertia, a tilted joint axis);
  - the truth scenarios differ from the ones the diagnosis believes (the impactor heavier
    or faster by the same fraction in every test);
  - the measured files are post-processed (a channel delayed, low-passed, scaled, another
    channel of its transducer mixed in; hum or drift added to every channel).
thorlx-synth then writes the measurements (1 % noise, CFC 60, base parameters 2-5 % off),
thorlx-diagnose diagnoses them with the bundled model, and the row records what it
accepted, whether that is the hidden effect's kind and place, the strength, the final cost
over the noise floor, the ISO/TS 18571 total before and after, and the wall time.

usage: scripts/effect_zoo.py [--bin DIR] [--work DIR] [--only NAME[,NAME...]] [--seed N]
                             [--max-effects N] [--markdown FILE] [--list] [--retable]
  --bin       where thorlx-synth and thorlx-diagnose are (default build/release/apps)
  --work      scratch folder (default /tmp/thorlx_zoo); each case in WORK/<name>/
  --only      run only these cases (comma-separated names; --list shows them)
  --max-effects  thorlx-diagnose's --max-effects (default 2: one hidden effect, or two at once)
  --markdown  write the table there (default: print it)
  --retable   rebuild the table from WORK's finished cases, running nothing
Exit status: 0 when every case ran (whatever the diagnosis concluded), 1 when one failed to run.
"""
import argparse
import json
import math
import pathlib
import random
import re
import shutil
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
MODEL = ROOT / "models" / "thorlx_left.urdf"
SCENARIOS = ROOT / "data" / "scenarios"
# The base a real dummy would have: three base parameters a few percent off (as the tests).
BASE_OFF = ["tibia_compliance_spring.K0=1.03e6", "ankle_dorsi_soft_stop.moment_scale=0.98", "heel_pad.stiffness=0.95e6"]

# ---------------------------------------------------------------- ISO-MME channel files


def read_channel(path):
    lines = path.read_text(encoding="latin-1").splitlines()
    head, values = [], []
    for ln in lines:
        if ":" in ln and not values:
            head.append(ln)
        elif ln.strip():
            values.append(float(ln))
    fields = {k.strip(): v.strip() for k, v in (h.split(":", 1) for h in head)}
    return head, fields, values


def write_channel(path, head, values):
    out = []
    for h in head:
        key = h.split(":", 1)[0]
        if key.strip() in ("First global maximum value", "First global minimum value", "Time of maximum value",
                           "Time of minimum value"):
            continue  # recomputed by nobody: dropped rather than left stale
        out.append(h)
    path.write_text("\n".join(out + [repr(v) for v in values]) + "\n", encoding="latin-1")


def channels(test_dir, code_re):
    """The channel files of one measurement set whose channel code matches code_re."""
    for p in sorted((test_dir / "Channel").glob("*.[0-9][0-9][0-9]")):
        head, f, v = read_channel(p)
        if re.search(code_re, f.get("Channel code", "")):
            yield p, head, f, v


def delayed(v, dt, tau):
    """v(t - tau), linear between samples, the first value held before the record."""
    out = []
    for i in range(len(v)):
        x = i - tau / dt
        if x <= 0:
            out.append(v[0])
            continue
        k = int(math.floor(x))
        f = x - k
        out.append(v[k] if k + 1 >= len(v) else (1 - f) * v[k] + f * v[k + 1])
    return out


def cfc_filtered(x, dt, cfc):
    """SAE J211 CFC filter as libthorlx applies it (signal/cfc_filter.cpp): a two-pole
    Butterworth pass forward and backward over the record with point-reflection pads."""
    wa = math.tan(2 * math.pi * cfc * 2.0775 * dt / 2)
    d = 1 + math.sqrt(2) * wa + wa * wa
    a0 = wa * wa / d
    a1, a2 = 2 * a0, a0
    b1 = -2 * (wa * wa - 1) / d
    b2 = (-1 + math.sqrt(2) * wa - wa * wa) / d
    n = len(x)
    tau = math.sqrt(2) / (2 * math.pi * 2.0775 * cfc)
    p = int(min(max(math.ceil(max(0.010, 10 * tau) / dt - 1e-9), 1), n - 1)) if n > 1 else 0
    w = [2 * x[0] - x[k] for k in range(p, 0, -1)] + list(x) + [2 * x[-1] - x[n - 1 - k] for k in range(1, p + 1)]

    def one_pass(w):
        x1 = x2 = y1 = y2 = w[0]
        out = []
        for xi in w:
            yi = a0 * xi + a1 * x1 + a2 * x2 + b1 * y1 + b2 * y2
            x2, x1, y2, y1 = x1, xi, y1, yi
            out.append(yi)
        return out

    w = one_pass(one_pass(w)[::-1])[::-1]
    return w[p:p + n]


def filter_all(meas, tests, cfc=60):
    """The lab's filter over every channel of unfiltered (CFC 0) measurement sets."""
    letter = {60: "D", 180: "C", 600: "B", 1000: "A"}[cfc]
    for t in tests:
        for path, head, f, v in channels(meas / t, r"."):
            head = [re.sub(r"(:\s*\w{15})0\s*$", lambda m: m.group(1) + letter, h)
                    if h.split(":", 1)[0].strip() in ("Channel code", "Laboratory channel code") else
                    (h.split(":", 1)[0] + ":" + str(cfc) if h.split(":", 1)[0].strip() == "Channel frequency class" else h)
                    for h in head]
            write_channel(path, head, cfc_filtered(v, float(f["Sampling interval"]), cfc))
        for chn in (meas / t / "Channel").glob("*.chn"):  # the channel list names the codes too
            chn.write_bytes(re.sub(rb"(:\s*\w{15})0( / )", lambda m: m.group(1) + letter.encode() + m.group(2),
                                   chn.read_bytes()))


def lowpassed(v, dt, T):
    a = 1 - math.exp(-dt / T)
    y, out = v[0], []
    for x in v:
        y += a * (x - y)
        out.append(y)
    return out


def post(meas, tests, code_re, fn):
    """Applies fn(values, dt, fields, test_dir) to every matching channel of every test."""
    hit = 0
    for t in tests:
        for p, head, f, v in channels(meas / t, code_re):
            write_channel(p, head, fn(v, float(f["Sampling interval"]), f, meas / t))
            hit += 1
    if not hit:
        raise SystemExit(f"effect_zoo: no channel matches {code_re} in {tests}")


# The lab's dorsi moment is derived from its lower-cell readings, M = -My - Fx H (H the
# model file's lower_cell_to_dorsi_axis_z): what an instrument adds to My or Fx reaches M
# too. (thorlx-synth wrote M from the true My and Fx, with noise of its own.)
DERIVED = r"ANKL..00THMOY"


def lower_cell_h():
    """H in m, from the model file (its value and unit)."""
    m = re.search(r'name="lower_cell_to_dorsi_axis_z" value="([^"]+)" unit="(mm|m)"', MODEL.read_text())
    if not m:
        raise SystemExit(f"effect_zoo: {MODEL} has no lower_cell_to_dorsi_axis_z in mm or m")
    return float(m.group(1)) * (1e-3 if m.group(2) == "mm" else 1)


def crosstalk(meas, tests, target_re, source_re, c):
    for t in tests:
        src = list(channels(meas / t, source_re))
        if len(src) != 1:
            raise SystemExit(f"effect_zoo: {source_re} matches {len(src)} channels in {t}")
        sv = src[0][3]
        hit = list(channels(meas / t, target_re))
        for p, head, f, v in hit:
            write_channel(p, head, [x + c * y for x, y in zip(v, sv)])
        # the derived moment's share of the added term: -1 for My, -H for Fx
        share = {"MOY": -1.0, "FOX": -lower_cell_h()}
        for p, head, f, v in hit:
            code = f.get("Channel code", "")
            k = next((share[key] for key in share if "LOTH" + key in code), 0.0)
            if k:
                for q, qhead, qf, qv in channels(meas / t, DERIVED):
                    write_channel(q, qhead, [m + k * c * y for m, y in zip(qv, sv)])


# ---------------------------------------------------------------- truth models and scenarios

PLUGIN = '  <thorlx:plugin name="bushing" library="thorlx_bushing_damper" source="effect zoo: the hidden effect"/>\n'


def model_with(extra="", edit=None):
    s = MODEL.read_text()
    if edit:
        s = edit(s)
    if extra:
        s = s.replace("</robot>", PLUGIN + extra + "</robot>")
    return s


def damper(joint, c, unit):
    return (f'  <thorlx:force type="bushing_damper" name="zoo_damper" joint="{joint}">\n'
            f'    <thorlx:param name="damping" value="{c}" unit="{unit}" source="hidden"/>\n  </thorlx:force>\n')


def hardening_spring(joint, f0, q0, qmax, unit_x, unit_f):
    """A tabulated force-deflection curve stiffening exponentially: F = f0 sinh(q / q0)."""
    xs = [qmax * k / 20 for k in range(-20, 21)]
    pts = "".join(f'      <thorlx:point x="{x:.6g}" y="{f0 * math.sinh(x / q0):.6g}"/>\n' for x in xs)
    return (f'  <thorlx:force type="bushing_spring" name="zoo_spring" joint="{joint}">\n'
            f'    <thorlx:param name="scale" value="1" unit="1" source="hidden"/>\n'
            f'    <thorlx:curve name="force" x_unit="{unit_x}" y_unit="{unit_f}" source="hidden">\n{pts}'
            f'    </thorlx:curve>\n  </thorlx:force>\n')


def fixture(axis, k):
    return (f'  <thorlx:force type="knee_fixture" name="zoo_fixture" axis="{axis}">\n'
            f'    <thorlx:param name="stiffness" value="{k}" unit="N/m" source="hidden"/>\n'
            f'    <thorlx:param name="damping" value="{0.2 * 2 * math.sqrt(k * 4.3):.6g}" unit="N*s/m" source="hidden"/>\n'
            f'  </thorlx:force>\n')


def pivot(axis, k):
    """The example plugin's knee_pivot: the knee clevis turns about Ground `axis` on a torsion
    spring k (N m/rad), its damping 0.2 of critical for a 0.2 kg m^2 leg about the knee."""
    return (f'  <thorlx:force type="knee_pivot" name="zoo_pivot" axis="{axis}">\n'
            f'    <thorlx:param name="stiffness" value="{k}" unit="N*m/rad" source="hidden"/>\n'
            f'    <thorlx:param name="damping" value="{0.2 * 2 * math.sqrt(k * 0.2):.6g}" unit="N*m*s/rad" source="hidden"/>\n'
            f'  </thorlx:force>\n')


def link_mass(link, factor):
    """The link's mass times factor, its inertia as in the file (a heavier part, same shape):
    the added mass a component of its own in the link's parts list, as a lab would book a
    bracket the drawing lacks (the model file checks the mass against the parts' sum)."""
    def edit(s):
        i = s.index(f'<link name="{link}">')
        j = s.index("<mass value=\"", i)
        k = s.index('"', j + len('<mass value="'))
        m = float(s[j + len('<mass value="'):k])
        added = round(m * (factor - 1), 6)  # the file's mass is the parts' sum, to the digit
        s = s[:j] + f'<mass value="{m + added!r}' + s[k:]
        a = s.index(f'<thorlx:link name="{link}"')
        b = s.index(">", a) + 1
        return (s[:b] + f'\n    <thorlx:component name="zoo_added_mass" mass="{added!r}" unit="kg" '
                f'source="hidden effect"/>' + s[b:])
    return edit


def tilted_axis(joint, angle_rad):
    """The joint's axis turned by angle about the joint frame's x (or z for an x axis)."""
    def edit(s):
        i = s.index(f'<joint name="{joint}"')
        j = s.index("<axis xyz=\"", i)
        k = s.index('"', j + len('<axis xyz="'))
        ax = [float(x) for x in s[j + len('<axis xyz="'):k].split()]
        c, d = math.cos(angle_rad), math.sin(angle_rad)
        if abs(ax[0]) > 0.5:   # x axis: turn about z
            new = [c * ax[0], d * ax[0], ax[2]]
        else:                  # y or z axis: turn about x
            new = [ax[0], c * ax[1] - d * ax[2], d * ax[1] + c * ax[2]]
        return s[:j] + '<axis xyz="' + " ".join(f"{x:.6g}" for x in new) + s[k:]
    return edit


def loose_part(link, component, axis, offset_mm, f, zeta):
    """A part of `link` that rings (URDF structure and the example plugin): the component
    `component` taken out of the link's mass (its inertia as filed) and made a link of its
    own on a prismatic joint along `axis` (link frame) at `offset_mm` from the link's centre
    of mass, held by the plugin's bushing_spring (a linear curve, k = m (2 pi f)^2) and
    bushing_damper (c = 2 zeta m 2 pi f)."""
    def edit(s):
        i = s.index(f'<link name="{link}">')
        o = s.index('<origin xyz="', i) + len('<origin xyz="')
        com = [float(x) for x in s[o:s.index('"', o)].split()]
        j = s.index('<mass value="', i) + len('<mass value="')
        k = s.index('"', j)
        m = float(s[j:k])
        c = re.search(r'<thorlx:component name="' + re.escape(component) + r'" mass="([^"]+)"[^>]*/>\n?', s)
        mc = float(c.group(1))
        s = s[:c.start()] + s[c.end():]
        s = s[:j] + repr(round(m - mc, 9)) + s[k:]
        p = [com[q] + offset_mm[q] / 1e3 for q in range(3)]
        I = mc * 2 / 5 * 0.01 ** 2
        w = 2 * math.pi * f
        kk, cc = mc * w * w, 2 * zeta * mc * w
        xs = [x * 1e-3 for x in range(-10, 11)]
        pts = "".join(f'      <thorlx:point x="{x:.6g}" y="{kk * x:.6g}"/>\n' for x in xs)
        part = (f'  <link name="zoo_loose_part">\n    <inertial>\n      <origin xyz="0 0 0" rpy="0 0 0"/>\n'
                f'      <mass value="{mc!r}"/>\n      <inertia ixx="{I:.6g}" ixy="0" ixz="0" iyy="{I:.6g}" iyz="0" izz="{I:.6g}"/>\n'
                f'    </inertial>\n  </link>\n'
                f'  <thorlx:link name="zoo_loose_part" mass_source="sum of the components below" inertia_source="hidden: a 1 cm sphere">\n'
                f'    <thorlx:component name="{component}" mass="{mc!r}" unit="kg" source="hidden effect"/>\n  </thorlx:link>\n'
                f'  <joint name="zoo_loose_joint" type="prismatic">\n    <parent link="{link}"/>\n    <child link="zoo_loose_part"/>\n'
                f'    <origin xyz="{p[0]:.6g} {p[1]:.6g} {p[2]:.6g}" rpy="0 0 0"/>\n    <axis xyz="{axis}"/>\n'
                f'    <limit lower="-0.01" upper="0.01" effort="1e5" velocity="100"/>\n  </joint>\n')
        forces = (f'  <thorlx:force type="bushing_spring" name="zoo_part_spring" joint="zoo_loose_joint">\n'
                  f'    <thorlx:param name="scale" value="1" unit="1" source="hidden"/>\n'
                  f'    <thorlx:curve name="force" x_unit="m" y_unit="N" source="hidden">\n{pts}    </thorlx:curve>\n  </thorlx:force>\n'
                  f'  <thorlx:force type="bushing_damper" name="zoo_part_damper" joint="zoo_loose_joint">\n'
                  f'    <thorlx:param name="damping" value="{cc:.6g}" unit="N*s/m" source="hidden"/>\n  </thorlx:force>\n')
        s = s.replace("</robot>", part + PLUGIN + forces + "</robot>")
        return s
    return edit


def bottoming(contact, site, f_ref, d_ref_mm, n):
    """The example plugin's pad_bottoming: a force f_ref (d / d_ref)^n beside the pad's Hertz contact."""
    return (f'  <thorlx:force type="pad_bottoming" name="zoo_bottoming" contact="{contact}" site="{site}">\n'
            f'    <thorlx:param name="force_at_reference" value="{f_ref:.6g}" unit="N" source="hidden"/>\n'
            f'    <thorlx:param name="reference_penetration" value="{d_ref_mm}" unit="mm" source="hidden"/>\n'
            f'    <thorlx:param name="exponent" value="{n}" unit="1" source="hidden"/>\n  </thorlx:force>\n')


def param_edit(element, name, value):
    """A parameter of the force element `element` as built (not of a site or link of that name)."""
    def edit(s):
        i = re.search(r'<thorlx:force [^>]*name="' + re.escape(element) + '"', s).start()
        j = s.index(f'<thorlx:param name="{name}" value="', i)
        a = j + len(f'<thorlx:param name="{name}" value="')
        k = s.index('"', a)
        return s[:a] + f"{value}" + s[k:]
    return edit


def scenario_scaled(mass=1.0, speed=1.0):
    def edit(sc):
        if "impactor" in sc:
            sc["impactor"]["mass_kg"] *= mass
            sc["impactor"]["speed_m_s"] *= speed
        return sc
    return edit


# ---------------------------------------------------------------- the cases

BALL = ["ball3", "heel1", "achilles1"]
HEEL = ["heel1", "heel2", "ball3"]


def cases(rng):
    u = lambda lo, hi: rng.uniform(lo, hi)
    out = []

    # instrument=True: postfn is what an instrument did to its reading (a late amplifier, an
    # analogue filter), applied to the noisy readings before the lab's CFC 60 filter, where
    # it acts. (A lag of the filtered record is another thing where the record begins at the
    # impact, inside the filter's start-up: the model's lag at the truth then leaves 6 times
    # the floor, tests/diagnose/reading_effect_diagnosis_test.cpp.)
    def case(name, cls, tests, place, kinds, strength=None, family=None, model=None, scen=None, postfn=None, note="",
             instrument=False):
        out.append(dict(name=name, cls=cls, tests=tests, place=place, kinds=kinds, strength=strength, family=family,
                        model=model, scen=scen, post=postfn, note=note, instrument=instrument))

    # Set-up errors, the same fraction in every test (tests with 5 and 8.3 kg impactors).
    for i, tests in enumerate([BALL, ["ball2", "heel2", "achilles2"]]):
        f = u(0.02, 0.05)
        case(f"setup_mass_{i + 1}", "set-up", tests, "impactor", {"inertia"}, f, "setup:impactor_mass_fraction",
             scen=scenario_scaled(mass=1 + f), note=f"impactor mass x {1 + f:.4f} in every test (scenario)")
        f = u(0.015, 0.04)
        case(f"setup_speed_{i + 1}", "set-up", tests, "impactor", {"offset"}, f, "setup:impactor_speed_fraction",
             scen=scenario_scaled(speed=1 + f), note=f"impact speed x {1 + f:.4f} in every test (scenario)")
    # Sensors, post-processed in the files.
    tau = u(2e-4, 4e-4)
    case("lag_foot_triax", "sensor lag", BALL, "foot_accelerometer", {"lag"}, tau, "sensor_lag",
         postfn=lambda m, t, tau=tau: post(m, t, r"11FOOT..00THAC", lambda v, dt, f, d: delayed(v, dt, tau)),
         note=f"all three foot accelerometer axes {1e3 * tau:.3f} ms late (readings, before the filter)", instrument=True)
    tau = u(2e-4, 6e-4)
    case("lag_lower_fz", "sensor lag", HEEL, "lower_load_cell.Fz", {"lag"}, tau, "sensor_lag",
         postfn=lambda m, t, tau=tau: post(m, t, r"LOTHFOZ", lambda v, dt, f, d: delayed(v, dt, tau)),
         note=f"lower load cell Fz {1e3 * tau:.3f} ms late (readings, before the filter)", instrument=True)
    tau = u(3e-4, 8e-4)
    case("lag_achilles", "sensor lag", ["achilles1", "achilles2", "ball3"], "achilles", {"lag"}, tau, "sensor_lag",
         postfn=lambda m, t, tau=tau: post(m, t, r"ACHILE00THFOR", lambda v, dt, f, d: delayed(v, dt, tau)),
         note=f"Achilles force {1e3 * tau:.3f} ms late (readings, before the filter)", instrument=True)
    # (A place may have several names: the catalogue's lower_cell_gain says "lower tibia load cell Fz".)
    for name, code, place, tests in [("gain_lower_fz", r"LOTHFOZ", "lower_load_cell.Fz|lower tibia load cell Fz", HEEL),
                                     ("gain_achilles", r"ACHILE00THFOR", "achilles", ["achilles1", "achilles3", "ball3"])]:
        g = u(0.03, 0.08) * rng.choice([-1, 1])
        case(name, "sensor gain", tests, place, {"gain"}, g, "sensor_gain",
             postfn=lambda m, t, code=code, g=g: post(m, t, code, lambda v, dt, f, d: [(1 + g) * x for x in v]),
             note=f"{place.split('|')[0]} read {100 * g:+.1f} % (files)")
    for name, code, place, tests in [("lowpass_tibia_ax", r"MITHACX", "tibia_accelerometer.Ax", BALL),
                                     ("lowpass_upper_fz", r"UPTHFOZ", "upper_load_cell.Fz", HEEL)]:
        T = u(4e-4, 1e-3)
        case(name, "sensor low-pass", tests, place, {"low-pass"}, T, "sensor_lowpass",
             postfn=lambda m, t, code=code, T=T: post(m, t, code, lambda v, dt, f, d: lowpassed(v, dt, T)),
             note=f"{place} through a first-order low-pass of {1e3 * T:.3f} ms (readings, before the filter)",
             instrument=True)
    c = u(0.02, 0.05)
    case("crosstalk_lower_my_fz", "cross-talk", BALL, "lower_load_cell.My", {"cross-talk"}, None, None,
         postfn=lambda m, t, c=c: crosstalk(m, t, r"LOTHMOY", r"LOTHFOZ", c * 1e-1),
         note=f"lower cell My picks up {0.1 * c:.4f} m x Fz (files)")
    c = u(0.02, 0.05)
    case("crosstalk_lower_fx_fz", "cross-talk", BALL, "lower_load_cell.Fx", {"cross-talk"}, c, None,
         postfn=lambda m, t, c=c: crosstalk(m, t, r"LOTHFOX", r"LOTHFOZ", c),
         note=f"lower cell Fx picks up {100 * c:.2f} % of Fz (files)")
    # Joint laws written as the example plugin's elements.
    c = u(100, 250)
    case("damper_tibia_slider", "joint damping", HEEL, "joint tibia_slider", {"damping"}, c, "parallel_damping",
         model=model_with(damper("tibia_slider", c, "N*s/m")), note=f"plugin bushing_damper {c:.0f} N s/m on the tibia slider")
    c = u(0.3, 0.8)
    # (The example plugin declares its damping in N*s/m for any joint: on a revolute one the
    # value is N m s/rad, written with the declared unit.)
    case("damper_ankle_dorsi", "joint damping", ["ball1", "ball2", "ball3"], "joint ankle_dorsi", {"damping"}, c,
         "parallel_damping", model=model_with(damper("ankle_dorsi", c, "N*s/m")),
         note=f"plugin bushing_damper {c:.2f} N m s/rad on the dorsi pin")
    f0 = u(200, 400)
    case("hardening_tibia_slider", "joint hardening", HEEL, "joint tibia_slider", {"stiffness", "learned"}, None, None,
         model=model_with(hardening_spring("tibia_slider", f0, 1.5e-3, 0.01, "m", "N")),
         note=f"plugin bushing_spring F = {f0:.0f} N sinh(q / 1.5 mm) on the tibia slider")
    f0 = u(0.5, 1.5)
    case("hardening_ankle_dorsi", "joint hardening", ["ball1", "ball2", "ball3"], "joint ankle_dorsi", {"stiffness", "learned"},
         None, None, model=model_with(hardening_spring("ankle_dorsi", f0, 0.1, 0.8, "rad", "N*m")),
         note=f"plugin bushing_spring M = {f0:.2f} N m sinh(q / 0.1 rad) on the dorsi pin")
    # The fixture, the plugin's compliant knee (a spring-damper at the root).
    for axis, tests in [("z", HEEL), ("x", ["ball3", "achilles1", "heel1"])]:
        k = math.exp(u(math.log(3e5), math.log(1e6)))
        case(f"fixture_{axis}", "fixture", tests, f"knee mount ({axis})", {"series stiffness"}, 1 / k, "series_compliance",
             model=model_with(fixture(axis, k)), note=f"plugin knee_fixture along {axis}, {k / 1e3:.0f} N/mm")
    # Structure: a heavier part with the file's inertia (the URDF edited).
    for link, tests in [("foot", ["ball3", "heel1", "achilles1"]), ("lower_tibia", HEEL)]:
        fct = 1 + u(0.05, 0.15)
        case(f"mass_{link}", "structure", tests, f"link {link}", {"inertia"}, None, "mass_error",
             model=model_with(edit=link_mass(link, fct)), note=f"URDF: {link} mass x {fct:.3f}, inertia as filed")
    # Contact law: the heel pad's damping as built (the URDF value edited).
    d = u(0.15, 0.3)
    case("contact_heel_damping", "contact law", HEEL, "contact heel_pad", {"damping"}, None, "contact_damping",
         model=model_with(edit=param_edit("heel_pad", "damping", f"{d:.4g}")), note=f"URDF: heel pad damping {d:.3f} s/m (0.1 filed)")
    # Geometry: a revolute axis a few degrees off (the URDF edited).
    for joint, tests in [("ankle_dorsi", ["ball1", "ball3", "achilles1"]), ("ankle_eversion", ["ball3", "heel1", "achilles1"])]:
        a = math.radians(u(2, 5))
        case(f"axis_{joint}", "geometry", tests, f"joint {joint}", {"axis", "stiffness", "learned", "damping", "offset", "friction"},
             None, None, model=model_with(edit=tilted_axis(joint, a)), note=f"URDF: {joint} axis {math.degrees(a):.1f} deg off")
    # Several at once.
    g, c = u(0.03, 0.06), u(100, 200)
    case("gain_and_damper", "several", HEEL, "lower_load_cell.Fz|joint tibia_slider", {"gain", "damping"}, None, None,
         model=model_with(damper("tibia_slider", c, "N*s/m")),
         postfn=lambda m, t, g=g: post(m, t, r"LOTHFOZ", lambda v, dt, f, d: [(1 + g) * x for x in v]),
         note=f"lower Fz {100 * g:+.1f} % (files) and a {c:.0f} N s/m tibia damper (plugin)")
    f, tau = u(0.02, 0.04), u(2e-4, 4e-4)
    case("mass_fraction_and_lag", "several", BALL, "impactor|achilles", {"inertia", "lag"}, None, None,
         scen=scenario_scaled(mass=1 + f),
         postfn=lambda m, t, tau=tau: post(m, t, r"ACHILE00THFOR", lambda v, dt, f_, d: delayed(v, dt, tau)),
         note=f"impactor mass x {1 + f:.3f} (scenarios) and the Achilles force {1e3 * tau:.2f} ms late (readings, before the filter)",
         instrument=True)
    k, fct = math.exp(u(math.log(3e5), math.log(1e6))), 1 + u(0.05, 0.12)
    case("fixture_and_foot_mass", "several", ["ball3", "heel1", "achilles1"], "knee mount (z)|link foot",
         {"series stiffness", "inertia"}, None, None, model=model_with(fixture("z", k), edit=link_mass("foot", fct)),
         note=f"knee fixture {k / 1e3:.0f} N/mm (plugin) and the foot x {fct:.3f} (URDF)")
    # A second draw of the classes the zoo leans on most.
    c = u(0.5, 1.0)
    case("damper_ankle_eversion", "joint damping", ["ball3", "heel1", "achilles1"], "joint ankle_eversion", {"damping"}, c,
         "parallel_damping", model=model_with(damper("ankle_eversion", c, "N*s/m")),
         note=f"plugin bushing_damper {c:.2f} N m s/rad on the eversion pin")
    g = u(0.03, 0.08)
    case("gain_tibia_ax", "sensor gain", BALL, "tibia_accelerometer.Ax", {"gain"}, g, "sensor_gain",
         postfn=lambda m, t, g=g: post(m, t, r"MITHACX", lambda v, dt, f, d: [(1 + g) * x for x in v]),
         note=f"tibia accelerometer Ax read {100 * g:+.1f} % (files)")
    f = u(0.02, 0.05)
    case("setup_mass_3", "set-up", ["heel1", "achilles3"], "impactor", {"inertia"}, f, "setup:impactor_mass_fraction",
         scen=scenario_scaled(mass=1 + f), note=f"impactor mass x {1 + f:.4f} in every test (scenario)")
    # Nulls: nothing hidden; other seeds, and noise that is not white.
    for i, tests in enumerate([HEEL, BALL, ["achilles1", "achilles2", "ball2"]]):
        out.append(dict(name=f"null_seed_{i + 1}", cls="null", tests=tests, place=None, kinds=set(), strength=None, family=None,
                        model=None, scen=None, post=None, seed=100 + 17 * i, note="nothing hidden, white noise"))
    hum = u(0.002, 0.005)
    out.append(dict(name="null_hum", cls="null", tests=HEEL, place=None, kinds=set(), strength=None, family=None, model=None,
                    scen=None, note=f"nothing hidden; 50 Hz hum of {100 * hum:.2f} % of each channel's peak added (files)",
                    post=lambda m, t, hum=hum: post(m, t, r".", lambda v, dt, f, d: [
                        x + hum * max(map(abs, v)) * math.sin(2 * math.pi * 50 * k * dt) for k, x in enumerate(v)])))
    drift = u(0.003, 0.008)
    out.append(dict(name="null_drift", cls="null", tests=BALL, place=None, kinds=set(), strength=None, family=None, model=None,
                    scen=None, note=f"nothing hidden; a slow random walk of {100 * drift:.2f} % of peak added (files)",
                    post=lambda m, t, drift=drift: post(m, t, r".", lambda v, dt, f, d: walk(v, drift, rng))))
    # Three draws above change nothing these tests show: with the knee mount welded the
    # lower tibia only slides along its axis, so the tibia accelerometer's Ax reads
    # gravity alone, a constant the comparison does not rate; and no impact test turns
    # the eversion pin. They stay as cases of their own kind ("unseen": right when
    # nothing is accepted), and three draws where the tests do see them take their
    # places among the hidden effects (drawn last, so every draw above is as before).
    for c in out:
        if c["name"] in ("lowpass_tibia_ax", "gain_tibia_ax", "damper_ankle_eversion"):
            c["cls"] = "unseen"
            c["note"] += "; unseen: " + ("the eversion pin does not turn in these tests" if "eversion" in c["name"]
                                         else "tibia Ax is constant (gravity) with the knee welded")
    g = u(0.03, 0.08) * rng.choice([-1, 1])
    case("gain_upper_my", "sensor gain", BALL, "upper_load_cell.My", {"gain"}, g, "sensor_gain",
         postfn=lambda m, t, g=g: post(m, t, r"UPTHMOY", lambda v, dt, f, d: [(1 + g) * x for x in v]),
         note=f"upper load cell My read {100 * g:+.1f} % (files)")
    T = u(4e-4, 1e-3)
    case("lowpass_foot_az", "sensor low-pass", BALL, "foot_accelerometer.Az", {"low-pass"}, T, "sensor_lowpass",
         postfn=lambda m, t, T=T: post(m, t, r"FOOT..00THACZ", lambda v, dt, f, d: lowpassed(v, dt, T)),
         note=f"foot accelerometer Az through a first-order low-pass of {1e3 * T:.3f} ms (readings, before the filter)",
         instrument=True)
    # (Not its stiffness: that is one of the diagnosis's base parameters, fitted anyway.)
    d = u(0.15, 0.3)
    case("contact_ball_damping", "contact law", ["ball1", "ball2", "ball3"], "contact ball_of_foot_skin", {"damping"},
         None, "contact_damping", model=model_with(edit=param_edit("ball_of_foot_skin", "damping", f"{d:.4g}")),
         note=f"URDF: ball-of-foot skin damping {d:.3f} s/m (0.1 filed)")
    # The fixture giving in rotation (a clamp the knee clevis turns in), the plugin's knee_pivot.
    k = math.exp(u(math.log(1e4), math.log(5e4)))
    case("pivot_y", "fixture", ["ball3", "achilles1", "heel1"], "knee mount (ry)", {"series stiffness"}, 1 / k,
         "pivot_compliance", model=model_with(pivot("y", k)), note=f"plugin knee_pivot about y, {k / 1e3:.1f} kN m/rad")
    # A contact stiffer than Hertz's (the example plugin's pad_bottoming: a power law of
    # the pad's own penetration beside the contact), and a part that rings (URDF structure:
    # a component on a spring of its own, off its link's centre of mass).
    f_ref, n = u(40, 150), rng.choice([2.5, 3, 4])
    case("stiffening_heel", "contact law", HEEL, "contact heel_pad", {"stiffening"}, None, "contact_stiffening",
         model=model_with(bottoming("heel_pad", "heel_pad", f_ref, 5, n)),
         note=f"plugin pad_bottoming {f_ref:.0f} N (d / 5 mm)^{n} beside the heel pad")
    f_ref, n = u(30, 100), rng.choice([2.5, 3, 4])
    case("stiffening_ball", "contact law", ["ball1", "ball2", "ball3"], "contact ball_of_foot_skin", {"stiffening"}, None,
         "contact_stiffening", model=model_with(bottoming("ball_of_foot_skin", "ball_of_foot", f_ref, 5, n)),
         note=f"plugin pad_bottoming {f_ref:.0f} N (d / 5 mm)^{n} beside the ball-of-foot skin")
    f, z = u(150, 350), u(0.05, 0.15)
    case("ringing_tibia_guard", "structure", HEEL, "link lower_tibia", {"oscillator"}, None, "attached_oscillator",
         model=model_with(edit=loose_part("lower_tibia", "Tibia_Guard", "0 0 1", [30, 0, 0], f, z)),
         note=f"URDF: the lower tibia's guard (0.243 kg) on a spring of its own along z, 30 mm in front of the centre "
              f"of mass, {f:.0f} Hz, damping {z:.2f} (plugin spring and damper)")
    f, z = u(150, 350), u(0.05, 0.15)
    case("ringing_foot_sole", "structure", ["ball1", "ball3", "heel1"], "link foot", {"oscillator"}, None, "attached_oscillator",
         model=model_with(edit=loose_part("foot", "Foot_Composite_Sole", "0 0 1", [0, 0, 20], f, z)),
         note=f"URDF: the foot's sole (0.177 kg) on a spring of its own along z, 20 mm below the centre of mass, "
              f"{f:.0f} Hz, damping {z:.2f} (plugin spring and damper)")
    return out


def walk(v, size, rng):
    peak = max(map(abs, v)) or 1
    w, out, n = 0.0, [], len(v)
    for x in v:
        w += rng.gauss(0, size * peak / math.sqrt(n))
        out.append(x + w)
    return out


# ---------------------------------------------------------------- running one case


def run(cmd, log):
    with open(log, "a") as f:
        f.write("$ " + " ".join(map(str, cmd)) + "\n")
        f.flush()
        r = subprocess.run(list(map(str, cmd)), stdout=f, stderr=subprocess.STDOUT)
    return r.returncode


def matches(effect, case):
    """The accepted effect is of the hidden kind at its place (a catalogue effect names its place
    in words, "ankle dorsi axis": compared with underscores)."""
    if case["place"] is None:
        return False
    where = effect.get("where", "") + " " + effect.get("where", "").replace(" ", "_") + " " + effect.get("effect", "")
    places = [p.replace("joint ", "") for p in case["place"].split("|")]
    return any(p in where for p in places) and (effect.get("kind") in case["kinds"] or effect.get("family") == "learned law")


def run_case(c, bin_dir, work, seed, max_effects):
    d = work / c["name"]
    shutil.rmtree(d, ignore_errors=True)
    (d / "scenarios").mkdir(parents=True)
    log = d / "log.txt"
    truth = d / "truth.urdf"
    truth.write_text(c["model"] if c["model"] else MODEL.read_text())
    scen_files = []
    for t in c["tests"]:
        sc = json.loads((SCENARIOS / f"{t}.json").read_text())
        if c["scen"]:
            sc = c["scen"](sc)
        sc["model"] = str(truth)
        p = d / "scenarios" / f"{t}.json"
        p.write_text(json.dumps(sc, indent=1))
        scen_files.append(p)
    meas = d / "measurements"
    if run([bin_dir / "thorlx-synth", *scen_files, "--model", truth, *sum([["--set", s] for s in BASE_OFF], []),
            "--noise", "0.01", "--cfc", "0" if c.get("instrument") else "60", "--seed", c.get("seed", seed),
            "--out", meas], log):
        return dict(ran=False, why="thorlx-synth failed (see " + str(log) + ")")
    if c["post"]:
        c["post"](meas, c["tests"])
    if c.get("instrument"):
        filter_all(meas, c["tests"])
    t0 = time.time()
    rc = run([bin_dir / "thorlx-diagnose", "--model", MODEL, "--measurements", *[meas / t for t in c["tests"]],
              "--out", d / "diagnosis", "--threads", "2", "--no-excite", "--max-effects", max_effects], log)
    wall = time.time() - t0
    if rc not in (0, 1) or not (d / "diagnosis" / "diagnosis.json").exists():
        return dict(ran=False, why=f"thorlx-diagnose exit {rc} (see {log})")
    return judge(c, d, wall)


def judge(c, d, wall):
    """The row of case c from its diagnosis.json in folder d."""
    j = json.loads((d / "diagnosis" / "diagnosis.json").read_text())
    accepted = [e for e in j["candidates"] if e["accepted"]]
    order = {n: i for i, n in enumerate(j["accepted"])}
    accepted.sort(key=lambda e: order.get(e["effect"], 99))
    right = (not accepted) if c["cls"] in ("null", "unseen") else any(matches(e, c) for e in accepted)
    strength = None
    if c["family"] and c["strength"] is not None:
        for e in accepted:
            if e.get("family") and c["family"] in e["effect"] or e["effect"].startswith(c["family"]):
                strength = e["strength"]
                break
    steps = j["steps"]
    return dict(ran=True, accepted=[e["effect"] for e in accepted], right=right, strength=strength,
                floor=steps[-1]["floor_multiple"], iso_before=steps[0]["iso_total"], iso_after=steps[-1]["iso_total"],
                base_floor=steps[0]["floor_multiple"], wall=wall, residual=j["residual_kind"]["kind"],
                simulations=j["simulations"])


def table(rows):
    out = ["| case | class | hidden (how written) | accepted | named right | strength (true → fitted) | "
           "floor × base → final | ISO before → after | wall s |", "|---|---|---|---|---|---|---|---|---|"]
    for c, r in rows:
        if not r["ran"]:
            out.append(f"| {c['name']} | {c['cls']} | {c['note']} | did not run: {r['why']} | | | | | |")
            continue
        s = "—"
        if c["strength"] is not None and r["strength"] is not None:
            s = f"{c['strength']:.4g} → {r['strength']:.4g} ({100 * (r['strength'] - c['strength']) / c['strength']:+.0f} %)"
        elif c["strength"] is not None:
            s = f"{c['strength']:.4g} → (not the family)"
        out.append(f"| {c['name']} | {c['cls']} | {c['note']} | {', '.join(r['accepted']) or 'nothing'} | "
                   f"{'yes' if r['right'] else 'no'} | {s} | {r['base_floor']:.1f} → {r['floor']:.2f} | "
                   f"{r['iso_before']:.3f} → {r['iso_after']:.3f} | {r['wall']:.0f} |")
    ran = [(c, r) for c, r in rows if r["ran"]]
    effects = [(c, r) for c, r in ran if c["cls"] not in ("null", "unseen")]
    nulls = [(c, r) for c, r in ran if c["cls"] == "null"]
    unseen = [(c, r) for c, r in ran if c["cls"] == "unseen"]
    named = sum(r["right"] for c, r in effects)
    closed = sum(r["floor"] <= 1.5 for c, r in effects)
    with_s = [(c, r) for c, r in effects if c["strength"] is not None and r["strength"] is not None]
    within = sum(abs(r["strength"] - c["strength"]) <= 0.2 * abs(c["strength"]) for c, r in with_s)
    out += ["", f"Hidden effects: {len(effects)} ran; named right (kind and place) {named} "
                f"({100 * named / max(1, len(effects)):.0f} %); closed to at most 1.5 times the noise floor {closed} "
                f"({100 * closed / max(1, len(effects)):.0f} %); strength within 20 % {within} of {len(with_s)} where the "
                f"family found has the hidden effect's strength. Nulls: {sum(r['right'] for c, r in nulls)} of {len(nulls)} "
                f"accept nothing; effects these tests do not show: {sum(r['right'] for c, r in unseen)} of {len(unseen)} accept "
                f"nothing. Wall time per diagnosis: at most {max([r['wall'] for c, r in ran] or [0]):.0f} s."]
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", default=str(ROOT / "build" / "release" / "apps"))
    ap.add_argument("--work", default="/tmp/thorlx_zoo")
    ap.add_argument("--only", default="")
    ap.add_argument("--seed", type=int, default=24)
    ap.add_argument("--markdown", default="")
    ap.add_argument("--list", action="store_true")
    ap.add_argument("--max-effects", type=int, default=2)
    ap.add_argument("--retable", action="store_true",
                    help="rebuild the table from WORK's finished cases (their diagnosis.json and wall times) without running")
    a = ap.parse_args()
    all_cases = cases(random.Random(a.seed))
    if a.list:
        for c in all_cases:
            print(f"{c['name']:28s} {c['cls']:16s} {c['note']}")
        return 0
    chosen = all_cases
    if a.only:
        names = a.only.split(",")
        unknown = [n for n in names if n not in {c["name"] for c in all_cases}]
        if unknown:
            sys.exit(f"effect_zoo: no case {', '.join(unknown)} (--list shows them)")
        chosen = [c for c in all_cases if c["name"] in names]
    bin_dir = pathlib.Path(a.bin)
    for tool in ("thorlx-synth", "thorlx-diagnose"):
        if not (bin_dir / tool).exists():
            sys.exit(f"effect_zoo: {bin_dir / tool} not found (build first, or give --bin)")
    work = pathlib.Path(a.work)
    if a.retable:
        walls = {r["name"]: r.get("wall", 0) for r in json.loads((work / "rows.json").read_text())}
        rows = [(c, judge(c, work / c["name"], walls[c["name"]])) for c in chosen
                if c["name"] in walls and (work / c["name"] / "diagnosis" / "diagnosis.json").exists()]
        if a.markdown:
            write_markdown(a, rows, len(all_cases))
        print(table(rows))
        return 0
    rows = []
    for i, c in enumerate(chosen):
        print(f"[{i + 1}/{len(chosen)}] {c['name']}: {c['note']}", flush=True)
        r = run_case(c, bin_dir, work, a.seed + i, a.max_effects)
        rows.append((c, r))
        print("   " + (f"accepted {', '.join(r['accepted']) or 'nothing'}; right {r['right']}; "
                       f"{r['base_floor']:.1f} -> {r['floor']:.2f} x floor; {r['wall']:.0f} s" if r["ran"] else r["why"]),
              flush=True)
        # Kept beside the rows of earlier runs into the same WORK (other cases), for --retable.
        earlier = json.loads((work / "rows.json").read_text()) if (work / "rows.json").exists() else []
        mine = {c["name"] for c, _ in rows}
        (work / "rows.json").write_text(json.dumps([r for r in earlier if r["name"] not in mine] +
                                                   [dict(name=c["name"], **r) for c, r in rows], indent=1, default=str))
        if a.markdown:  # after every case: a long run stopped early still leaves its table
            write_markdown(a, rows, len(all_cases))
    md = table(rows)
    if a.markdown:
        write_markdown(a, rows, len(all_cases))
    else:
        print(md)
    return 0 if all(r["ran"] for c, r in rows) else 1


def write_markdown(a, rows, n_cases):
    """The heading (how the cases were made, the goals), then the table."""
    head = ["# The effect zoo", "",
            f"Generated by `scripts/effect_zoo.py` (seed {a.seed}) on {time.strftime('%Y-%m-%d')}: {len(rows)} of "
            f"{n_cases} cases" + (f" (`--only {a.only}`)" if a.only else "") + ". Each case: thorlx-synth "
            "(1 % noise, CFC 60, three base parameters 2-5 % off), then `thorlx-diagnose --threads 2 --no-excite "
            f"--max-effects {a.max_effects}` "
            "with the bundled model. *Named right*: an accepted effect of the hidden kind at its place (for several "
            "at once: one of them); for a null: nothing accepted. *Floor ×*: the cost over the noise floor the "
            "diagnosis read from the data, base fit → final. Goals (issue 24): 90 % named right, 80 % closed to "
            "1.5 times the floor or less, strengths within 20 %, every null accepts nothing, 120 s a diagnosis.", ""]
    pathlib.Path(a.markdown).write_text("\n".join(head) + table(rows) + "\n")


if __name__ == "__main__":
    sys.exit(main())
