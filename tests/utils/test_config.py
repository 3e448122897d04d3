import pytest

from legged_gym.envs.go2.go2_sata_config import Go2SataCfg
from legged_gym.utils.config import apply_overrides, dump_yaml, load_yaml, to_dict
from legged_gym.utils.errors import ConfigError


def test_overrides_parse_yaml_values_to_field_types():
    cfg = Go2SataCfg()
    apply_overrides(cfg, ["env.num_envs=64", "growth.k=1e-4", "domain_rand.friction_range=[0.4, 1.0]",
                          "noise.add_noise=false", "rewards.form=release", "growth.fixed_G=1"])
    assert cfg.env.num_envs == 64 and cfg.growth.k == 1e-4
    assert cfg.domain_rand.friction_range == (0.4, 1.0)
    assert cfg.noise.add_noise is False and cfg.rewards.form == "release" and cfg.growth.fixed_G == 1


@pytest.mark.parametrize("override, message", [
    ("env.num_envs=abc", "expects a number"),
    ("env.num_envs=1.5", "expects an integer"),
    ("noise.add_noise=3", "true or false"),
    ("domain_rand.friction_range=[1]", "list of 2"),
    ("rewardz.form=paper", "Did you mean 'rewards'"),
    ("env", "must look like"),
    ("env=3", "is a section"),
    ("growth.fixed_G=high", "expects a number"),
])
def test_bad_overrides_name_the_fix(override, message):
    with pytest.raises(ConfigError, match=message):
        apply_overrides(Go2SataCfg(), [override])


def test_yaml_round_trip(tmp_path):
    cfg = Go2SataCfg()
    apply_overrides(cfg, ["env.num_envs=7", "rewards.scales.roll=-2.5"])
    dump_yaml(cfg, tmp_path / "env.yaml")
    back = Go2SataCfg()
    load_yaml(back, tmp_path / "env.yaml")
    assert to_dict(back) == to_dict(cfg)


def test_corrupt_yaml_is_a_clear_error(tmp_path):
    path = tmp_path / "env.yaml"
    path.write_text("env: [unclosed")
    with pytest.raises(ConfigError, match="Cannot read config"):
        load_yaml(Go2SataCfg(), path)
