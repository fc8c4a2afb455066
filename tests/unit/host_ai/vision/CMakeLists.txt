# tests/unit/host_ai/vision: filled by its issue (see docs/developing.md).
