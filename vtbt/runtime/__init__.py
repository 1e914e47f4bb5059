"""Start-up wiring and the tick loop: the only place that picks a backend."""
