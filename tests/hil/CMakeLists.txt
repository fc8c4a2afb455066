# tests/hil: filled by its issue (see docs/developing.md).
