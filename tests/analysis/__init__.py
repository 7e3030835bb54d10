"""Frequency-domain and stability analysis, reduced models, sweeps and stability maps."""
