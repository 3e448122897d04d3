"""Ground for the robots: a plane, or a heightfield of sloped tiles.

The heightfield follows the release's mix (no curriculum): a grid of square
tiles, each a pyramid slope (up or down) with a flat top where the robots
spawn; `smooth_slope_fraction` of the tiles are smooth, the rest carry uniform
roughness of up to `roughness` metres peak to peak. The `random` layout draws
each tile's slope and surface; the `graded` layout gives the tiles every slope
in even steps up to `max_slope`, up and down in turn, with every
1/`smooth_slope_fraction`-th tile smooth, so that the mix is exact rather than
drawn. `seed` draws the ground apart from the robots: the
evaluation protocol fixes it, so that its seed draws the robots only. All
simulations share the one terrain (every batch simulation holds one robot),
spread over it by their spawn origins: a random tile each, or (`spawn=
every_tile`) robot i on tile i modulo the tiles, so that every block of as many
robots as tiles covers the whole ground. Heights under the robots come from a
bilinear lookup of the same samples MuJoCo collides with.
"""

from dataclasses import dataclass
from typing import Optional

import mujoco
import numpy as np
import torch
import torch.nn.functional as F

from legged_gym.utils.errors import ConfigError


FLOOR = "floor"  # the ground geom's name


@dataclass
class TerrainCfg:
    mesh_type: str = "heightfield"  # "plane" or "heightfield"
    tile_size: float = 8.0  # [m]
    num_rows: int = 8  # tiles along x
    num_cols: int = 8  # tiles along y
    border_size: float = 4.0  # [m] flat margin around the tiles
    horizontal_scale: float = 0.1  # [m] heightfield sample spacing
    roughness: float = 0.12  # [m] peak-to-peak height noise on rough tiles
    roughness_cell: float = 0.2  # [m] spacing of the noise before interpolation
    max_slope: float = 0.3  # rise over run of the steepest tile
    platform_size: float = 2.0  # [m] flat square at each tile's centre
    smooth_slope_fraction: float = 0.2  # release: 20% smooth, 80% rough slopes
    spawn_spread: float = 0.8  # [m] spawn offset from a tile centre, each axis
    layout: str = "random"  # "random": each tile's slope and surface drawn; "graded": the exact mix, in even steps
    spawn: str = "random"  # "random": a tile drawn for each robot; "every_tile": robot i on tile i % tiles
    seed: Optional[int] = None  # the ground's own seed; None: the env's seed draws it
    friction: float = 1.0  # nominal; randomization overrides it per simulation
    # MuJoCo's solref of the robot-ground contacts (time constant [s], damping ratio); MuJoCo's default.
    # A larger time constant is a softer floor (the soft-terrain scenario)
    contact_solref: tuple[float, float] = (0.02, 1.0)
    # a flat ceiling this high over x in ceiling_x (the tunnel scenario; robots on the plane share the
    # origin); None: open sky. Its contacts use ceiling_friction, low in place of the paper's wheels
    ceiling_height: Optional[float] = None  # [m]
    ceiling_x: tuple[float, float] = (1.0, 3.0)  # [m]
    ceiling_friction: float = 0.1


def bilinear(grid: torch.Tensor, x: torch.Tensor, y: torch.Tensor, spacing: float) -> torch.Tensor:
    """Bilinear sample of `grid[iy, ix]` (spacing metres apart) at world (x, y); clamps at the edges."""
    fx = (x / spacing).clamp(0, grid.shape[1] - 1.001)
    fy = (y / spacing).clamp(0, grid.shape[0] - 1.001)
    ix, iy = fx.long(), fy.long()
    tx, ty = fx - ix, fy - iy
    h00, h01 = grid[iy, ix], grid[iy, ix + 1]
    h10, h11 = grid[iy + 1, ix], grid[iy + 1, ix + 1]
    return (h00 * (1 - tx) + h01 * tx) * (1 - ty) + (h10 * (1 - tx) + h11 * tx) * ty


class Terrain:
    def __init__(self, cfg: TerrainCfg, rng: np.random.Generator):
        for name, allowed in (("mesh_type", ("plane", "heightfield")), ("layout", ("random", "graded")),
                              ("spawn", ("random", "every_tile"))):
            if getattr(cfg, name) not in allowed:
                raise ConfigError(f"terrain.{name} must be one of {', '.join(allowed)}; got '{getattr(cfg, name)}'.")
        self.cfg = cfg
        self.origin = (0.0, 0.0)  # [m] world position of the first height sample
        if cfg.mesh_type == "plane":
            self.heights = torch.zeros(2, 2)
            self.spacing = 1.0
            self.tile_centres = np.zeros((1, 2))
        else:
            self.spacing = cfg.horizontal_scale
            ground_rng = rng if cfg.seed is None else np.random.default_rng(cfg.seed)
            self.heights, self.tile_centres = self._generate(ground_rng)

    def graded_tiles(self) -> tuple[np.ndarray, np.ndarray]:
        """The graded layout: each tile's slope (rise over run; up, then down, at each step) and whether it is
        rough, in row-major tile order."""
        cfg, n = self.cfg, self.cfg.num_rows * self.cfg.num_cols
        i = np.arange(n)
        slopes = (i // 2 + 0.5) / ((n + 1) // 2) * cfg.max_slope * np.where(i % 2, -1.0, 1.0)
        smooth = np.floor((i + 1) * cfg.smooth_slope_fraction) > np.floor(i * cfg.smooth_slope_fraction)
        return slopes, ~smooth

    def _generate(self, rng: np.random.Generator):
        cfg = self.cfg
        tile = int(round(cfg.tile_size / cfg.horizontal_scale))
        border = int(round(cfg.border_size / cfg.horizontal_scale))
        heights = np.zeros((cfg.num_cols * tile + 2 * border + 1, cfg.num_rows * tile + 2 * border + 1))
        centres = []
        slopes, rough = self.graded_tiles() if cfg.layout == "graded" else (None, None)
        for row in range(cfg.num_rows):
            for col in range(cfg.num_cols):
                i = row * cfg.num_cols + col
                slope = rng.uniform(0.0, cfg.max_slope) * rng.choice([-1.0, 1.0]) if slopes is None else slopes[i]
                patch = self._slope_tile(tile, slope)
                if (rng.random() >= cfg.smooth_slope_fraction) if rough is None else rough[i]:
                    patch = patch + self._roughness(tile, rng)
                x0, y0 = border + row * tile, border + col * tile
                heights[y0:y0 + tile, x0:x0 + tile] = patch
                centres.append(((x0 + tile / 2) * self.spacing, (y0 + tile / 2) * self.spacing))
        return torch.from_numpy(heights).float(), np.array(centres)

    def _slope_tile(self, tile: int, slope: float) -> np.ndarray:
        """A pyramid rising (slope > 0) or falling to a flat centre platform."""
        cfg = self.cfg
        coords = (np.arange(tile) + 0.5) * cfg.horizontal_scale - cfg.tile_size / 2
        to_edge = cfg.tile_size / 2 - np.maximum(np.abs(coords)[None, :], np.abs(coords)[:, None])
        return slope * np.minimum(to_edge, (cfg.tile_size - cfg.platform_size) / 2)

    def _roughness(self, tile: int, rng: np.random.Generator) -> np.ndarray:
        """Uniform noise on a coarse grid, interpolated to the heightfield spacing."""
        cfg = self.cfg
        coarse = max(int(round(cfg.tile_size / cfg.roughness_cell)), 1) + 1
        noise = torch.from_numpy(rng.uniform(-cfg.roughness / 2, cfg.roughness / 2, (coarse, coarse)))
        pts = torch.arange(tile, dtype=torch.float64) * cfg.horizontal_scale
        y, x = torch.meshgrid(pts, pts, indexing="ij")
        return bilinear(noise, x, y, cfg.roughness_cell).numpy()

    def window(self, centre_xy, half_size: float) -> "Terrain":
        """A copy holding only the samples within `half_size` of `centre_xy` (for drawing: the whole
        heightfield takes 0.57 s a frame in software GL); the plane is returned as it is."""
        if self.cfg.mesh_type == "plane":
            return self
        ny, nx = self.heights.shape
        n = int(round(half_size / self.spacing))
        ix, iy = (int(np.clip(round(c / self.spacing), 0, size - 1)) for c, size in zip(centre_xy, (nx, ny)))
        x0, x1, y0, y1 = max(ix - n, 0), min(ix + n + 1, nx), max(iy - n, 0), min(iy + n + 1, ny)
        view = Terrain.__new__(Terrain)
        view.cfg, view.spacing, view.tile_centres = self.cfg, self.spacing, self.tile_centres
        view.heights = self.heights[y0:y1, x0:x1]
        view.origin = (x0 * self.spacing, y0 * self.spacing)
        return view

    def add_to_spec(self, spec: mujoco.MjSpec) -> str:
        """Add the ground geom to a model spec; returns its name."""
        name = FLOOR
        spec.worldbody.add_light(name="sun", type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL, pos=[0, 0, 5], dir=[0.3, 0.3, -1],
                                 diffuse=[0.8, 0.8, 0.8], castshadow=False)
        spec.visual.headlight.ambient = [0.4, 0.4, 0.4]
        # a sky, so that frames are not black above the horizon
        spec.add_texture(name="sky", type=mujoco.mjtTexture.mjTEXTURE_SKYBOX,
                         builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT, rgb1=[0.62, 0.78, 0.94], rgb2=[0.95, 0.97, 1.0],
                         width=256, height=256)
        # a 1 m checker, so that motion reads in videos
        spec.add_texture(name="grid", type=mujoco.mjtTexture.mjTEXTURE_2D, builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
                         rgb1=[0.55, 0.6, 0.65], rgb2=[0.42, 0.47, 0.52], width=64, height=64)
        material = spec.add_material(name="grid", texrepeat=[1, 1], texuniform=True)
        material.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "grid"
        if self.cfg.mesh_type == "plane":
            spec.worldbody.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05],
                                    contype=0, conaffinity=0, material="grid")
            return name
        ny, nx = self.heights.shape
        lo, hi = float(self.heights.min()), float(self.heights.max())
        span = max(hi - lo, 1e-3)
        half_x, half_y = (nx - 1) * self.spacing / 2, (ny - 1) * self.spacing / 2
        normalized = ((self.heights.numpy() - lo) / span).astype(np.float32)
        spec.add_hfield(name="terrain", size=[half_x, half_y, span, 0.5], nrow=ny, ncol=nx,
                        userdata=normalized.ravel().tolist())
        spec.worldbody.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_HFIELD, hfieldname="terrain",
                                pos=[self.origin[0] + half_x, self.origin[1] + half_y, lo], contype=0, conaffinity=0,
                                material="grid")
        return name

    def height_at(self, x: torch.Tensor, y: torch.Tensor) -> torch.Tensor:
        """Heights at world (x, y), as `bilinear` gives them (to 1e-4 of the relief: grid_sample works in
        [-1, 1] coordinates), in one kernel: 5x faster than its four gathers at 4096 x 15 points."""
        if self.cfg.mesh_type == "plane":
            return torch.zeros_like(x)
        rows, cols = self.heights.shape
        fx = (x / self.spacing).clamp(0, cols - 1.001) * (2 / (cols - 1)) - 1
        fy = (y / self.spacing).clamp(0, rows - 1.001) * (2 / (rows - 1)) - 1
        grid = torch.stack([fx, fy], -1).reshape(1, -1, 1, 2)
        return F.grid_sample(self.heights[None, None], grid, mode="bilinear", align_corners=True).reshape(x.shape)

    def spawn_origins(self, num_envs: int, rng: np.random.Generator) -> np.ndarray:
        """(num_envs, 2) spawn points: a tile centre each (drawn, or every tile in turn), jittered within its
        platform."""
        if self.cfg.spawn == "every_tile":
            tiles = np.arange(num_envs) % len(self.tile_centres)
        else:
            tiles = rng.integers(0, len(self.tile_centres), num_envs)
        jitter = rng.uniform(-self.cfg.spawn_spread, self.cfg.spawn_spread, (num_envs, 2))
        return self.tile_centres[tiles] + (jitter if self.cfg.mesh_type == "heightfield" else 0.0)
