"""Quaternion helpers on batched torch tensors; quaternions are (w, x, y, z) as in MuJoCo."""

import torch


def quat_rotate_inverse(q: torch.Tensor, v: torch.Tensor) -> torch.Tensor:
    """Express world-frame vectors `v` (n, 3) in the frames of orientations `q` (n, 4)."""
    w, xyz = q[:, :1], q[:, 1:]
    return v * (2.0 * w * w - 1.0) - 2.0 * w * torch.cross(xyz, v, dim=1) + 2.0 * xyz * (xyz * v).sum(1, keepdim=True)


def yaw_of(q: torch.Tensor) -> torch.Tensor:
    w, x, y, z = q.unbind(1)
    return torch.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
