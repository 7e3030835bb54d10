"""Co-simulation: the fixed-step master, SSP export, FMU and Python components in one system."""
