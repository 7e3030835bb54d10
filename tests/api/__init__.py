"""The Python API: names, errors, results, the step-wise Simulator, metrics."""
