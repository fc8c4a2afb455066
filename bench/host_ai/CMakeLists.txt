# bench/host_ai: filled by its issue (see docs/developing.md).
