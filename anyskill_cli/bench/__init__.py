"""Benchmarks: `anyskill bench <name>` (each prints a table and ends with one JSON line)."""
