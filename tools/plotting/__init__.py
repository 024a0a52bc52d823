"""Figures of a jamlab study database (tools/plot)."""
