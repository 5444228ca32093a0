"""Study: box3d (see studies/__init__.py)."""
