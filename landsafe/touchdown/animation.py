"""Watch a touchdown: a self-contained Meshcat animation of one run (thesis Figs. 5-3, 5-6, 5-9).

``animate_touchdown(spec, terrain, initial, ..., path)`` reruns the touchdown with the same step
loop as ``simulate_touchdown`` (so the same numbers), keeps the plant's generalised positions q
every ``1 / frame_rate`` s, and plays them back through a Drake ``MeshcatVisualizer`` of the
lander's plant with visual geometry (platform elements of Annex A2, upper tubes, lower tubes,
footpads). The terrain is drawn from its height field (ramp, crater, boulder, DTM patch) and the
drop tests' obstacle as a box. The lower tube (the piston, red) slides into the upper tube
(grey), so the primary stroke s_p of each leg is what one sees shorten.

Meshcat serves on 127.0.0.1 only and is deleted once ``StaticHtml()`` has been written: the
HTML file carries the whole scene and the animation and opens offline in any browser (press
"play" in the Animation panel; the time scale slows it down).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from landsafe.lander.spec import LanderSpec
from landsafe.touchdown.config import TouchdownConfig
from landsafe.touchdown.terrain import Terrain

FRAME_RATE = 100.0  # Hz: 10 ms frames resolve the 0.1-0.2 s stroke phase of Figs. 5-3/5-6/5-9
_TERRAIN_CELL = 0.05  # m: mesh spacing of a terrain with features (a quarter of the LEM-4C pad radius)
_GRID_CELL = 0.25  # m: spacing of the drawn grid lines (and of the mesh of a plane), a scale to read
_TERRAIN_MARGIN = 1.5  # m: terrain drawn this far beyond the footprint circle

_RGBA_PLATFORM = np.array([0.85, 0.70, 0.25, 1.0])
_RGBA_UPPER = np.array([0.55, 0.55, 0.58, 1.0])
_RGBA_LOWER = np.array([0.80, 0.15, 0.10, 1.0])
_RGBA_PAD = np.array([0.20, 0.20, 0.22, 1.0])


@dataclass
class Trajectory:
    """Generalised positions of a rerun: ``positions[k]`` is q at ``times[k]`` (s since start)."""

    times: np.ndarray
    positions: np.ndarray
    final_state: np.ndarray
    status_code: int


def record_trajectory(spec: LanderSpec, terrain: Terrain, initial, soil="R", gravity="L",
                      settings: TouchdownConfig | None = None, mu: float | None = None,
                      frame_rate: float = FRAME_RATE) -> Trajectory:
    """Rerun one touchdown with ``simulate_touchdown``'s own run state and step kernel, keeping q
    every ``1 / frame_rate`` s (the recorded time series of ``record=True`` has no leg angles).

    The steps are the same compiled steps in the same order, so the final state equals
    ``simulate_touchdown(...).final_state`` (tests/touchdown/test_animation.py)."""
    from landsafe.touchdown.plant import build_model
    from landsafe.touchdown.simulate import STEP_DIVERGED, STEP_OK, _resolve_gravity, _resolve_soil, _Run

    settings = settings or TouchdownConfig()
    g_code, g = _resolve_gravity(gravity)
    model = build_model(spec)
    run = _Run(model, terrain, initial, _resolve_soil(soil, g_code), g, settings, mu)
    dt = settings.dt
    n_steps = int(math.ceil(settings.t_max / dt))
    every = max(1, int(round(1.0 / (frame_rate * dt))))
    times, positions = [0.0], [run.x[:model.nq].copy()]
    steps, code = 0, STEP_OK
    while steps < n_steps and code == STEP_OK:
        code, taken = run.advance(min(every, n_steps - steps))
        steps += taken
        if code != STEP_DIVERGED:
            times.append(steps * dt)
            positions.append(run.x[:model.nq].copy())
    return Trajectory(np.array(times), np.array(positions), run.x.copy(), int(code))


def _add_lander_geometry(spec: LanderSpec, plant, legs) -> None:
    """Visual geometry of the lander's bodies (called by ``plant._build`` before Finalize)."""
    from pydrake.geometry import Box, Cylinder
    from pydrake.math import RigidTransform

    from landsafe.touchdown.plant import C_PB, L_LEN

    platform = plant.GetBodyByName("platform")
    for body in spec.platform:
        # body axes parallel to B (x up): in P a tube's axis is z, a cuboid's edges are (W, H, L)
        shape = (Cylinder(body.outer_radius, body.length) if body.shape == "tube"
                 else Box(body.width, body.height, body.length))
        for k, pos in enumerate(body.positions):
            plant.RegisterVisualGeometry(platform, RigidTransform(C_PB @ np.asarray(pos, dtype=float)), shape,
                                         f"{body.name}_{k}", _RGBA_PLATFORM)
    leg = spec.leg
    for i in range(spec.n_legs):
        strut = legs[i, L_LEN]  # pad joint at z = -strut in the hip frame at zero stroke
        upper = plant.GetBodyByName(f"upper_{i + 1}")
        lower = plant.GetBodyByName(f"lower_{i + 1}")
        lu, ll = leg.upper_tube.length, leg.lower_tube.length
        plant.RegisterVisualGeometry(upper, RigidTransform([0.0, 0.0, -lu / 2.0]),
                                     Cylinder(leg.upper_tube.outer_radius, lu), f"upper_tube_{i + 1}", _RGBA_UPPER)
        plant.RegisterVisualGeometry(lower, RigidTransform([0.0, 0.0, -strut + ll / 2.0]),
                                     Cylinder(leg.lower_tube.outer_radius, ll), f"lower_tube_{i + 1}", _RGBA_LOWER)
        pad = leg.footpad  # the joint sits on the pad's top face
        plant.RegisterVisualGeometry(lower, RigidTransform([0.0, 0.0, -strut - pad.thickness / 2.0]),
                                     Cylinder(pad.radius, pad.thickness), f"footpad_{i + 1}", _RGBA_PAD)


def _terrain_mesh(terrain: Terrain, centre: np.ndarray, half: float, cell: float):
    """(vertices (3, n), faces (3, m)) of the height field without the obstacle, on a square grid."""
    bare = dataclasses.replace(terrain, obstacle=None)
    n = int(math.ceil(2.0 * half / cell)) + 1
    xs = np.linspace(centre[0] - half, centre[0] + half, n)
    ys = np.linspace(centre[1] - half, centre[1] + half, n)
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    gz = bare.height(gx, gy)
    vertices = np.vstack([gx.ravel(), gy.ravel(), gz.ravel()])
    idx = np.arange(n * n).reshape(n, n)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel(), idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
    faces = np.hstack([np.vstack([a, b, c]), np.vstack([a, c, d])]).astype(np.int32)
    return np.asfortranarray(vertices), np.asfortranarray(faces)


def _draw_terrain(meshcat, terrain: Terrain, centre: np.ndarray, half: float) -> None:
    from pydrake.geometry import Box, Rgba
    from pydrake.math import RigidTransform, RotationMatrix

    plane = not terrain.features and terrain.dtm is None
    vertices, faces = _terrain_mesh(terrain, centre, half, _GRID_CELL if plane else _TERRAIN_CELL)
    meshcat.SetTriangleMesh("terrain/surface", vertices, faces, Rgba(0.62, 0.60, 0.56, 1.0))
    # grid lines lifted 2 mm off the surface so that they are not hidden in it
    vertices, faces = _terrain_mesh(terrain, centre, half, _GRID_CELL)
    vertices[2] += 0.002
    meshcat.SetTriangleMesh("terrain/grid", vertices, faces, Rgba(0.3, 0.3, 0.3, 0.5), wireframe=True)
    obstacle = terrain.obstacle
    if obstacle is not None:
        # a block on the ramp: its uphill face is perpendicular to the ramp at horizontal distance
        # obstacle.distance downhill of the origin, obstacle.height tall, obstacle.depth deep (terrain.Obstacle)
        s = terrain.slope
        r_wr = RotationMatrix.MakeZRotation(terrain.downhill_azimuth) @ RotationMatrix.MakeYRotation(s)
        along = obstacle.distance / math.cos(s) + obstacle.depth / 2.0
        centre_r = np.array([along, 0.0, obstacle.height / 2.0])
        meshcat.SetObject("terrain/obstacle", Box(obstacle.depth, 2.0 * half, obstacle.height),
                          Rgba(0.45, 0.45, 0.50, 1.0))
        meshcat.SetTransform("terrain/obstacle", RigidTransform(r_wr, r_wr @ centre_r))


def animation_html(spec: LanderSpec, terrain: Terrain, trajectory: Trajectory, title: str = "") -> str:
    """The self-contained Meshcat HTML of ``trajectory`` (Meshcat on 127.0.0.1, deleted after use)."""
    from pydrake.geometry import Meshcat, MeshcatParams, MeshcatVisualizer, MeshcatVisualizerParams, Role
    from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
    from pydrake.systems.framework import DiagramBuilder

    from landsafe.touchdown.plant import _build

    meshcat = Meshcat(MeshcatParams(host="127.0.0.1"))
    try:
        builder = DiagramBuilder()
        plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
        _build(spec, plant, before_finalize=lambda p, legs: _add_lander_geometry(spec, p, legs))
        frame_dt = float(np.median(np.diff(trajectory.times))) if len(trajectory.times) > 1 else 0.01
        params = MeshcatVisualizerParams(role=Role.kIllustration, publish_period=frame_dt, prefix="lander")
        visualizer = MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat, params)
        diagram = builder.Build()
        context = diagram.CreateDefaultContext()
        plant_context = plant.GetMyContextFromRoot(context)
        vis_context = visualizer.GetMyContextFromRoot(context)

        start = trajectory.positions[0][4:7]
        # the terrain under the whole path: a lander on a steep slope slides metres (final_drift)
        path_xy = trajectory.positions[:, 4:6]
        lo, hi = path_xy.min(axis=0), path_xy.max(axis=0)
        half = float(np.max(hi - lo)) / 2.0 + spec.footprint_diameter / 2.0 + _TERRAIN_MARGIN
        _draw_terrain(meshcat, terrain, (lo + hi) / 2.0, half)
        meshcat.SetProperty("/Grid", "visible", False)  # Meshcat's own grid is level: misleading on a ramp
        meshcat.SetCameraPose(start + np.array([-0.5, -1.7, 0.9]) * spec.footprint_diameter, start)
        visualizer.StartRecording(set_transforms_while_recording=False)
        for t, q in zip(trajectory.times, trajectory.positions):
            context.SetTime(float(t))
            plant.SetPositions(plant_context, q)
            visualizer.ForcedPublish(vis_context)
        visualizer.StopRecording()
        visualizer.PublishRecording()
        html = meshcat.StaticHtml()
    finally:
        meshcat.Delete()
        del meshcat  # closes the server
    return html.replace("<title>", f"<title>{title} - ", 1) if title else html


def write_animation(path: str | Path, spec: LanderSpec, terrain: Terrain, trajectory: Trajectory,
                    title: str = "") -> Path:
    """Write ``animation_html`` to ``path`` (atomically: a partial file is never left behind)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(animation_html(spec, terrain, trajectory, title))
    tmp.replace(path)
    return path
