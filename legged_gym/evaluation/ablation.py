"""The paper's ablation measurements: a speed test (its Fig. 5b) and the gait at several speeds (Fig. 4).

One batch per policy: `robots` robots per speed start standing on flat ground at
deployment conditions (full capacity, G = 1), settle 2 s at a zero command, then
walk straight at their speed for `seconds`. Per speed it reports the reward the
task pays over the walk (its own reward terms and weights at G = 1, summed per
robot, in total and term by term), the mean |vx - command| over the walk, the
share of robots that fell, and, from the foot contacts after the first second of
walking, the gait figures of `gait.py` averaged over the robots that did not
fall, with the share whose gait is coherent.
Training commands reach 1.5 m/s; 1.8 m/s is out of distribution.
"""

import numpy as np
import torch
from tqdm import tqdm

from legged_gym.metrics.falls import FallDetector
from legged_gym.evaluation.gait import coherent, foot_contacts, gait_figures

SPEED_TEST = (1.5, 1.8)  # [m/s] the paper's Fig. 5b
GAIT_SPEEDS = (0.5, 1.0, 1.5)  # [m/s]
SETTLE_S = 2.0
GAIT_SKIP_S = 1.0  # the first second of walking is the acceleration, not the gait
STANDING = ["terrain.mesh_type=plane", "init_state.standing_fraction=1.0", "env.episode_length_s=1000"]


def speeds() -> list[float]:
    return sorted(set(SPEED_TEST) | set(GAIT_SPEEDS))


def walk(env, policy, speed_list: list[float], robots: int, seconds: float) -> dict:
    """Per-robot records of one batch (`robots` per speed): reward over the walk (total and per term), vx and
    contacts per step."""
    n = env.num_envs
    command = torch.zeros(n, 3)
    obs = env.get_observations()
    falls = FallDetector(n)
    reward, vx, contacts, terms = np.zeros(n), [], [], {}
    env.set_fixed_commands(command, observe=False)
    settle_steps, walk_steps = round(SETTLE_S / env.step_dt), round(seconds / env.step_dt)  # G = 1: fixed steps
    for i in tqdm(range(settle_steps + walk_steps), desc=f"walk, {n} robots", unit="step", disable=None, leave=False):
        if i == settle_steps:
            command[:, 0] = torch.tensor(speed_list, dtype=torch.float32).repeat_interleave(robots)
            env.set_fixed_commands(command, observe=False)  # seen from the next step, as on a robot
        with torch.no_grad():
            obs, rewards, _, _ = env.step(policy(obs))
        falls.update(env.base_height.numpy(), env.termination_flags["flipped"].numpy(), env.step_dt)
        if i >= settle_steps:
            reward += rewards.numpy()
            for name, term in env.reward_terms.items():
                terms[name] = terms.get(name, 0.0) + term.numpy()
            vx.append(env.base_lin_vel[:, 0].numpy().copy())
            contacts.append(foot_contacts(env))
    return {"reward": reward, "terms": terms, "vx": np.stack(vx), "contacts": np.stack(contacts),
            "fallen": falls.fallen, "dt": env.step_dt}


def per_speed(record: dict, speed_list: list[float], robots: int) -> list[dict]:
    """The figures of each speed's robots; `gait` is None when every robot of the speed fell."""
    rows, skip = [], int(round(GAIT_SKIP_S / record["dt"]))
    for i, speed in enumerate(speed_list):
        ids = np.arange(i * robots, (i + 1) * robots)
        upright = ids[~record["fallen"][ids]]
        gaits = [gait_figures(record["contacts"][skip:, r], record["dt"]) for r in upright]
        rows.append({"speed": speed, "reward": float(record["reward"][ids].mean()),
                     "reward_std": float(record["reward"][ids].std()),
                     "terms": {name: float(t[ids].mean()) for name, t in record["terms"].items()},
                     "vx_err": float(np.abs(record["vx"][:, ids] - speed).mean()),
                     "vx": float(record["vx"][:, ids].mean()), "fall": float(record["fallen"][ids].mean()),
                     "gait": {k: np.mean([g[k] for g in gaits], 0).tolist() for k in gaits[0]} if gaits else None,
                     "coherent": float(np.mean([coherent(g) for g in gaits])) if gaits else 0.0,
                     "timeline": record["contacts"][skip:, upright[0] if len(upright) else ids[0]]})
    return rows
