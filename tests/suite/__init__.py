"""The rules of the test suite itself (the CI skip check)."""
