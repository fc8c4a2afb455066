# tests/pil/motor: filled by its issue (see docs/developing.md).
