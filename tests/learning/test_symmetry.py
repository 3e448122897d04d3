"""Symmetry for rsl-rl's extension: the config's modes, the augmentation's halves, a training run with it."""

import pytest
import torch
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

from legged_gym.envs import task_registry
from legged_gym.learning.symmetry import SymmetryCfg, mirror_augmentation
from legged_gym.scripts import train
from legged_gym.utils.errors import ConfigError


@pytest.mark.parametrize("mode, augmentation, mirror_loss", [("augmentation", True, False),
                                                             ("mirror_loss", False, True), ("both", True, True)])
def test_each_mode_switches_rsl_rls_extension(mode, augmentation, mirror_loss):
    cfg = SymmetryCfg(mode=mode).to_rsl_rl()
    assert (cfg["use_data_augmentation"], cfg["use_mirror_loss"]) == (augmentation, mirror_loss)
    assert cfg["data_augmentation_func"] == "legged_gym.learning.symmetry:mirror_augmentation"


def test_no_symmetry_passes_none_and_an_unknown_mode_names_the_choices():
    assert SymmetryCfg().to_rsl_rl() is None
    with pytest.raises(ConfigError, match="mirror_loss"):
        SymmetryCfg(mode="mirror").to_rsl_rl()


def test_the_augmentation_appends_the_mirrored_batch():
    env = task_registry.make_env("go2_sata", overrides=["env.num_envs=3", "terrain.mesh_type=plane", "sim.threads=1"])
    obs, actions = env.get_observations(), torch.randn(3, env.num_actions)
    both, both_actions = mirror_augmentation(env, obs=obs, actions=actions)
    assert both.batch_size[0] == 6 and torch.equal(both_actions[:3], actions)
    assert torch.equal(both_actions[3:], env.mirror("actions", actions))
    for group in obs.keys():
        assert torch.equal(both[group][:3], obs[group]) and torch.equal(both[group][3:], env.mirror(group, obs[group]))
    assert mirror_augmentation(env, obs=None, actions=actions)[0] is None


def test_a_run_with_both_logs_the_mirror_loss(tmp_path):
    argv = ["--task", "go2_sata", "--log_root", str(tmp_path), "--headless", "--num_envs", "16", "--sim_threads", "1",
            "--max_iterations", "2", "--set", "terrain.mesh_type=plane", "--set", "train.runner.torch_compile_mode=null",
            "--set", "train.symmetry.mode=both"]
    assert train.main(argv) == 0
    (run,) = (tmp_path / "go2_sata").iterdir()
    events = EventAccumulator(str(run))
    events.Reload()
    assert len(events.Scalars("Loss/symmetry")) == 2
    assert "mode: both" in (run / "train.yaml").read_text()
