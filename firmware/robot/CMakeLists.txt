# firmware/robot: filled by its issue (see docs/developing.md).
