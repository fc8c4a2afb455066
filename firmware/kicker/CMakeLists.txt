# firmware/kicker: filled by its issue (see docs/developing.md).
