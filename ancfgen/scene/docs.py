"""docs/scenes.md, generated: every key of a scene (ancfgen.scene.schema and the joint kinds of
ancfgen.scene.joints, as declared), every element variant (ancfgen.kernels.variants), and the text around
them (the blocks below: what is not schema -- how a moment does work, the results folder, sweeps).
``ancfgen docs`` writes the page, ``ancfgen docs --check`` fails when the committed one is stale.
"""

from __future__ import annotations

import difflib
from collections.abc import Callable, Iterable
from pathlib import Path

from ancfgen.kernels.variants import available_variants, variant_info
from ancfgen.model.mesh import LINE_SUPPORTS, frame_along_x, support_coordinates
from ancfgen.model.surface import is_surface
from ancfgen.model.volume import is_solid
from ancfgen.scene.joints import PROFILES, kinds
from ancfgen.scene.keys import NODES, REQUIRED, STRINGS, Choice, Key, Table, alternatives
from ancfgen.scene.schema import (
    BODY_FORMS,
    ELEMENT,
    FIX,
    GEOMETRY,
    INITIAL,
    LOAD,
    LOAD_PROFILES,
    MATERIAL,
    MESH,
    OUTPUT,
    PLATE_SECTION,
    SECTION,
    SENSOR_FORMS,
    SOLVER,
    SUPPORT,
    TOP,
)


def _toml(v) -> str:
    """A default as it would be written in the file."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, tuple | list):
        return "[" + ", ".join(_toml(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{}" if not v else "{ " + ", ".join(f"{k} = {_toml(x)}" for k, x in v.items()) + " }"
    return repr(v)


def _type(k: Key) -> str:
    if k.choice is not None:
        return f"{k.choice.name} table"
    if k.type == NODES:
        return '"all" or list of integers'
    return k.type


def _default(k: Key) -> str:
    if k.default is REQUIRED:
        return "required"
    return "—" if k.default is None else f"`{_toml(k.default)}`"


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def key_table(table: Table) -> str:
    """One markdown table: key, type, default, allowed, unit, meaning."""
    lines = ["| key | type | default | allowed | unit | meaning |", "|---|---|---|---|---|---|"]
    for k in table.keys:
        allowed = k.allowed()
        if k.type == STRINGS and k.choices:
            allowed = "each of " + allowed
        lines.append(f"| `{k.name}` | {_type(k)} | {_default(k)} | {_cell(allowed)} | {k.unit} | "
                     f"{_cell(k.meaning)} |")
    return "\n".join(lines)


def _forms(title: str, forms: Iterable[Table], meaning: str) -> str:
    out = [f"### {title}", "", meaning[0].upper() + meaning[1:] + "." if meaning else ""]
    for form in forms:
        head = f"`{form.when}`: " if form.when else ""
        out += ["", f"{head}{form.meaning}.", "", key_table(form)]
    return "\n".join(out)


def _section(title: str, part: Table | Choice | tuple[Table, ...], meaning: str = "") -> str:
    if isinstance(part, Choice):
        return _forms(title, part.forms.values(), part.meaning)
    if isinstance(part, tuple):
        return _forms(title, part, meaning)
    return "\n".join([f"### {title}", "", f"{part.meaning[0].upper()}{part.meaning[1:]}.", "", key_table(part)])


def _refused(info, law: str) -> str:
    """The note " (not with hypothesis = plane_stress)" for a law that some option values refuse (law_conditions)."""
    subs = [", ".join(f"{k} = {v}" for k, v in sub.items()) for sub, names in info.law_conditions
            if sub and law not in names]
    return f" (not with {'; '.join(subs)})" if subs else ""


def variants_table() -> str:
    """Every element variant: name, title, options (default first), laws, nodal vectors, components, terms."""
    lines = [("| variant | title | options (the first value is the default) | material laws (`[material] law`) | "
              "nodal vectors | components | energy terms (quadrature keys) |"), "|---|---|---|---|---|---|---|"]
    for name in available_variants():
        info = variant_info(name)
        options = "; ".join(f"`{k}`: " + ", ".join(f"`{v}`" for v in vs) for k, vs in info.options.items()) or "—"
        laws = ", ".join(f"`{law}`" + _refused(info, law) for law in info.laws) or "—"
        lines.append(f"| [`{name}`](elements/{name}.md) | {_cell(info.title)} | {options} | {laws} | "
                     f"{', '.join(info.vector_names)} | {', '.join(info.components)} | "
                     f"{', '.join(info.term_names())} |")
    return "\n".join(lines)


def supports_table() -> str:
    """What ``[[fix]] kind`` holds on every line variant, at a node of a line along global x
    (ancfgen.model.mesh.support_coordinates)."""
    lines = [f"| variant | {' | '.join(f'`{k}`' for k in LINE_SUPPORTS)} |", "|---|" + "---|" * len(LINE_SUPPORTS)]
    for name in available_variants():
        info = variant_info(name)
        if is_surface(info) or is_solid(info):
            continue
        cells = [", ".join(f"{v}.{info.components[i]}" for v, i in support_coordinates(info, frame_along_x(info), k))
                 for k in LINE_SUPPORTS]
        lines.append(f"| `{name}` | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _key(table: Table, name: str) -> str:
    """`name` (its allowed values and default), for the text."""
    k = table.key(name)
    facts = [f for f in (k.allowed(), f"default {_toml(k.default)}" if k.default not in (REQUIRED, None) else "")
             if f]
    return f"`{name}`" + (f" ({', '.join(facts)})" if facts else "")


def render_scenes_page() -> str:
    """docs/scenes.md from the schema: the tables of SCHEMA, every variant with its options and laws, and
    the joint kinds."""
    dynamic = SOLVER.forms["dynamic"]
    joints = kinds()
    joint_forms = [f for cls in joints.values() for f in cls.forms]
    parts = [
        INTRO,
        "## Schema",
        SCHEMA_NOTE,
        _section("Top level", TOP),
        _section("`[geometry]`", GEOMETRY),
        _section("`[mesh]`", MESH),
        _section("`[element]`", ELEMENT),
        "#### Element variants\n\n" + variants_table(),
        _section("`[material]`", MATERIAL),
        _forms("`[section]`", [*SECTION.forms.values(), PLATE_SECTION], SECTION.meaning),
        _section("`[[fix]]`", FIX),
        FIX_TEXT + supports_table(),
        _section("`[[support]]`", SUPPORT),
        _section("`[[load]]`", LOAD),
        LOADS_TEXT,
        "#### Load profiles\n\n" + LOAD_PROFILES.meaning[0].upper() + LOAD_PROFILES.meaning[1:] + ".\n\n"
        + "\n\n".join(f"`{f.when}`: f(t) = {f.meaning}.\n\n{key_table(f)}" for f in LOAD_PROFILES.forms.values()),
        SURFACES_TEXT,
        SOLIDS_TEXT,
        _section("`[[sensor]]`", SENSOR_FORMS, "what a run reports (array of tables)"),
        ROTATION_TEXT,
        _section("`[initial]`", INITIAL),
        _section("`[output]`", OUTPUT),
        "### Analyses: `[solver]`\n\n" + ANALYSES_TEXT.strip().format(
            kinds=alternatives(SOLVER.forms), default=_toml(SOLVER.default), output_every=_key(dynamic, "output_every")),
        "\n\n".join(f"`{f.when}`: {f.meaning}.\n\n{key_table(f)}" for f in SOLVER.forms.values()),
        "### Joints: `[[joint]]`\n\n" + JOINTS_TEXT.strip(),
        "\n\n".join(f"`{f.when}`: {f.meaning}.\n\n{key_table(f)}" for f in joint_forms),
        "#### Profiles\n\n" + PROFILES.meaning[0].upper() + PROFILES.meaning[1:] + "; a profile is a table "
        "with its `kind`, e.g. `angle = { kind = \"spin_up\", omega_s = 6.0, T_s = 15.0 }`.\n\n"
        + "\n\n".join(f"`{f.when}`: f(t) = {f.meaning}.\n\n{key_table(f)}" for f in PROFILES.forms.values()),
        BODY_JOINTS_TEXT,
        _section("Rigid bodies: `[[body]]`", BODY_FORMS, BODIES_MEANING),
        BODIES_TEXT,
        MOMENT_TEXT,
        RESULTS_TEXT,
        SWEEPS_TEXT,
    ]
    return "\n\n".join(p.strip("\n") for p in parts) + "\n"


def write_scenes_page(path: Path, check: bool = False, log: Callable[[str], object] = print) -> int:
    """Write (or with check=True compare against) docs/scenes.md; returns 1 if it was stale, else 0."""
    text = render_scenes_page()
    old = path.read_text() if path.exists() else None
    if old == text:
        return 0
    if check and old is None:
        log(f"{path}: missing")
    elif check and old is not None:
        diff = difflib.unified_diff(old.splitlines(True), text.splitlines(True), f"committed/{path.name}",
                                    f"schema/{path.name}", n=1)
        log("".join(list(diff)[:80]))
    else:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
        log(f"  wrote {path}")
    return 1


# ---- the text around the tables -------------------------------------------------------------------------------
INTRO = """
# Scenes and results

A scene says what to solve. It is a TOML file (`ancfgen run SCENE.toml`) or the same objects built in Python
(`ancfgen.scene.Scene`, then `ancfgen.study.run.run_scene(scene, out_dir)`). Examples: [`scenes/`](../scenes/).

<!-- generated by `ancfgen docs` from ancfgen/scene (the schema tables and ancfgen/scene/docs.py); do not edit -->
"""

SCHEMA_NOTE = f"""
Every key of a scene file, as the reader declares it (`ancfgen/scene/schema.py`, the joints in
`ancfgen/scene/joints/`). "required" keys must be given; a default of — means no value. Node indices count
from 0; negative indices count from the end (`-1` is the last node). Unknown keys, missing values and
impossible values (a value outside its allowed range, a node out of range, an unknown variant, option, term
or nodal vector) stop with an error that names the file and the key, e.g.
`scenes/x.toml: [material.E] must be {MATERIAL.key("E").allowed()}, got -1.0`; `ancfgen run` then exits with
status 2 and writes nothing.
"""

FIX_TEXT = """
`kind` is a support preset of a line mesh's node (`ancfgen.model.mesh.support_coordinates`, one rule read from
each variant's nodal vectors): with `coordinates` too, both are held (their union, e.g. `kind = "simple"` with
`coordinates = ["r_x.y"]` is a sliding clamp). On a surface, `kind` is refused: hold edges with `[[support]]`.

- `clamp`: a rigid wall. r entirely (with geb2d's theta), the fibres r_y and r_z entirely, and r_x's transverse
  components: the position, the section's orientation and the direction of the beam line are held; r_x's axial
  component, the stretch of the line at the wall, stays free (holding it would fix the axial strain there).
  The fibres are held entirely, lengths too: the section does not contract at the wall, as the bonded face of
  a solid (u = 0 over the section) and as the existing tests clamp the continuum beams. Freeing r_y.y would
  model a wall the section slides along, and leaves beam2d_svq with `transverse = "none"` a zero-energy mode;
  under bending it changes nothing to first order (a field linear across the section carries no Poisson
  contraction linear in y), under an axial load it adds Saint-Venant's end zone of about one height. r_x's
  direction is held on every variant that has it: the cables' only orientation, and beam2d_svq's
  linear shear field cannot see it otherwise (a zero-energy mode); on the continuum beams it also holds the
  shear at the wall node (Euler-Bernoulli's clamp of the line; Timoshenko's leaves r_x free, the difference
  is of the order of the shear deflection). A line off the global axes has r_x held entirely.
- `pin`: a hinge (planar) or ball joint (spatial): r's spatial components (geb2d's theta free). A spatial
  beam with fibres pinned at both ends turns freely about its axis: support one end with `simple`.
  beam2d_svq's default linear shear field has a zero-energy mode when r_x is free at both ends of the
  line (its element page): on pins and rollers take `shear = "direct"`, or hold an r_x.y.
- `simple`: a roller: r's components normal to the line, free to slide along it and to turn; spatial beams
  with r_y and r_z also hold r_y's component along r_z (a fork support: no twist). A simply supported beam is
  `pin` at one end and `simple` at the other (`scenes/simply_supported.toml`). The line (and r_z) must lie
  along global axes there (an error naming the entry otherwise).

On a beam along x:

"""

LOADS_TEXT = """
All loads are scaled together by the load factor of the static solver, from 0 to 1. In a dynamic analysis
each acts at full value from t = 0 (dead loads; a moment follows its node's rotation as below), or times its
`profile` f(t), e.g. `profile = { kind = "ramp", end = 0.5 }` (or a `[load.profile]` table after its
`[[load]]`); a profile in a static or eigen scene is an error. The integrator reads f at the end of each step:
a profile that jumps inside a step (a step, a sine's start, a switch-off) is felt from the end of that step,
an impulse error of at most |Δf| F h (first order in h; land the jump on a step time to avoid it). Gravity with
a profile does work (booked in `W_loads`) instead of having a potential.
"""

ROTATION_TEXT = """
A sensor with `quantity = "rotation"` reports a beam node's rotation from the reference, read off its nodal
gradients (ancfgen.model.rotation): in a planar scene the angle (rad, counter-clockwise) from the reference
slope r_x to r_x (r_y without r_x; the coordinate theta of a geometrically exact beam) and its rate ω; in a
spatial one, for nodes with the fibres r_y and r_z, the rotation vector θ n of the polar factor of the node's
frame against the reference frame and the angular velocity, and for a cable (r_x alone) the smallest rotation
turning the tangent, without spin about it. Columns `<name>.angle`, `<name>.omega` (or `<name>.rot_x` ...
`<name>.w_z`) in timeseries.csv, where the planar angle is continued through whole turns; results.json has
`quantity`, `components`, `value` (and `velocity`). A static result gives the principal value of the planar
angle, in (−π, π].

A sensor with `quantity = "section"` reports a beam's section forces and moments (ancfgen.model.readouts): the
force and moment that the part beyond the section exerts on the part before it, in the section's current
frame -- planar `N` (tension positive), `Q`, `M` (counter-clockwise; N, N m); spatial `N`, `Q_y`, `Q_z`,
`M_t`, `M_y`, `M_z` (a spatial cable: `N`, `Q`, `M`, magnitudes). At `node = k` (an element end, any line
variant) they are the equilibrium of the element before the node: its generalized internal forces less its
share of the distributed loads, plus its inertia in a dynamic run -- exact, whatever the element's stresses.
At `at = [s]` (s in m along the reference centre line from node 0; the continuum beams and the cables) they
are the element's stresses integrated over the section, each energy term sampled at its own Gauss stations
and interpolated between them; `docs/studies/section_forces.md` measures both on every line variant (the
fully parameterized beams' stations show their own field: a moment constant per element, no shear force at a
clamp -- read those at nodes). `quantity = "strain"` or `"stress"` at `at = [s, y]` (planar) or `[s, y, z]`
(spatial; y, z in m across the section from the centre line, along its height and width) reports the Green
strain in the reference beam frame (`E_11`, `E_22`, `E_12`, ...) or the Cauchy stress in the frame that
turns with the material there (`S_11` along the deformed fibre, Pa); on a planar cable the fibre's `eps_xx`
or `sigma_xx` = E (eps − y κ). Columns `<name>.<component>` in timeseries.csv (no rates) and `readouts.png`;
results.json has `quantity`, `components`, `value`. Path-dependent laws (j2) read section forces at nodes
only; `scenes/section_forces.toml` is an example.
"""

SURFACES_TEXT = """
### Plates and shells

A surface element (`plate3433`, `plate3443`, `plate3443_shear`) takes a surface `[geometry]` (rectangle,
annulus, cylinder or sphere), `[mesh] elements = [n_x, n_y]` and `[section] thickness`; a beam takes a line, an
arc or a helix, one count and a `shape`. Mixing them is an error naming the key (`[geometry.kind]`, `[mesh.elements]`,
`[section.shape]` or `[section.thickness]`). The surface's parameters u (along the mesh's x) and v (along y)
are lengths from 0 to its sides a and b: a rectangle's a and b; an annulus' inner arc `inner` × angle and its
width `outer` − `inner`; a cylinder's arc `radius` × angle and its `length`; a sphere's equatorial arc
`radius` × angle and its meridian `radius` × (`end` − `polar_hole`) (angles in radians here). A surface closed
in x (angle 360: a full cylinder or sphere zone, an annulus without slit) has no edges x0 and x1. Nodes are
numbered across the shorter side first (a narrow band), along x around a closed surface
(`ancfgen.model.surface`): name a node by `at = [u, v]` rather than by its index; a point `at` must lie on the
surface. The mass and the loads are integrated over the reference surface
(`ancfgen.model.surface`): gravity, a dead `pressure` along the reference normal (or a fixed `direction`), a
dead line load along an `edge`, and forces at nodes (chosen by index or `at`, the nearest node).
Example scenes: `scenes/plate_navier.toml` (Navier's simply supported square plate), `plate_strip.toml` (a
clamped strip under an end line load), `cylinder_pressure.toml` (a pressurized cylindrical patch) and
`plate_modes.toml` (the simply supported plate's modes).
"""

SOLIDS_TEXT = """
### Solids

A solid (`brick8`, `brick27`, `brick3843`) takes a volume `[geometry]` (`box`, or `ring_sector`: a curved bar),
`[mesh] elements = [n_x, n_y, n_z]` and no `[section]` (its geometry is the whole body); mixing them with a
beam's or a surface's is an error naming the key. The volume's parameters u, v, w (along the mesh's x, y, z) run
from 0 to its sides: a box's a, b, c; a ring sector's inner arc `inner` × angle, its `height` and its `width`.
Its faces are x0 (u = 0), x1 (u = a), y0, y1, z0 and z1. `[[support]]` holds a face: `clamp` holds r of its
nodes and, on the ANCF brick, the gradients along the face (the one across it stays free, as the material next to
a clamped face does); `symmetry` keeps the face in its plane (its normal must be along a global axis). Loads: a
dead `kind = "face"` load (a traction per reference area and/or a pressure against the reference outward normal),
gravity, and forces at nodes (by index or `at = [u, v, w]`, the nearest node); sensors read a vector at a point
`at = [u, v, w]`, interpolated. Mass and loads are integrated over the interpolated reference
(`ancfgen.model.volume`). The results hold `solid.vtu` (VTK hexahedra, triquadratic for `brick27`, with the
displacement and the Green strain averaged at the nodes) and a plot of the deformed boundary; eigen analyses
give the frequencies, `modes.vtu` and `modes.png` without mode labels (the classification measures lines and
surfaces). Example: `scenes/solid_cantilever.toml` (a thick cantilever under a large tip shear).
"""

ANALYSES_TEXT = """
The `kind` of `[solver]` is {kinds} (default `{default}`). The static and eigen settings are the fields of
`ancfgen.solvers.static.StaticSettings` (with 0 < `min_step` <= `initial_step` <= `max_step`,
`initial_step` <= 1, `growth` >= 1, `max_iterations` >= 1, positive tolerances), the dynamic ones those of
`ancfgen.solvers.dynamics.DynamicSettings`, read by their type, and {output_every}.

Dynamic and eigen analyses need a mass (`rho` > 0). A static analysis has no joints (use `[[fix]]`), and
`about = "static"` none either (its static solve knows `[[fix]]` only).
"""

JOINTS_TEXT = """
Each `[[joint]]` has a `kind` (one module of `ancfgen/scene/joints/` each); node indices as above. Joints are
for dynamic and eigen analyses. They are built with `ancfgen.model.constraints` and checked when the model is
built: a joint that is redundant with the joints before it or with `[[fix]]` (e.g. a clamp on a node whose
position is already fixed), or that the reference configuration violates at t = 0 (a pin `at` a point away
from its node), stops with an error naming `[joint[i]]`.
"""

BODY_JOINTS_TEXT = """
Body joints name their body by `name`; an unknown name, a `point` or `at` that is not a 2-vector, or a node
out of range is an error naming the key, and a body joint that the initial configuration violates (a
`body_pin` whose point is not on its node) or that repeats another (a `body_clamp` on a node already pinned
to the body, a `prescribe` of a driven theta) stops as above.

The initial velocity must fit the joints: G v0 + ∂g/∂t = 0 at t = 0, and zero on `[[fix]]` coordinates;
otherwise the scene stops with an error naming `[initial]`. A hub turning at a constant rate therefore needs
`[initial] angular_velocity` = its rate and `center` = the hub.
"""

BODIES_MEANING = ("planar rigid bodies (dynamic analyses only; array of tables), each with the coordinates "
                  "(x, y, theta) of its centre of mass and its orientation, and the constant mass matrix "
                  "diag(m, m, J) (`ancfgen.model.rigid.RigidBody2D`, appended after the mesh's coordinates in "
                  "`ancfgen.model.assembly.Assembly`). It has no stiffness: it moves as its joints, loads and "
                  "initial motion say")

BODIES_TEXT = """
Gravity loads act on each body with m g on its x and y (and enter `V_gravity`); the `[initial]` rigid motion
gives each body v = v0 + ω × (x − c) and θ' = ω. A body sensor (`[[sensor]] name = "crank", body = "crank"`)
writes the columns `<name>.x`, `<name>.y`, `<name>.theta` (rad, continuous: not wrapped to ±π) and
`<name>.vx`, `<name>.vy`, `<name>.vtheta` to `timeseries.csv`, and `results.json` holds its `value`
(x, y, theta), `displacement` and `velocity`. `results.json` also lists every body under `bodies` (mass,
inertia, last `value` and `velocity`). The VTU frames hold the ANCF centre line only; `shape.png` and
`trajectory.png` draw each body as a segment of its length through its centre of mass (a dot for a body
without a length) with its name.

Rigid bodies need a dynamic analysis: a static scene holds coordinates with `[[fix]]` only, which cannot
hold a body, and a free body has no equilibrium (its stiffness is zero), so a static or eigen scene with a
`[[body]]` stops with an error naming `[body]` (the eigen analysis handles the ANCF mesh only). Example:
[`scenes/slider_crank.toml`](../scenes/slider_crank.toml), the flexible slider-crank of
`ancfgen.model.mechanisms.slider_crank` (tests/test_scene_bodies.py checks that both give the same slider
position).
"""

MOMENT_TEXT = """
### How a moment does work on an ANCF node

ANCF nodes have no rotation coordinate. A planar moment M acts on the orientation of one of the node's
gradient vectors v (the slope r_x for a cable; r_x or r_y for the fully-parameterized beam), whose angle is
theta = atan2(v_2, v_1). Its virtual work M delta(theta), with delta(theta) = (v x delta v) / |v|², gives the
generalized force M (-v_2, v_1) / |v|² on the two coordinates of v. It follows the node's rotation (so a
moment of 2 pi EI / L rolls a cantilever into a full circle), is conservative (potential -M theta), and its
Jacobian enters the Newton tangent. Both are derived in `symbolic/loads.py` and emitted to `generated/loads.py`.

A spatial moment `value = [Mx, My, Mz]` (fixed in space) does virtual work M · δφ through the virtual rotation
of the node's frame of gradients a_i (r_x, r_y, r_z on beam3243; r_y, r_z on beam3333): the least-squares fit
of a rigid rotation to the frame's motion, δφ = G⁻¹ Σ a_i × δa_i with G = Σ (|a_i|² I − a_i a_iᵀ), exact for
rigid rotations of any frame, strained or not (½ Σ a_i × δa_i on an orthonormal one). Its generalized forces
(G⁻¹ M) × a_i carry exactly M as the moment of a rigid virtual rotation, which is what a section sensor at
the node reads. A cable (cable3d, r_x alone) takes δφ = (r_x × δr_x)/|r_x|²: it has no torsion and refuses a
moment with a part along its tangent. A moment fixed in space is not conservative under large rotations, so
the Jacobian is not symmetric. It has no compiled kernel yet: a dynamic run with one takes the Python step.

The geometrically exact beams (`geb2d`, `geb2d_quadratic`) do have one: their nodal vector `r` has the
components x, y, theta. A moment is then the constant generalized force M on theta (give no `vector`, or
`vector = "r"`); `[[fix]] coordinates = ["r"]` (or `kind = "clamp"`) clamps a node (x, y and theta),
`["r.x", "r.y"]` (`kind = "pin"`) pins it, and
`r.theta` is a component for fixes, prescriptions and sensors. Forces and gravity act on x and y.
"""

RESULTS_TEXT = """
## Results folder

`ancfgen run` writes into `--out FOLDER` (anywhere), else the scene's `[output] folder` (a relative path inside
the working directory: no absolute path, no `..`), else `results/<name>` (the `name` is one path component: no
`/`, `\\` or `..`). A results folder that is a file or cannot be made is an error before anything runs (exit
status 2), as is a scene file that is missing, unreadable, a folder, not text or not TOML, a number that is NaN
or infinite (`must be finite`), and a mesh whose memory estimate (the element coordinates and the tangent's
storage, about 80 bytes per entry of the element tangents: `Scene.memory`) exceeds the machine's physical memory
or `[mesh] max_memory` (GB).

### Every run: status and reason

Whatever happens once the model is built, `results.json` is written (whole: a temporary file renamed) with

| key | content |
|---|---|
| `status` | `converged`; `not_converged` (the solver stopped early); `interrupted` (Ctrl-C or SIGTERM); `failed` (an error during the run) |
| `reason` | the solver's message; for `interrupted` and `failed`, what stopped the run and what it was doing (`Ctrl-C while solving (the dynamic analysis)`, `... while writing the plots`, `MemoryError: ... while building the model`) |
| `files.plots` | the PNGs this run wrote (an interrupted or failed run: those that exist) |

A static run records the last converged `load_factor`, a dynamic run the last time `t` with everything else of
its last state (below) and the plots of the rows written; a run stopped while building the model records the
scene, source, analysis, status and reason alone. `ancfgen run` exits with status 0 (converged), 1
(not_converged), 2 (bad input: nothing is run or written), 3 (failed; the traceback on stderr), 130
(interrupted by Ctrl-C) or 143 (SIGTERM).

### Static analysis

`results.json`:

| key | content |
|---|---|
| `scene`, `source` | scene name and file |
| `analysis` | `"static"`, `"dynamic"` or `"eigen"` |
| `element` | variant, options, material law (`law`, null for a variant without one), Gauss points per term, kernel strategy, specialization |
| `elements`, `dofs` | number of elements; total (mesh and rigid bodies) and free DOFs, and constraint rows (joints) |
| `solver` | `converged`, `message`, reached `load_factor`, accepted and rejected steps, Newton iterations, seconds, and per step: load factor, iterations, final residual norm and increment |
| `strain_energy` | at the final state (J) |
| `sensors` | per sensor: node (or `at`, a surface point), vector, `value` and `displacement` (value minus reference); a readout (rotation, section, strain, stress): node or `at`, `quantity`, `components` and `value` |
| `coordinates` | final nodal coordinates, `values[node][vector][component]`, vectors named in `node_vectors` |
| `stresses` | the largest `axial` and `shear` stress (`value`, `element`, parametric `xi`, deformed `position`), sampled at 3 Gauss points along each element and at the section's faces and centre (`ancfgen.post.stresses.stress_summary`): cables E (eps - y kappa) at y = ±half depth (no shear); planar continuum beams S_11 and \\|S_12\\| (2nd Piola-Kirchhoff, section frame); spatial beams Publication II's E E_xx and \\|(S_xy, S_xz)\\| (parabolic transverse shear plus torsion) |

`shape.png`: the reference and deformed centre lines, interpolated with the element's shape functions; a
surface: the deformed surface in 3D (true scale, interpolated on a 6 × 6 sub-grid per element) coloured by the
size of its displacement, and the reference mesh, faint.

A surface also writes `surface.vtu` (named in `results.json` under `files`): the elements as VTK quadrilaterals
(VTK_QUAD, the 4 corner nodes) on the deformed nodes, with point data `displacement` and the strains at the
nodes, 3 × 3 tensors (9 components, row by row) in the global axes of the reference: `membrane_strain` and
`curvature` (the change of curvature; the strain at height z is membrane_strain − z curvature) for `plate3433`,
`green_strain` of the mid-surface for `plate3443`, from the variants' definitions evaluated with their shape
functions at the element corners and averaged over the elements at a node (`ancfgen.post.surfaces`). Surfaces
have no `stresses` summary.

When the solver stops early, `converged` is false, the message says where and why, and every value is that
of the last converged load step (never a NaN); `ancfgen run` exits with status 1.

### Dynamic analysis

Written as the run goes, so that an interrupted run (Ctrl-C: `ancfgen run` writes what it has, `results.json`
with status `interrupted`, and exits with status 130) or a failed one (the step size fell below `h_min`, or an
error) keeps every step it computed:

`timeseries.csv`: one header line, then a row at t = 0, every `output_every` steps, and at the last computed
step; each row is flushed when written. Columns (SI units):

| column | content |
|---|---|
| `step` | accepted steps so far |
| `t` | time (s) |
| `h` | size of the step that reached t (s; 0 in the first row) |
| `iterations` | Newton iterations of that step |
| `<sensor>.x`, `<sensor>.y` | the sensor's nodal vector (position for `r`, slope for `r_x`, ...) |
| `<sensor>.vx`, `<sensor>.vy` | its time derivative |
| `<sensor>.x`, `.y`, `.theta`, `.vx`, `.vy`, `.vtheta` | a body sensor: the body's coordinates (theta in rad) and their time derivatives |
| `<sensor>.angle`, `.omega`, `<sensor>.N`, `.M`, `<sensor>.S_11`, ... | a readout's components (a rotation's with its rates) |
| `E_kin` | kinetic energy v^T M v / 2 (J) |
| `E_strain` | strain energy (J) |
| `V_gravity` | potential of the gravity load, −f_g · (q − q_0) (J) |
| `W_loads` | work of the other applied loads since t = 0 (J) |
| `W_joints` | work of the joints' reaction forces −G^T λ since t = 0 (J): the energy a rheonomic joint puts in; about 0 for fixed joints |
| `W_damping` | work of the Rayleigh damping forces −D v since t = 0 (J, <= 0; 0 without damping) |
| `D_plastic` | plastic work of the committed steps of a plastic law (`j2`) since t = 0 (J; 0 for elastic laws); E_strain is then the stored energy |
| `E_total` | E_kin + E_strain + V_gravity − W_loads − W_joints − W_damping + D_plastic: kinetic plus strain energy minus the work of all non-elastic forces; constant for the exact solution, so its change is the integrator's energy error (numerical dissipation for rho_inf < 1) |
| `violation` | max \\|g(q, t)\\| over the joints' constraint rows (m for positions) |

The energies are kept by `ancfgen.model.energy.EnergyAccount`. The work of constant forces is f · (q − q_0),
exact; the work of nodal moments, of the joints and of the damping is summed every step (not only every row)
by the trapezoidal rule in the displacement, (f_n + f_{n+1}) · (q_{n+1} − q_n) / 2.

The energy monitor (`[solver] energy_tolerance`, `ancfgen.solvers.dynamics.EnergyMonitor`) reads this balance
after every converged step, before the step is accepted: a converged Newton iteration does not make a sound
run (at rho_inf = 1 a flexible model can pump energy into its high-frequency modes until it blows up while
every step converges). E_total only falls by the scheme's dissipation (rho_inf < 1), so the check is one-sided:
when E_total(t) − E_total(0) exceeds `energy_tolerance` times S(t), the largest energy in play so far
(E_kin + E_strain + \\|V_gravity\\| + \\|W_loads\\| + \\|W_joints\\| + \\|W_damping\\|, over every step), the step is rejected and the
run stops with status `failed` (exit status 3): `reason` names the time, the growth and S; the rows up to the
last accepted state are kept and `results.json` holds its `t` and the solver's statistics. The default 0.1 lies
far above the drift of the example scenes (at most 2e-6 of S) and far below a blow-up.

`timeseries.pvd` and `vtu/frame_NNNNNN.vtu`: a ParaView time series (open the `.pvd`). Each frame is a VTK
XML unstructured grid (ASCII) holding one polyline through the centre line, interpolated with the element's
shape functions (12 points per element), with point data `displacement` and `velocity` (3 components, z = 0);
a surface's frames are its quadrilaterals, as `surface.vtu` above, with `velocity` too. One frame every
`vtu_every` rows and the last state. The collection is rewritten after each frame.

At the end, `results.json`:

| key | content |
|---|---|
| `scene`, `source`, `analysis`, `element`, `elements`, `dofs` | as for static |
| `solver` | `converged`, `message`, reached `t_end`, accepted and rejected steps, Newton iterations, factorizations, seconds; `compiled_step` (the Newton loop of each step ran in C; when false, `python_step_reason` says why); `h`, `rho_inf`, `scheme`, `newton`; `energy`: the monitor's `tolerance`, `initial` E_total (J), `growth` E_total − E_total(0) and `scale` S at the last state (J), `max_relative_growth` (the largest (E_total − E_total(0)) / S over the steps) and `t_max_growth` (when), and `exceeded` (the rejected step's numbers) when it stopped the run |
| `t`, `energies` | the last time and its energy columns |
| `max_violation` | largest `violation` over the rows |
| `sensors` | per sensor: node, vector, `value`, `displacement`, `velocity` at the last time (a body sensor: `body`, and (x, y, theta) for each; a readout: `quantity`, `components`, `value`, and a rotation's `velocity`) |
| `bodies` | per rigid body: `mass`, `inertia`, and its `value` (x, y, theta) and `velocity` at the last time |
| `joints` | per joint: its constraint rows' labels and their multipliers λ at the last time |
| `coordinates`, `velocities` | last nodal coordinates and velocities, layout as for static |
| `files` | the time series file and its number of rows, the `.pvd` and its number of frames |

and, unless `plot = false`: `shape.png` (reference and last shape), `trajectory.png` (the paths of the
position sensors in the plane, and every sensor component over time; a surface: the components alone),
`readouts.png` (the section, strain and stress sensors over time, one panel each) and `energy.png` (the energy
columns over time, and the relative change of `E_total`).

`ancfgen run` exits with status 0 when the run reached `t_end`, 1 when it stopped early (the message says
where and why), 2 for a scene error, 3 for an error during the run, 130 when interrupted. An interrupted or
failed run writes the same `results.json` from its last recorded state (`solver` then holds `converged` false,
the `t_end` and `steps` reached; the full statistics when the energy monitor stopped it), with `status` and
`reason`.

### Eigen analysis

`results.json`: the common keys, `solver` (`converged`, `message`, seconds, `about`, `modes`), `static` (the
static solve's statistics, for `about = "static"`), `frequencies` (Hz, ascending), `omegas` (rad/s; a negative
value is an unstable mode, ω = −sqrt(\\|λ\\|)), `omega_max` and `frequency_max` (the highest natural frequency of
the discrete model), `spread` (omega_max / the lowest non-zero ω), `shapes` (mass-normalized mode shapes,
`values[mode][node][vector][component]`), `classification` (per mode: `label`, `fractions`, `spurious`,
`slope_free`; below), and `coordinates` (the configuration linearized about). `modes.png`:
the first six mode shapes drawn on that configuration, scaled to 10 % of the beam's length (a surface: in 3D,
to 10 % of its longer side), each titled with its frequency and label. A surface also writes `modes.vtu`: its
quadrilaterals on that configuration with point data `mode_1`, `mode_2`, ... (the position part of each
mass-normalized shape at the nodes). `ancfgen run` prints one line per mode: frequency, label, the dominant
fraction and why it is spurious, if it is.

**Mode labels** (`ancfgen.post.modes`, where the formulas are). A mode's displacement field is split, at Gauss
points along the centre line or mid-surface and in the frame of the configuration, into mass-weighted squares
(kinetic-energy shares; without shear they add up to the mode's kinetic energy): `axial` (a surface:
`membrane`) the motion along the tangents; `bending` the motion along a normal plus the section turning with the
centre line; `shear` the section's tilt relative to the centre line's rotation (from r_y, r_z; of a
geometrically exact beam, from theta); `torsion` the section's rotation about the axis; `cross_section` (a
surface: `thickness`) the stretch and distortion of the section vectors. A spatial line's are per plane:
`bending_y` deflects along r_y (in the plane of r_x and r_y), `bending_z` along r_z, likewise `shear_y`,
`shear_z`; a spatial cable, which has no section vectors, names its planes by the global z made normal to the
axis. `fractions` are these measures over their sum, and the `label` the largest, except `rigid`: |λ| <= 1e-15
λ_max and the shape within 1e-4 (mass norm) of the span of the configuration's rigid translations and
rotations. `spurious` is `"zero-energy"` for |λ| <= 1e-15 λ_max without being rigid (a jointed mechanism's free
motion counts too), `"slope-only"` when the shape with its gradient vectors along the line or surface (r_x; a
plate's r_x, r_y) set to zero keeps less than a quarter of the kinetic energy (`slope_free` < 0.25: the slopes
move, the nodes barely; beam2d_svq's mesh-dependent mode between bending modes 3 and 4 at h/L = 0.25), else
null.
"""

SWEEPS_TEXT = """
## Sweeps

`ancfgen sweep SCENE.toml --vary KEY=V1,V2,... [--vary KEY2=...] [--scheduler S] [--out DIR]` runs the scene
once for every combination of the values (the cartesian product; the first `--vary` varies slowest):

```
ancfgen sweep scenes/cantilever.toml --vary mesh.elements=4,8,16 --vary material.E=2.07e11,1e12
```

- `KEY` is a dotted path into the scene file: tables by name, arrays by a 0-based index (`load.0.value`,
  `fix.0.node`, `load.0.value.1` for one component, `element.options.axial_strain`). The key must be set in
  the file (defaults are not keys: add the key with its base value first); an unknown key or index stops
  with an error naming it and the file, before anything runs.
- Values are read as TOML values: `8` an integer, `2.07e11` a float, `true` a boolean, `"biot"` or bare
  `biot` a string, `[0.0, -1e5]` an array (`--vary "load.0.value=[0,-1e5],[0,-2e5]"`).
- Each case is validated and run like `ancfgen run` into `DIR/<n>-<key>=<value>_.../` (`results.json` and the
  plots, plus `run.log`, the case's log); `DIR` defaults to `results/<scene file>_sweep`. A case whose values
  are invalid (a scene error), that does not converge or that raises is a row of the table with its message;
  the others go on. Exit status: 0 when every case converged, 1 otherwise, 2 for a bad `--vary` or scene.
- `DIR/summary.csv` (full precision) and `DIR/summary.md`: one row per case with the varied values,
  `converged`, `wall_seconds` (the case's whole run), the solver's effort from `results.json` (`load_factor`
  or `t_end`, `newton_iterations`, steps, `seconds`), the analysis' scalars (`strain_energy`; `E_kin`,
  `E_strain`, `E_total`, `max_violation`; `f1`... and `frequency_max`), each sensor's value by component
  (`tip.x`, `tip.y`; a body's `.theta`) and the message.
- `--scheduler`: `local` (default) starts a Dask cluster on this machine with one single-threaded worker
  process per core (at most one per case); an address (`tcp://host:8786`) uses a running Dask scheduler, whose
  workers must have ancfgen installed and see `DIR`; `serial` runs the cases one by one in this process (also
  the fallback, with a note, when Dask is not installed: `python -m pip install -e '.[scale]'`). Progress is
  printed as cases finish.
"""
