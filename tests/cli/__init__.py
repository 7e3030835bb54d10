"""The drillstring command line."""
