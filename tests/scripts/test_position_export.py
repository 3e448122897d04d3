"""go2_position's export: deploy.json describes the PD law and the 48-value layout; the deploy loop runs it."""

import json

import numpy as np
import pytest
import torch

from legged_gym.deploy import sim2sim
from legged_gym.evaluation import playback, policies
from legged_gym.metrics.summary import Summary
from legged_gym.scripts import play


def args_for(root, *extra):
    return play.parse_args(["--task", "go2_position", "--log_root", str(root), "--num_envs", "1",
                            "--sim_threads", "1", *extra])


def test_deploy_json_describes_the_pd_law_and_the_layout(position_log_root):
    env, policy, path = policies.load(*policies.from_command_line(args_for(position_log_root)))
    export_dir = play.export_policy(policy, env, path.parent / "exported")
    spec = json.loads((export_dir / "deploy.json").read_text())
    a = spec["actuator"]
    assert a["type"] == "pd" and (a["stiffness"], a["damping"], a["action_scale"]) == (20.0, 0.5, 0.25)
    assert [e["name"] for e in spec["observation"]["entries"]] == ["w", "g", "cmd", "q - q_default", "qdot",
                                                                   "last_action"]
    assert spec["policy"]["inputs"] == {"obs": 45, "history": 363}
    assert spec["control"]["policy_frequency"] == 50.0 and spec["start"]["pose"] == "standing"
    assert spec["default_joint_pos"][:3] == pytest.approx([0.1, 0.8, -1.5])
    scripted = torch.jit.load(str(export_dir / "policy.pt"))
    obs = env.get_observations()
    with torch.no_grad():
        assert torch.allclose(scripted(obs["policy"][:, 3:], obs["estimator_history"]), policy(obs), atol=1e-5)


def test_deploy_loop_agrees_with_play_on_a_standing_pd_robot(position_log_root):
    args = args_for(position_log_root, "--command", "0.5,0,0", "--nominal", "--set", "terrain.mesh_type=plane")
    env, policy, path = policies.load(*policies.from_command_line(args))
    export_dir = play.export_policy(policy, env, path.parent / "exported")
    args.seconds = 3.0
    summary = Summary(robots=1, seconds=3.0)
    playback.play(env, policy, args.seconds, args.command, summary, {})
    deployed = sim2sim.rollout(export_dir, [0.5, 0.0, 0.0], 3.0)
    played, loop = summary.figures(), deployed.figures()
    assert loop["zeta"] == 0.0 and played["tau_mean"] > 1.0  # PD holds the standing robot up
    assert abs(played["vel"][0] - loop["vel"][0]) < 0.15
    assert loop["tau_mean"] == pytest.approx(played["tau_mean"], rel=0.5)  # an untrained policy: loose
    assert np.isfinite(loop["tau_peak"]) and loop["tau_peak"] <= 35.55 + 1e-6
