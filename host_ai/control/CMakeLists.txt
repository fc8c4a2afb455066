# host_ai/control: filled by its issue (see docs/developing.md).
