"""TOML case files: loading, validation, round trip, per-section properties (Python and FMU readers)."""
