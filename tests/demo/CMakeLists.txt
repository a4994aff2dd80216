# tests/demo: filled in by its issue.
