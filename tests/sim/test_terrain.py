import mujoco
import numpy as np
import pytest
import torch

from legged_gym.sim.batch_sim import BatchSim, build_spec, compile_spec
from legged_gym.sim.terrain import Terrain, TerrainCfg, bilinear
from legged_gym import LEGGED_GYM_ROOT_DIR

MJCF = f"{LEGGED_GYM_ROOT_DIR}/resources/robots/go2/go2.xml"
SMALL = dict(num_rows=3, num_cols=3, border_size=1.0)


def test_rough_tiles_stay_within_roughness_and_slope():
    cfg = TerrainCfg(smooth_slope_fraction=0.0, max_slope=0.0, **SMALL)
    terrain = Terrain(cfg, np.random.default_rng(0))
    assert terrain.heights.max() - terrain.heights.min() <= 0.12 + 1e-6
    assert terrain.heights.std() > 0.01


def test_smooth_fraction_mixes_smooth_and_rough_tiles():
    cfg = TerrainCfg(num_rows=10, num_cols=10, border_size=0.0, max_slope=0.0, smooth_slope_fraction=0.2)
    terrain = Terrain(cfg, np.random.default_rng(1))
    tiles = terrain.heights[:-1, :-1].reshape(10, 80, 10, 80).permute(0, 2, 1, 3).reshape(100, -1)
    smooth = (tiles.std(1) < 1e-6).float().mean()
    assert 0.1 <= smooth <= 0.3


def test_height_lookup_matches_mujoco_heightfield():
    terrain = Terrain(TerrainCfg(**SMALL), np.random.default_rng(2))
    model = compile_spec(build_spec(MJCF, terrain, 0.005), {})
    sim = BatchSim(model, 1, 1, [model.joint(j).name for j in model.actuator_trnid[:, 0]])
    sim.qpos[0, 2] = 10.0  # robot out of the way
    rng = np.random.default_rng(3)
    xy = rng.uniform(1.5, 24.0, (50, 2))
    pnt = np.concatenate([xy, np.full((50, 1), 5.0)], 1)
    dist, _ = sim.batch.ray(pnt, np.array([0.0, 0.0, -1.0]), bodyexclude=model.body("base").id)
    mujoco_h = 5.0 - dist[0]
    ours = terrain.height_at(torch.from_numpy(xy[:, 0]).float(), torch.from_numpy(xy[:, 1]).float()).numpy()
    # MuJoCo splits each cell into two triangles; a bilinear patch differs by a fraction of the cell's relief
    assert np.abs(mujoco_h - ours).max() < 0.02
    assert np.corrcoef(mujoco_h, ours)[0, 1] > 0.99


def test_height_lookup_is_the_bilinear_patch_and_clamps_at_the_edges():
    terrain = Terrain(TerrainCfg(**SMALL), np.random.default_rng(4))
    xy = torch.from_numpy(np.random.default_rng(5).uniform(-2.0, 30.0, (2, 64, 15))).float()  # some off the map
    relief = float(terrain.heights.max() - terrain.heights.min())
    expected = bilinear(terrain.heights, xy[0], xy[1], terrain.spacing)
    assert (terrain.height_at(xy[0], xy[1]) - expected).abs().max() < 1e-4 * relief


def test_spawn_origins_lie_on_tile_platforms():
    terrain = Terrain(TerrainCfg(**SMALL), np.random.default_rng(0))
    origins = terrain.spawn_origins(100, np.random.default_rng(0))
    d = np.abs(origins[:, None, :] - terrain.tile_centres[None]).max(2).min(1)
    assert (d <= 0.8 + 1e-9).all()


def test_unknown_mesh_type_is_a_clear_error():
    from legged_gym.utils.errors import ConfigError
    with pytest.raises(ConfigError, match="mesh_type"):
        Terrain(TerrainCfg(mesh_type="trimesh"), np.random.default_rng(0))


def test_a_window_holds_the_samples_around_a_point_and_draws_where_they_lie():
    terrain = Terrain(TerrainCfg(num_rows=2, num_cols=2), np.random.default_rng(0))
    view = terrain.window((9.0, 7.0), 2.0)
    assert view.heights.shape == (41, 41) and view.origin == pytest.approx((7.0, 5.0))
    assert torch.equal(view.heights, terrain.heights[50:91, 70:111])
    model = build_spec(MJCF, view, 0.005).compile()
    floor = model.geom("floor").id
    assert model.geom_pos[floor, :2] == pytest.approx([9.0, 7.0])  # the hfield is centred on its geom
    assert model.hfield_nrow[0] == 41 and model.geom_type[floor] == mujoco.mjtGeom.mjGEOM_HFIELD


def test_the_graded_layout_holds_every_slope_up_and_down_and_the_smooth_share():
    terrain = Terrain(TerrainCfg(layout="graded", **SMALL), np.random.default_rng(0))
    slopes, rough = terrain.graded_tiles()
    assert np.allclose(np.sort(np.abs(slopes)), np.repeat((np.arange(5) + 0.5) / 5 * 0.3, 2)[:9])
    assert (slopes[::2] > 0).all() and (slopes[1::2] < 0).all()
    eight = Terrain(TerrainCfg(layout="graded"), np.random.default_rng(0)).graded_tiles()[1]
    assert (~eight).sum() == 12 and 8 == len(np.unique(np.arange(64)[~eight] // 8))  # 20 %, spread over rows


def test_a_seeded_ground_is_the_same_whatever_the_envs_seed_and_drawn_by_it_otherwise():
    cfg = TerrainCfg(layout="graded", seed=7, **SMALL)
    a, b = (Terrain(cfg, np.random.default_rng(s)).heights for s in (1, 2))
    assert torch.equal(a, b)
    unseeded = TerrainCfg(layout="graded", **SMALL)
    c, d = (Terrain(unseeded, np.random.default_rng(s)).heights for s in (1, 2))
    assert not torch.equal(c, d)


def test_every_tile_spawn_puts_each_block_of_robots_on_all_tiles():
    terrain = Terrain(TerrainCfg(spawn="every_tile", **SMALL), np.random.default_rng(0))
    origins = terrain.spawn_origins(18, np.random.default_rng(0))
    tile = np.argmin(((origins[:, None] - terrain.tile_centres[None]) ** 2).sum(-1), 1)
    assert (tile == np.arange(18) % 9).all()


@pytest.mark.parametrize("field", ["layout", "spawn"])
def test_an_unknown_layout_or_spawn_is_a_clear_error(field):
    from legged_gym.utils.errors import ConfigError
    with pytest.raises(ConfigError, match=f"terrain.{field} must be one of"):
        Terrain(TerrainCfg(**{field: "spiral"}), np.random.default_rng(0))
