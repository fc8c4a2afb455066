# tests/unit/motor: filled by its issue (see docs/developing.md).
