"""Study: stability (see studies/__init__.py)."""
