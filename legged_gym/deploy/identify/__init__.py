"""Identify a Go2 from its own run on a stand: the hung model, the excitation, a synthetic robot of known
joints, and the fit over `mujoco.sysid` (docs/identification.md)."""
