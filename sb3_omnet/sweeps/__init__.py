"""``sb3-omnet sweep``: grids of training runs on Ray, resumable and idempotent."""
