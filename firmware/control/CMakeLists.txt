# firmware/control: filled by its issue (see docs/developing.md).
