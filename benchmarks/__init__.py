"""Benchmarks of sb3-omnet (not part of the installed package)."""
