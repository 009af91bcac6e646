"""Results of dynamic and eigen runs: the time series as it is computed, ParaView frames, plots.

Dynamic runs (formats in docs/scenes.md):

- ``timeseries.csv``: one header line, then one row every ``output_every`` steps (and the first and last
  state), flushed as it is written, so an interrupted or failed run keeps every row it computed; a sensor
  gives its nodal vector and its velocity, a body sensor the body's (x, y, theta) and their rates;
- ``timeseries.pvd`` + ``vtu/frame_NNNNNN.vtu``: the centre line as a VTK polyline with point data
  displacement and velocity (a surface: its elements as VTK quadrilaterals on the nodes, with the strains too,
  ancfgen.post.surfaces; a solid: its hexahedra, ancfgen.post.solids), one frame every ``vtu_every`` rows; the .pvd collection is rewritten after every
  frame, so ParaView opens a partial run too;
- at the end, ``trajectory.png`` (sensor paths and components over time; rigid bodies drawn as segments)
  and ``energy.png``.

The energy columns E_kin, E_strain, V_gravity, W_loads, W_joints, W_damping, E_total and the joints'
violation come from ancfgen.model.energy (their formulas are there), fed every step.

VTU is written here as plain XML (ASCII) rather than through meshio: one polyline or a set of cells
per frame needs a dozen lines of XML, and the runtime keeps no dependency for it (the tests read the files back
with meshio).
"""

from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING
from xml.sax.saxutils import quoteattr

import numpy as np

from ancfgen.model.energy import COLUMNS as ENERGY_COLUMNS
from ancfgen.model.energy import EnergyAccount
from ancfgen.model.readouts import READOUT_QUANTITIES
from ancfgen.model.rotation import NodeRotation
from ancfgen.model.surface import SurfaceMesh
from ancfgen.model.volume import VolumeMesh
from ancfgen.scene.build import SensorMap

if TYPE_CHECKING:
    from ancfgen.scene.build import Model
    from ancfgen.solvers.dynamics import DynamicResult, State, StepInfo
    from ancfgen.solvers.eigen import Modes


def read_timeseries(path: str | Path) -> dict[str, np.ndarray]:
    """The columns of a timeseries.csv by name (the format documented above)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {name: np.array([float(r[i]) for r in rows[1:]]) for i, name in enumerate(rows[0])}

MAX_FRAMES = 200  # default number of VTU frames of a run


def default_vtu_every(t_end: float, h: float, output_every: int, frames: int = MAX_FRAMES) -> int:
    """Rows between VTU frames so that a run at constant h writes at most about ``frames`` frames."""
    rows = math.ceil(t_end / h / output_every)
    return max(1, math.ceil(rows / frames))


# ---- VTK XML -------------------------------------------------------------------------------------------
def _floats(a: np.ndarray) -> str:
    return " ".join(f"{x:.10g}" for x in np.asarray(a, float).ravel())


def _as3d(a: np.ndarray) -> np.ndarray:
    a = np.asarray(a, float)
    return np.hstack([a, np.zeros((len(a), 3 - a.shape[1]))]) if a.shape[1] < 3 else a


VTK_POLY_LINE, VTK_QUAD = 4, 9  # VTK cell types


def write_vtu(path: Path, points: np.ndarray, point_data: dict[str, np.ndarray],
              cells: np.ndarray | None = None, cell_type: int = VTK_QUAD) -> None:
    """One polyline through ``points`` (n x 2 or n x 3), or the ``cells`` (n_cells x k point indices in VTK's
    order for ``cell_type``: the quadrilaterals of a surface, counter-clockwise, VTK_QUAD; the hexahedra of a
    solid, ancfgen.post.solids), with point data: vectors (n x 2 or n x 3) or tensors (n x 3 x 3, written as 9
    components, row by row)."""
    pts = _as3d(points)
    n = len(pts)
    if cells is None:
        connectivity, offsets, types = np.arange(n), np.array([n]), [VTK_POLY_LINE]
    else:
        k = np.shape(cells)[1]
        connectivity, offsets, types = np.ravel(cells), k * np.arange(1, len(cells) + 1), [cell_type] * len(cells)
    columns = {name: values.reshape(n, 9) if np.ndim(values) == 3 else _as3d(values)
               for name, values in point_data.items()}
    arrays = "\n".join(
        f'        <DataArray type="Float64" Name={quoteattr(name)} NumberOfComponents="{v.shape[1]}" '
        f'format="ascii">\n          {_floats(v)}\n        </DataArray>' for name, v in columns.items())
    path.write_text(f"""<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">
  <UnstructuredGrid>
    <Piece NumberOfPoints="{n}" NumberOfCells="{len(types)}">
      <Points>
        <DataArray type="Float64" NumberOfComponents="3" format="ascii">
          {_floats(pts)}
        </DataArray>
      </Points>
      <Cells>
        <DataArray type="Int64" Name="connectivity" format="ascii">
          {" ".join(map(str, connectivity))}
        </DataArray>
        <DataArray type="Int64" Name="offsets" format="ascii">
          {" ".join(map(str, offsets))}
        </DataArray>
        <DataArray type="UInt8" Name="types" format="ascii">
          {" ".join(map(str, types))}
        </DataArray>
      </Cells>
      <PointData Vectors="displacement">
{arrays}
      </PointData>
    </Piece>
  </UnstructuredGrid>
</VTKFile>
""")


def write_pvd(path: Path, frames: list[tuple[float, str]]) -> None:
    """The collection ParaView opens as a time series: (time, file relative to the .pvd) per frame."""
    items = "\n".join(f'    <DataSet timestep="{t:.12g}" part="0" file={quoteattr(f)}/>' for t, f in frames)
    tmp = path.with_suffix(".pvd.tmp")
    tmp.write_text(f"""<?xml version="1.0"?>
<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">
  <Collection>
{items}
  </Collection>
</VTKFile>
""")
    tmp.replace(path)  # never a half-written collection


# ---- the dynamic time series ---------------------------------------------------------------------------
@dataclass
class _Last:
    t: float
    q: np.ndarray
    v: np.ndarray
    qdd: np.ndarray
    lam: np.ndarray
    h: float
    iterations: int


class TimeSeries:
    """The ``record`` hook of ancfgen.solvers.dynamics.integrate (call it every step): feeds the energy
    account every step (or reads it, when the integrator books it: ``booked``), writes a CSV row every
    ``output_every`` steps and a VTU frame every ``vtu_every`` rows.
    ``finish(result)`` writes the last state (if not written yet) and closes the files."""

    def __init__(self, model: Model, account: EnergyAccount, out_dir: Path, output_every: int = 1,
                 vtu_every: int | None = None, booked: bool = False):
        """Open ``out_dir/timeseries.csv`` and write its header (and make ``vtu/`` when frames are written).
        ``booked``: the integrator books the account (``integrate(..., account=account)``, its energy monitor);
        ``record`` then only reads it."""
        from ancfgen.post.plots import centre_line

        self.model, self.account, self.out_dir, self.booked = model, account, Path(out_dir), booked
        self.every, self.vtu_every = output_every, vtu_every
        mesh = model.mesh
        self.solid = isinstance(mesh, VolumeMesh)  # frames of hexahedra, no centre line
        self.surface = isinstance(mesh, SurfaceMesh) or self.solid  # frames of cells, no centre line
        self.ref_line = None if self.surface else centre_line(model, mesh.e_ref)
        self.columns = ["step", "t", "h", "iterations"]
        for sn in model.scene.sensors:  # a body's (x, y, theta), a vector's components, or a node's rotation
            read = model.sensor_maps[sn.name]
            if not isinstance(read, SensorMap):  # a readout: its components and their rates
                self.columns += [f"{sn.name}.{c}" for c in (*read.components, *read.rate_components)]
                continue
            comps: Sequence[str] = ("x", "y", "theta") if sn.body is not None else mesh.element.components
            self.columns += [f"{sn.name}.{c}" for c in comps] + [f"{sn.name}.v{c}" for c in comps]
        self.angles: dict[str, float] = {}  # the last planar rotation written, per sensor (unwrapped)
        self.columns += [*ENERGY_COLUMNS, "violation"]
        self.rows: list[list[float]] = []
        self.steps = 0
        self.last: _Last | None = None
        self.written_step = -1
        self.frames: list[tuple[float, str]] = []
        self.out_dir.mkdir(parents=True, exist_ok=True)
        if self.vtu_every:
            (self.out_dir / "vtu").mkdir(exist_ok=True)
        self._file = open(self.out_dir / "timeseries.csv", "w", newline="")  # noqa: SIM115 (closed in finish)
        self._csv = csv.writer(self._file)
        self._csv.writerow(self.columns)
        self._file.flush()

    def record(self, st: State, info: StepInfo) -> None:
        """Book the state into the energy account (unless ``booked``); write its row every ``output_every``
        steps."""
        q, v = np.array(st.q, float), np.array(st.v, float)
        lam = np.array(st.lam, float)
        if self.last is not None:
            self.steps += 1
        if not self.booked:
            self.account.step(q, v, st.t, lam)
        self.last = _Last(st.t, q, v, np.array(st.qdd, float), lam, float(info["h"]), int(info["iterations"]))
        if self.steps % self.every == 0:
            self._write(self.last)

    def _write(self, s: _Last) -> None:
        row = [self.steps, s.t, s.h, s.iterations]
        for name, read in self.model.sensor_maps.items():
            if isinstance(read, NodeRotation):
                row += self.unwrapped(name, read(s.q).tolist(), keep=True) + list(read.rate(s.q, s.v))
            elif not isinstance(read, SensorMap):
                row += list(read(s.q, s.t, s.qdd)) + list(read.rate(s.q, s.v))
            else:
                row += list(read(s.q)) + list(read(s.v))
        energies = self.account.energies(s.q, s.v, s.t)
        row += [*energies.values(), energies.violation]
        self.rows.append(row)
        self._csv.writerow([repr(float(x)) if not isinstance(x, int) else x for x in row])
        self._file.flush()
        self.written_step = self.steps
        if self.vtu_every and (len(self.rows) - 1) % self.vtu_every == 0:
            self._frame(s)

    def unwrapped(self, name: str, value: list[float], keep: bool = False) -> list[float]:
        """A planar rotation sensor's angle continued from the last one written (the principal value plus the
        whole turns that keep it within pi of it); ``keep``: remember it. A spatial rotation as it is."""
        if len(value) != 1:
            return value
        angle = value[0]
        if name in self.angles:
            last = self.angles[name]
            angle += 2 * np.pi * round((last - angle) / (2 * np.pi))
        if keep:
            self.angles[name] = angle
        return [angle]

    def _frame(self, s: _Last) -> None:
        from ancfgen.post.plots import centre_line
        from ancfgen.post.surfaces import vtu_arrays

        name = f"vtu/frame_{len(self.frames):06d}.vtu"
        if self.solid:
            from ancfgen.post.solids import vtu_arrays as solid_arrays

            points, hexahedra, kind, data = solid_arrays(self.model, s.q, s.v)
            write_vtu(self.out_dir / name, points, data, hexahedra, kind)
        elif self.surface:
            points, quads, data = vtu_arrays(self.model, s.q, s.v)
            write_vtu(self.out_dir / name, points, data, quads)
        else:
            line = centre_line(self.model, s.q)
            write_vtu(self.out_dir / name, line, {"displacement": line - self.ref_line,
                                                  "velocity": centre_line(self.model, s.v)})
        self.frames.append((s.t, name))
        write_pvd(self.out_dir / "timeseries.pvd", self.frames)

    def finish(self, result: DynamicResult | None = None) -> None:
        """Write the last computed state if its row is not written yet (and its VTU frame), close the CSV."""
        if self.last is not None:
            if self.written_step != self.steps:
                self._write(self.last)
            if self.vtu_every and (not self.frames or self.frames[-1][0] != self.last.t):
                self._frame(self.last)
        self._file.close()

    def _plot_readouts(self, plt, t: np.ndarray, title: str) -> list[str]:
        """readouts.png: one panel per section, strain or stress sensor, its components over time."""
        readouts = [sn for sn in self.model.scene.sensors if sn.quantity in READOUT_QUANTITIES]
        if not readouts:
            return []
        fig, axes = plt.subplots(len(readouts), 1, figsize=(8, 2.8 * len(readouts) + 0.6), sharex=True,
                                 squeeze=False)
        units = {"section": "N, N m", "strain": "-", "stress": "Pa"}
        for ax, sn in zip(axes[:, 0], readouts):
            read = self.model.sensor_maps[sn.name]
            assert not isinstance(read, SensorMap)  # a readout (its quantity)
            for c in read.components:
                ax.plot(t, self.column(f"{sn.name}.{c}"), label=c)
            at = sn.at or ()
            where = f"node {sn.node}" if sn.node is not None else f"s = {at[0]:g} m" + (
                f", section point {list(at[1:])} m" if len(at) > 1 else "")
            ax.set_title(f"{sn.name}: {sn.quantity} at {where}", fontsize=10)
            ax.set_ylabel(f"[{units[sn.quantity]}]")
            ax.legend(fontsize=8, ncol=3)
            ax.grid(alpha=0.3)
        axes[-1, 0].set_xlabel("t [s]")
        fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(self.out_dir / "readouts.png", dpi=110)
        plt.close(fig)
        return ["readouts.png"]

    # -- summaries -----------------------------------------------------------------------------------------
    def column(self, name: str) -> np.ndarray:
        """One column of the rows written so far."""
        return np.array([r[self.columns.index(name)] for r in self.rows])

    def energies(self) -> dict[str, float]:
        """The energy columns of the last row."""
        return {n: float(self.rows[-1][self.columns.index(n)]) for n in ENERGY_COLUMNS} if self.rows else {}

    def plot(self, title: str) -> list[str]:
        """trajectory.png and energy.png; returns the file names."""
        if len(self.rows) < 2:
            return []
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from ancfgen.post.plots import centre_line, draw_bodies, spatial_axes, true_scale

        t = self.column("t")
        dim = self.model.mesh.element.dim
        comps = "xyz"[:dim]
        written = []
        last = self.last
        assert last is not None  # rows were written
        if self.surface:  # the sensor components over time alone (shape.png draws the last surface)
            fig, bx = plt.subplots(figsize=(8, 5))
        else:
            fig = plt.figure(figsize=(12, 5))
            ax = spatial_axes(fig, 1, 2, 1) if dim == 3 else fig.add_subplot(1, 2, 1)
            bx = fig.add_subplot(1, 2, 2)
            final = centre_line(self.model, last.q)
            assert self.ref_line is not None  # a line mesh's
            ax.plot(*self.ref_line.T, "--", color="0.6", label="reference")
            ax.plot(*final.T, "-", color="0.3", label=f"t = {last.t:.4g} s")
            draw_bodies(ax, self.model, last.q)
            curves = [self.ref_line, final]
        for i, sensor in enumerate(self.model.scene.sensors):
            name = sensor.name
            read = self.model.sensor_maps[name]
            if isinstance(read, NodeRotation):  # its angle (rad) with the other components
                for c, style in zip(read.components, ("-", "--", ":")):
                    bx.plot(t, self.column(f"{name}.{c}"), style, color=f"C{i}", label=f"{name}.{c} [rad]")
                continue
            if not isinstance(read, SensorMap):  # section forces, strains, stresses: readouts.png
                continue
            if sensor.vector == "r" and not self.surface:
                path = np.stack([self.column(f"{name}.{c}") for c in comps], axis=1)
                ax.plot(*path.T, "-", color=f"C{i}", lw=1, label=f"{name} path")
                curves.append(path)
            for c, style in zip(comps, ("-", "--", ":")):
                bx.plot(t, self.column(f"{name}.{c}"), style, color=f"C{i}", label=f"{name}.{c}")
        if not self.surface:
            if dim == 3:
                true_scale(ax, *curves)
            else:
                ax.set_aspect("equal", adjustable="datalim")
                ax.set_xlabel("x [m]")
                ax.set_ylabel("y [m]")
            ax.set_title("sensor paths")
            ax.legend(fontsize=8)
            ax.grid(alpha=0.3)
        bx.set_xlabel("t [s]")
        bx.set_ylabel("sensor value")
        bx.set_title("sensor components")
        if bx.get_lines():
            bx.legend(fontsize=8)
        else:
            bx.text(0.5, 0.5, "no [[sensor]] of a vector or rotation in the scene" if self.model.scene.sensors
                    else "no [[sensor]] in the scene", ha="center", va="center", transform=bx.transAxes)
        bx.grid(alpha=0.3)
        fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(self.out_dir / "trajectory.png", dpi=110)
        plt.close(fig)
        written.append("trajectory.png")
        written += self._plot_readouts(plt, t, title)

        fig, (ax, bx) = plt.subplots(2, 1, figsize=(8, 7), sharex=True, height_ratios=[3, 1])
        for name in ENERGY_COLUMNS:
            values = self.column(name)
            if np.any(values != 0) or name == "E_total":
                ax.plot(t, values, "-" if name != "E_total" else "k-", lw=1.5 if name == "E_total" else 1,
                        label=name)
        ax.set_ylabel("energy [J]")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        total = self.column("E_total")
        scale = max(np.max(np.abs([self.column(n) for n in ("E_kin", "E_strain", "V_gravity")])), 1e-300)
        bx.plot(t, (total - total[0]) / scale, "k-", lw=1)
        bx.set_ylabel("(E_total - E_total(0)) / max|E|")
        bx.set_xlabel("t [s]")
        bx.grid(alpha=0.3)
        fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(self.out_dir / "energy.png", dpi=110)
        plt.close(fig)
        written.append("energy.png")
        return written


# ---- eigen ---------------------------------------------------------------------------------------------
def plot_modes(model: Model, modes: Modes, e: np.ndarray, path: Path, title: str, count: int = 6,
               labels: Sequence[str | None] | None = None) -> None:
    """The first ``count`` mode shapes, each drawn as e + s phi with s scaled so that the largest nodal
    displacement is 10 % of the beam's length (the sign of a mode is arbitrary), titled by mode_title with
    ``labels[j]`` (one per mode, optional); on 3D axes at true scale for a spatial line mesh."""
    if isinstance(model.mesh, SurfaceMesh):
        from ancfgen.post.surfaces import plot_surface_modes

        plot_surface_modes(model, modes.shapes, modes.frequencies, e, path, title, count, labels)
        return
    if isinstance(model.mesh, VolumeMesh):
        from ancfgen.post.solids import plot_solid_modes

        plot_solid_modes(model, modes.shapes, modes.frequencies, e, path, title, count, labels)
        return
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ancfgen.post.modes import mode_title
    from ancfgen.post.plots import centre_line, spatial_axes, true_scale

    count = min(count, len(modes.frequencies))
    cols = min(count, 3)
    rows = math.ceil(count / cols)
    spatial = model.element.dim == 3
    fig = plt.figure(figsize=(4.2 * cols, (3.8 if spatial else 3.2) * rows))
    base = centre_line(model, e)
    length = model.length_scale
    mesh = model.mesh
    position = [mesh.dof(k, "r", i) for k in range(mesh.n_nodes) for i in range(mesh.element.dim)]
    for j in range(count):
        phi = modes.shapes[j]
        size = np.max(np.abs(phi[position]))
        shape = centre_line(model, e + (0.1 * length / size) * phi) if size > 0 else base
        if spatial:
            ax = spatial_axes(fig, rows, cols, j + 1)
            true_scale(ax, base, shape)
        else:
            ax = fig.add_subplot(rows, cols, j + 1)
            ax.set_aspect("equal", adjustable="datalim")
            ax.grid(alpha=0.3)
        ax.plot(*base.T, "--", color="0.6", lw=1)
        ax.plot(*shape.T, "-", color="C0")
        ax.set_title(mode_title(j, modes.frequencies[j], labels[j] if labels is not None else None), fontsize=10)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
