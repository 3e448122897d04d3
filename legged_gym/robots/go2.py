"""The Unitree Go2's facts, once: what the env, the scenarios, the gait analysis and the DDS stand-in share.

Joint names are "<leg>_<part>_joint" (leg FL, FR, RL, RR; part hip, thigh,
calf) and foot bodies "<leg>_foot", as in resources/robots/go2/go2.xml. A pose
is stated for the left legs; the right hips are mirrored (negated), thighs and
calves are not.
"""

FEET = ("FL_foot", "FR_foot", "RL_foot", "RR_foot")
LYING = {"hip": 0.1, "thigh": 1.45, "calf": -2.5}  # [rad] SATA's start: lying flat, legs folded
STANDING = {"hip": 0.1, "thigh": 0.8, "calf": -1.5}  # [rad] standing on the feet (front thighs; legged_gym's)
REAR_STAND_THIGH = 1.0  # [rad] legged_gym's Go2 stands with its rear thighs further back
HANG_HEIGHT = 0.6  # [m] the base's on a stand: the feet hang free of anything
# The paper's numbers, which the SATA tasks train with: its Table III gives a Go1's calf (20.07 rad/s), and the
# MJCF's calf torque bound is 35.55 N m
TAU_END = 23.5  # [N m] SATA's full-capacity torque limit, every joint (paper Table III)
QDOT_LIMIT = (30.1, 30.1, 20.07)  # [rad/s] hip, thigh, calf: the joint-speed limits of the paper's Table III
# The Go2's motors as built (Unitree's go2_description URDF, its joints' effort and velocity; the calf's motor sits
# behind a 1.92 knee reduction): what the stand-in's robot world applies, a linear torque-speed envelope
MOTOR_TORQUE = (23.7, 23.7, 45.43)  # [N m] hip, thigh, calf: the torque at standstill
MOTOR_SPEED = (30.1, 30.1, 15.70)  # [rad/s] hip, thigh, calf: the speed at which the torque that drives is 0


def part(joint_name: str) -> str:
    """'hip', 'thigh' or 'calf'."""
    return joint_name.split("_")[1]


def mirrored(joint_name: str, left_value: float) -> float:
    """A left leg's joint value for this joint: right hips negated."""
    return -left_value if part(joint_name) == "hip" and joint_name[1] == "R" else left_value


def mirror_joints(joint_names) -> tuple[list[int], list[float]]:
    """The left-right mirror of a per-joint vector: `mirrored[i] = sign[i] * x[index[i]]`, each leg taking its
    partner's value (FL <-> FR, RL <-> RR) and the hips negated (abduction changes side; thighs and calves
    swing in the sagittal plane)."""
    partner = {"L": "R", "R": "L"}
    index = [list(joint_names).index(n[0] + partner[n[1]] + n[2:]) for n in joint_names]
    sign = [-1.0 if part(n) == "hip" else 1.0 for n in joint_names]
    return index, sign


def per_joint(joint_names, by_part: tuple) -> list[float]:
    """A (hip, thigh, calf) triple, e.g. MOTOR_TORQUE, as one value per joint of `joint_names`."""
    return [by_part[("hip", "thigh", "calf").index(part(n))] for n in joint_names]


def pose(joint_names, by_part: dict) -> list[float]:
    """The joint angles of a pose given per part for the left legs, e.g. `pose(names, LYING)`; a
    "rear_thigh" entry, if any, for the rear legs' thighs."""
    def left(name):
        if part(name) == "thigh" and name.startswith("R"):
            return by_part.get("rear_thigh", by_part["thigh"])
        return by_part[part(name)]
    return [mirrored(n, left(n)) for n in joint_names]


# Unitree's own Go2 joint model (unitree_mujoco's go2.xml, as MuJoCo Menagerie's): what the DDS stand-in simulates
UNITREE_JOINT = {"damping": 0.1, "frictionloss": 0.2, "armature": 0.01}  # [N m s/rad], [N m], [kg m^2]
# ...and its feet: spheres whose own friction decides the contact (sliding, torsional, rolling), condim 6
UNITREE_FOOT_FRICTION = (0.4, 0.4, 0.02, 0.01, 0.01)

# The wireless remote as lowstate.wireless_remote carries it (40 bytes; Unitree's unitree_mujoco bridge fills it the
# same way from a gamepad): button bits in the little-endian uint16 of bytes 2-3, in this order from bit 0...
REMOTE_SIZE = 40
REMOTE_BUTTONS = ("R1", "L1", "start", "select", "R2", "L2", "F1", "F2",
                  "A", "B", "X", "Y", "up", "right", "down", "left")
# ...and the sticks as float32 in [-1, 1] at these byte offsets: x positive to the right, y positive forward (up)
REMOTE_STICKS = {"lx": 4, "rx": 8, "ry": 12, "ly": 20}
