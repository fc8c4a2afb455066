# bench/sim: filled by its issue (see docs/developing.md).
