"""Evaluation: where policies come from, when robots fall, what a rollout reports."""
