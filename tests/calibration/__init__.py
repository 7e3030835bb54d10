"""Rig records against the model: replay, offline calibration, online estimation."""
