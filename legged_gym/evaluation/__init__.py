"""Evaluation: where policies come from, the conditions they run at, the protocol, the robustness suite and the
ablation."""
