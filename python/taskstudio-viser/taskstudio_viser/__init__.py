"""Opens a taskstudio demonstration in viser (see `app`)."""
