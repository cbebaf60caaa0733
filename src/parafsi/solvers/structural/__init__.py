"""Structural inflation solver (see docs/solvers.md)."""
