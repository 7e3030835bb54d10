"""The physics of the core through the Python API, against exact answers and an independent NumPy implementation."""
