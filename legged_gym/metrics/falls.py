"""When a robot has fallen: flipped, or down after having stood up; the rule every evaluation shares."""

import numpy as np

FALL_HEIGHT, FALL_SECONDS, STAND_HEIGHT = 0.12, 1.0, 0.2  # [m], [s], [m]
SETTLE_SECONDS = 0.5  # the spawn drop: heights before this do not count as standing


class FallDetector:
    """Counts robots that fell: flipped, or down (base below 0.12 m for 1 s) after having stood up (0.2 m)."""

    def __init__(self, n: int):
        self.t = 0.0
        self.stood = np.zeros(n, dtype=bool)
        self.low_time = np.zeros(n)
        self.fallen = np.zeros(n, dtype=bool)

    def update(self, base_height: np.ndarray, flipped: np.ndarray, dt: float) -> None:
        """After a control step of `dt` seconds (the rate may change between steps)."""
        self.t += dt
        self.stood |= (base_height > STAND_HEIGHT) & (self.t > SETTLE_SECONDS)
        self.low_time = np.where(base_height < FALL_HEIGHT, self.low_time + dt, 0.0)
        self.fallen |= flipped | (self.stood & (self.low_time >= FALL_SECONDS))

    @property
    def count(self) -> int:
        return int(self.fallen.sum())
