"""What an export's folder holds: a scene that loads from it alone."""

import mujoco

from legged_gym.deploy.export import write_deployment
from legged_gym.envs import task_registry


def test_the_exported_scene_loads_without_the_mesh_files_and_draws_the_collision_shapes(tmp_path):
    env = task_registry.make_env("go2_sata", overrides=["env.num_envs=1", "terrain.mesh_type=plane"])
    assert env.sim.batch.get_model(0).nmesh == 16  # the env draws Unitree's meshes
    write_deployment(env, tmp_path)
    model = mujoco.MjModel.from_xml_path(str(tmp_path / "scene.xml"))  # tmp_path has no mesh files
    assert model.nmesh == 0
    drawn = [model.geom(g).name for g in range(model.ngeom) if model.geom_group[g] == 2]
    assert len(drawn) == 18 and all(name.endswith("_collision") for name in drawn)  # base, head, 4 per leg
