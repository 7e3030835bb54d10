"""The FMUs (DrillString, TopDriveController, WobController) under fmpy and libcosim, FMI 2.0 and 3.0."""
