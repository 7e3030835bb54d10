"""Helpers shared by the test areas: exact reference answers (physics), driving an FMU instance (fmu), the CI skip rule (skip_policy)."""
