"""Numpy-only figures of a rollout that the evaluation and the robot side share: the fall rule, the summary table and
the confidence interval of a mean over robots."""
