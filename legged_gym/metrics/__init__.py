"""Numpy-only figures of a rollout that the evaluation and the robot side share: the fall rule and the summary table."""
