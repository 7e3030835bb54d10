"""Rig records: loading CSV and LAS files into SI, per-channel stamps, resampling, the shipped synthetic record."""
