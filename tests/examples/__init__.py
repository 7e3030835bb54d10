"""The example cases and scripts of examples/ do what they claim."""
