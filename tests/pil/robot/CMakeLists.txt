# tests/pil/robot: filled by its issue (see docs/developing.md).
