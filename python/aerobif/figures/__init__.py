"""Figures drawn into a user's own matplotlib axes (one module per kind of run)."""
