"""Hostile-input probes: each reproduces a reported failure so it stays fixed."""
