"""Study: contraction (see studies/__init__.py)."""
