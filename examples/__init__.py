"""Example plug-in agents and scripts (importable as ``examples.*`` from the repository root)."""
