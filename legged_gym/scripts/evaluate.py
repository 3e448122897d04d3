"""Evaluation protocol: fixed seed, full capacity, estimated velocity, robots starting lying flat.

    python legged_gym/scripts/evaluate.py --task=go2_sata [--load_run RUN | --policy <exported dir> | --pretrained]

For flat ground and the task's rough terrain, 64 robots per command for 10 s,
commands one non-zero component at a time: vx in {0, 0.5, 1, 1.5} m/s, vy in
{-0.3, 0.3} m/s, yaw in {-1, 1} rad/s (all commands run at once, 64 robots
each). Per command and terrain: mean tracking error of the commanded component
over the last 8 s, fall rate (flipped, or base below 0.12 m for 1 s after
standing), time to stand up (base above 0.2 m; 10 s if never), mean |torque|.
The last line is machine-readable; vx_err averages the four vx commands.
`--true_velocity` (checkpoints only) feeds the actor the simulator's velocity
instead of its estimate: a diagnosis of actor against estimator, not the protocol.
"""

import sys
import time

import numpy as np
import torch

from legged_gym.evaluation.falls import STAND_HEIGHT, FallDetector
from legged_gym.evaluation.policies import add_policy_args, load_exported, load_policy, resolve_pretrained
from legged_gym.utils.runs import LOG_ROOT
from legged_gym.utils import cli
from legged_gym.utils.config import ConfigError

COMMANDS = [(0.0, 0, 0), (0.5, 0, 0), (1.0, 0, 0), (1.5, 0, 0), (0, -0.3, 0), (0, 0.3, 0), (0, 0, -1.0), (0, 0, 1.0)]
SCORED_FRACTION = 0.8  # tracking is scored over the last 8 s of 10


def make(args, terrain: str):
    args.num_envs = args.robots * len(COMMANDS)
    overrides = [f"terrain.mesh_type={terrain}", "env.episode_length_s=1000"]
    if args.policy:
        if args.true_velocity:
            raise ConfigError("--true_velocity needs a checkpoint (--load_run/--checkpoint): "
                              "an export has its estimator built in.")
        return load_exported(args, overrides)
    return load_policy(args, overrides, "simulator" if args.true_velocity else "estimate")[:2]


def rollout(env, policy, robots: int, seconds: float) -> dict:
    """Per-command figures for one terrain; all commands in one batch."""
    commands = torch.tensor(COMMANDS, dtype=torch.float32).repeat_interleave(robots, 0)
    env.set_fixed_commands(commands)
    obs = env.get_observations()
    falls, t = FallDetector(env.num_envs, 0.0), 0.0
    stand_time = np.full(env.num_envs, seconds)
    err_sum, err_n, torque_sum, steps = np.zeros(env.num_envs), 0, np.zeros(env.num_envs), 0
    axis = np.argmax(np.abs(np.array(COMMANDS)), 1).repeat(robots)  # the zero command scores vx
    while t < seconds - 1e-9:
        with torch.no_grad():
            obs, _, _, _ = env.step(policy(obs))
        t += env.step_dt
        falls.dt = env.step_dt
        height = env.base_height.numpy()
        falls.update(height, env.termination_flags["flipped"].numpy())
        stand_time = np.where((height > STAND_HEIGHT) & (stand_time == seconds) & (t > 0.5), t, stand_time)
        achieved = torch.stack([env.base_lin_vel[:, 0], env.base_lin_vel[:, 1], env.base_ang_vel[:, 2]], 1).numpy()
        if t >= seconds * (1 - SCORED_FRACTION):
            err_sum += np.abs(achieved - commands.numpy())[np.arange(env.num_envs), axis]
            err_n += 1
        torque_sum += env.actuator.tau.abs().mean(1).numpy()
        steps += 1
    def per(x):
        return x.reshape(len(COMMANDS), robots).mean(1)

    return {"err": per(err_sum / max(err_n, 1)), "fall": per(falls.fallen.astype(float)),
            "stand": per(stand_time), "torque": per(torque_sum / steps)}


def report(results: dict) -> str:
    lines = [f"{'terrain':8}{'command (vx, vy, yaw)':>24}{'err':>8}{'falls':>8}{'stand s':>9}{'|tau|':>8}"]
    for terrain, r in results.items():
        for i, c in enumerate(COMMANDS):
            lines.append(f"{terrain:8}{str(tuple(float(x) for x in c)):>24}{r['err'][i]:>8.3f}{r['fall'][i]:>8.3f}"
                         f"{r['stand'][i]:>9.2f}{r['torque'][i]:>8.2f}")
    flat, rough = results["flat"], results["rough"]

    def both(key, idx):
        return float(np.mean([results[t][key][idx] for t in results]))

    lines.append(f"eval: flat_vx_err={flat['err'][:4].mean():.3f} rough_vx_err={rough['err'][:4].mean():.3f} "
                 f"fall_rate={both('fall', slice(None)):.3f} stand_up_s={both('stand', slice(None)):.2f} "
                 f"yaw_err={both('err', slice(6, 8)):.3f}")
    return "\n".join(lines)


def main(argv=None) -> int:
    p = cli.parser(__doc__.split("\n")[0])
    add_policy_args(p)
    p.add_argument("--log_root", default=str(LOG_ROOT))
    p.add_argument("--robots", type=int, default=64, help="robots per command (protocol: 64)")
    p.add_argument("--seconds", type=float, default=10.0, help="seconds per command (protocol: 10)")
    p.add_argument("--true_velocity", action="store_true",
                   help="the actor sees the simulator's velocity, not its estimate (diagnosis, checkpoints only)")
    args = p.parse_args(argv)
    if args.seed is None:
        args.seed = 1
    try:
        resolve_pretrained(args)
        results = {}
        for i, (name, terrain) in enumerate((("flat", "plane"), ("rough", "heightfield")), 1):
            start = time.perf_counter()
            env, policy = make(args, terrain)
            results[name] = rollout(env, policy, args.robots, args.seconds)
            print(f"[{i}/2] {name}: {env.num_envs} robots x {args.seconds:g} s in {time.perf_counter() - start:.0f} s",
                  flush=True)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    if args.true_velocity:
        print("actor on the simulator's velocity (a diagnosis, not the protocol)")
    print(report(results))
    return 0


if __name__ == "__main__":
    sys.exit(main())
