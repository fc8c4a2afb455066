# bench: filled by its issue (see docs/developing.md).
