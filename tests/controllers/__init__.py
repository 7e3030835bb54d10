"""Top-drive and WOB controllers in Python: the discrete laws, reflectivity, closed loops around the core."""
