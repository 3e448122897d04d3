"""The Go2's joint encoders as a simulated robot reads them: the synthetic stand robot, the DDS stand-in with
`encoder_noise`, and the weights identify_go2.py gives the measured state.

An assumption, not a measurement: the Go2's joint encoder resolves 2 pi / (2^15 x 6.33) = 3.0e-5 rad (a 15-bit
encoder on the rotor, a 6.33:1 gear), read with white noise of 1e-4 rad; the driver's velocity, a filtered
difference of that encoder, with white noise of 0.05 rad/s.
"""

from dataclasses import dataclass

import numpy as np


@dataclass
class EncoderNoise:
    q_resolution: float = 2 * np.pi / (2 ** 15 * 6.33)  # [rad]
    q_std: float = 1e-4  # [rad]
    dq_std: float = 0.05  # [rad/s]

    def read(self, q: np.ndarray, dq: np.ndarray, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        q = q + rng.normal(0.0, self.q_std, q.shape)
        if self.q_resolution > 0:
            q = np.round(q / self.q_resolution) * self.q_resolution
        return q, dq + rng.normal(0.0, self.dq_std, dq.shape)
