"""The pytest suites of drillstring, one folder per area (each folder's __init__.py says what it covers)."""
